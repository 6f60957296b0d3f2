// Shared declarations of the screen-space post-processing passes: one uniform block, the
// scene's depth and colour, an auxiliary input (occlusion, accumulation) and a sampler.

struct Post {
    proj: mat4x4<f32>,
    inv_proj: mat4x4<f32>,
    // x, y: target size in pixels; z, w: reciprocals.
    size: vec4<f32>,
    // x, y: full-image pixel of the target's origin; z: sample index; w: accumulation weight.
    origin: vec4<f32>,
    // x: radius (world units), y: bias, z: intensity, w: samples.
    ssao: vec4<f32>,
    // x: blur kernel width, y: number of radii, z: largest radius in pixels, w: largest
    // shadow march in pixels.
    ssao2: vec4<f32>,
    // Multi-scale radii (y of ssao2 of them are used).
    radii: vec4<f32>,
    // x: outline scale (pixels), y: threshold (world units), z: outline on, w: occlusion on.
    outline: vec4<f32>,
    outline_color: vec4<f32>,
    // x: fog start, y: fog end, z: 1 when fog is on.
    fog: vec4<f32>,
    // xyz: unit vector towards the first light (view space), w: screen-space shadows on.
    light: vec4<f32>,
    // x: march steps, y: distance (world units), z: tolerance, w: intensity.
    shadow: vec4<f32>,
    // x: focus distance, y: half the sharp range, z: spread, w: largest blur radius (px).
    dof: vec4<f32>,
    // x: 0 plane focus, 1 sphere focus.
    dof2: vec4<f32>,
    // x: luminance threshold, y: strength, z: 0 emissive source, 1 luminance, w: levels.
    bloom: vec4<f32>,
    // Bloom passes: source drawn size (xy), output size (zw).
    level: vec4<f32>,
    // Bloom passes: x this level's weight, y 1 when a coarser level exists.
    level2: vec4<f32>,
};

@group(0) @binding(0) var<uniform> post: Post;
// GLSL ES (WebGL2) turns `texture_depth_2d` into a shadow sampler, which `texelFetch`
// cannot read, and a depth texture read without a sampler is incomplete there (GL's default
// filter is linear); so there the depth textures are bound as unfilterable float textures
// (WebGPU allows depth views there) and sampled at texel centres through a nearest sampler.
#ifdef DEPTH_AS_FLOAT
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
#else
@group(0) @binding(1) var depth_tex: texture_depth_2d;
#endif
@group(0) @binding(2) var color_tex: texture_2d<f32>;
@group(0) @binding(3) var aux_tex: texture_2d<f32>;
@group(0) @binding(4) var lin: sampler;
// The nearest transparent layer: depth of the nearest surface of any kind, and the opacity
// of the transparent one there (a 1×1 stand-in when the frame has none).
#ifdef DEPTH_AS_FLOAT
@group(0) @binding(5) var layer_depth_tex: texture_2d<f32>;
#else
@group(0) @binding(5) var layer_depth_tex: texture_depth_2d;
#endif
@group(0) @binding(6) var layer_opacity_tex: texture_2d<f32>;
#ifdef DEPTH_AS_FLOAT
@group(0) @binding(7) var depth_nearest: sampler;

// Texture coordinate of texel `q`'s centre in a texture of `size` texels (the shader
// translator cannot pass textures to functions, so each depth texture has its own read).
fn texel_uv(q: vec2<i32>, size: vec2<u32>) -> vec2<f32> {
    return (vec2<f32>(q) + vec2<f32>(0.5)) / vec2<f32>(size);
}
#endif

// One triangle covering the target.
@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4<f32> {
    let x = f32((vi << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(vi & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

fn clamp_px(p: vec2<i32>) -> vec2<i32> {
    return clamp(p, vec2<i32>(0), vec2<i32>(post.size.xy) - vec2<i32>(1));
}

fn depth_at(p: vec2<i32>) -> f32 {
#ifdef DEPTH_AS_FLOAT
    let q = clamp_px(p);
    let uv = texel_uv(q, textureDimensions(depth_tex));
    return textureSampleLevel(depth_tex, depth_nearest, uv, 0.0).r;
#else
    return textureLoad(depth_tex, clamp_px(p), 0);
#endif
}

// Window depth of the nearest surface (transparent or not) at in-range pixel `q`.
fn layer_depth_at(q: vec2<i32>) -> f32 {
#ifdef DEPTH_AS_FLOAT
    let uv = texel_uv(q, textureDimensions(layer_depth_tex));
    return textureSampleLevel(layer_depth_tex, depth_nearest, uv, 0.0).r;
#else
    return textureLoad(layer_depth_tex, q, 0);
#endif
}

// View-space position of pixel `p` (centre) at window depth `d`.
fn view_pos(p: vec2<f32>, d: f32) -> vec3<f32> {
    let ndc = vec2<f32>(p.x * post.size.z * 2.0 - 1.0, 1.0 - p.y * post.size.w * 2.0);
    let v = post.inv_proj * vec4<f32>(ndc, d, 1.0);
    return v.xyz / v.w;
}

// Window pixel (target space) of a view-space point.
fn project_px(v: vec3<f32>) -> vec2<f32> {
    let c = post.proj * vec4<f32>(v, 1.0);
    let ndc = c.xy / c.w;
    return vec2<f32>((ndc.x + 1.0) * 0.5 * post.size.x, (1.0 - ndc.y) * 0.5 * post.size.y);
}

fn view_pos_at(p: vec2<i32>) -> vec3<f32> {
    let q = clamp_px(p);
    return view_pos(vec2<f32>(q) + vec2<f32>(0.5), depth_at(q));
}

// Distance in front of the eye of pixel `p` (background: the far plane).
fn linear_depth(p: vec2<i32>) -> f32 {
    return -view_pos_at(p).z;
}

// How far fog has replaced the surface at view distance `d` (effects fade with it, as the
// colour pass already mixed the fog in).
fn fog_amount(d: f32) -> f32 {
    if post.fog.z < 0.5 {
        return 0.0;
    }
    return clamp((d - post.fog.x) / max(post.fog.y - post.fog.x, 1e-6), 0.0, 1.0);
}

// Whether the frame has a transparent layer.
fn has_layer() -> bool {
    return textureDimensions(layer_opacity_tex).x > 1u;
}

// Opacity of the transparent surface nearest at pixel `p` (0: the opaque one is nearest).
fn layer_opacity(p: vec2<i32>) -> f32 {
    if !has_layer() {
        return 0.0;
    }
    return textureLoad(layer_opacity_tex, clamp_px(p), 0).r;
}

// View-space position of the nearest surface (transparent or not) at pixel `p`.
fn layer_view_pos_at(p: vec2<i32>) -> vec3<f32> {
    let q = clamp_px(p);
    return view_pos(vec2<f32>(q) + vec2<f32>(0.5), layer_depth_at(q));
}

// The visible surface at `p` of the opaque image, or of the transparent layer.
fn surface_pos_at(p: vec2<i32>, layer: bool) -> vec3<f32> {
    if layer {
        return layer_view_pos_at(p);
    }
    return view_pos_at(p);
}
