// Points: unlit screen-aligned squares of a fixed pixel size (instanced quads).
#import flat.wgsl

@vertex
fn vs_main(
    @builtin(vertex_index) vi: u32,
    @location(0) position: vec3<f32>,
    @location(1) group: u32,
) -> VsOut {
    var out: VsOut;
    let corner = vec2<f32>(f32(vi & 1u) - 0.5, f32((vi >> 1u) & 1u) - 0.5);
    let p = to_view(position);
    var clip = frame.proj * vec4<f32>(p, 1.0);
    let size = object.params.w * object.params.z;
    // Pixel offsets to NDC: 2 px / viewport, scaled by w to survive the divide.
    clip = vec4<f32>(clip.xy + corner * size * 2.0 * frame.viewport.zw * clip.w, clip.zw);
    out.position = clip;
    out.view_pos = p;
    out.group = group;
    return out;
}
