// Temporal multisampling: each jittered frame is added with its weight into a float target
// (additive blending), then the sum is resolved to the 8-bit output.
#import post_common.wgsl

@fragment
fn fs_accum(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(color_tex, vec2<i32>(pos.xy), 0) * post.origin.w;
}

@fragment
fn fs_resolve(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(aux_tex, vec2<i32>(pos.xy), 0);
}

// A plain copy (blended by the caller's pipeline, e.g. scaled and added).
@fragment
fn fs_copy(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(color_tex, vec2<i32>(pos.xy), 0);
}
