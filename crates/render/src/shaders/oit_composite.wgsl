// Full-target passes of order-independent transparency: resolving the weighted blended
// targets, adding a peeled back layer to the back accumulation, and the final dual depth
// peeling blend. All read texels at the fragment's pixel (targets share the tile's size).

@group(0) @binding(0) var tex_a: texture_2d<f32>;
@group(0) @binding(1) var tex_b: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4<f32> {
    let x = f32((vi << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(vi & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

// Weighted average colour and coverage 1 − Π(1 − α); blended over the opaque image with
// (src alpha, 1 − src alpha).
@fragment
fn fs_wboit(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let accum = textureLoad(tex_a, p, 0);
    let reveal = textureLoad(tex_b, p, 0).r;
    // A tiny floor on the divisor keeps faint layers fading smoothly (as Mol* does).
    return vec4<f32>(accum.rgb / clamp(accum.a, 1e-8, 5e4), 1.0 - reveal);
}

// One peeled back layer (straight alpha), composited over the back accumulation.
@fragment
fn fs_blend_back(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(tex_a, vec2<i32>(pos.xy), 0);
}

// Front layers (premultiplied) over back layers (premultiplied) as one premultiplied colour,
// blended over the opaque image with (1, 1 − src alpha).
@fragment
fn fs_dpoit(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let front = textureLoad(tex_a, p, 0);
    let back = textureLoad(tex_b, p, 0);
    let t = 1.0 - front.a;
    return vec4<f32>(front.rgb + t * back.rgb, 1.0 - t * (1.0 - back.a));
}
