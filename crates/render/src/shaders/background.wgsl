// The backdrop behind every object: gradients, a cover-scaled image or a skybox, drawn first
// in the colour pass. The formulas match `ferromol_data::scene::Background::color_at`, which
// the CPU engine evaluates.

struct Bg {
    // Clip (this tile) to world.
    inv_view_proj: mat4x4<f32>,
    // First colour: gradient start, radial centre.
    a: vec4<f32>,
    // Second colour: gradient end, radial edge.
    b: vec4<f32>,
    // x, y: full-image pixel of the tile's origin; z, w: full-image size.
    frame: vec4<f32>,
    // x: kind (1 gradient, 2 radial, 3 image, 4 cube, 5 equirect), y: 1 horizontal
    // gradient, z: image aspect, w: tile width.
    kind: vec4<f32>,
    // x: tile height.
    tile: vec4<f32>,
};

@group(0) @binding(0) var<uniform> bg: Bg;
@group(0) @binding(1) var images: texture_2d_array<f32>;
@group(0) @binding(2) var lin: sampler;

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4<f32> {
    let x = f32((vi << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(vi & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 1.0, 1.0);
}

fn cube_face_uv(d: vec3<f32>) -> vec3<f32> {
    let ad = abs(d);
    var face = 0.0;
    var sc = 0.0;
    var tc = 0.0;
    var ma = 0.0;
    if ad.x >= ad.y && ad.x >= ad.z {
        ma = ad.x;
        tc = -d.y;
        if d.x > 0.0 { face = 0.0; sc = -d.z; } else { face = 1.0; sc = d.z; }
    } else if ad.y >= ad.z {
        ma = ad.y;
        sc = d.x;
        if d.y > 0.0 { face = 2.0; tc = d.z; } else { face = 3.0; tc = -d.z; }
    } else {
        ma = ad.z;
        tc = -d.y;
        if d.z > 0.0 { face = 4.0; sc = d.x; } else { face = 5.0; sc = -d.x; }
    }
    ma = max(ma, 1e-20);
    return vec3<f32>(face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0));
}

fn equirect_uv(d: vec3<f32>) -> vec2<f32> {
    let lon = atan2(d.x, -d.z);
    let lat = asin(clamp(d.y, -1.0, 1.0));
    return vec2<f32>(0.5 + lon / 6.2831853, 0.5 - lat / 3.14159265);
}

fn cover_uv(p: vec2<f32>, size: vec2<f32>, img_aspect: f32) -> vec2<f32> {
    var uv = p / size;
    let frame_aspect = size.x / size.y;
    if frame_aspect > img_aspect {
        uv.y = 0.5 + (uv.y - 0.5) * img_aspect / frame_aspect;
    } else {
        uv.x = 0.5 + (uv.x - 0.5) * frame_aspect / img_aspect;
    }
    return uv;
}

// World direction of the view ray through tile pixel `p`.
fn ray_dir(p: vec2<f32>) -> vec3<f32> {
    let ndc = vec2<f32>(p.x / bg.kind.w * 2.0 - 1.0, 1.0 - p.y / bg.tile.x * 2.0);
    let n = bg.inv_view_proj * vec4<f32>(ndc, 0.0, 1.0);
    let f = bg.inv_view_proj * vec4<f32>(ndc, 1.0, 1.0);
    return normalize(f.xyz / f.w - n.xyz / n.w);
}

@fragment
fn fs_background(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = pos.xy + bg.frame.xy;
    let size = bg.frame.zw;
    let kind = i32(bg.kind.x + 0.5);
    if kind == 1 {
        var t = p.y / size.y;
        if bg.kind.y > 0.5 {
            t = p.x / size.x;
        }
        return mix(bg.a, bg.b, clamp(t, 0.0, 1.0));
    }
    if kind == 2 {
        let r = length(p - 0.5 * size) / (0.5 * length(size));
        return mix(bg.a, bg.b, clamp(r, 0.0, 1.0));
    }
    if kind == 3 {
        let uv = cover_uv(p, size, bg.kind.z);
        return textureSampleLevel(images, lin, uv, 0, 0.0);
    }
    let d = ray_dir(pos.xy);
    if kind == 4 {
        let f = cube_face_uv(d);
        return textureSampleLevel(images, lin, f.yz, i32(f.x), 0.0);
    }
    return textureSampleLevel(images, lin, equirect_uv(d), 0, 0.0);
}
