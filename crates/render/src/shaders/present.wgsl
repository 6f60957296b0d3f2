// Copies the renderer's RGBA8 result onto a window or canvas surface of any colour format.
// The result sits at the origin of a texture that may be larger than the surface.

@group(0) @binding(0) var src: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle covering the whole surface.
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let c = textureLoad(src, vec2<i32>(p.xy), 0);
    // The page composites the canvas opaquely: the scene background is its backdrop.
    return vec4<f32>(c.rgb, 1.0);
}
