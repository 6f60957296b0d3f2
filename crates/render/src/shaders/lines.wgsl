// Lines: unlit segments as screen-space quads of a fixed pixel width (instanced).
#import flat.wgsl

@vertex
fn vs_main(
    @builtin(vertex_index) vi: u32,
    @location(0) start: vec3<f32>,
    @location(1) end: vec3<f32>,
    @location(2) group: u32,
) -> VsOut {
    var out: VsOut;
    let along = f32(vi & 1u);
    let across = f32((vi >> 1u) & 1u) - 0.5;
    let pa = to_view(start);
    let pb = to_view(end);
    let ca = frame.proj * vec4<f32>(pa, 1.0);
    let cb = frame.proj * vec4<f32>(pb, 1.0);
    // Screen-space direction in pixels, then a perpendicular offset of width px.
    let sa = ca.xy / ca.w * frame.viewport.xy;
    let sb = cb.xy / cb.w * frame.viewport.xy;
    var d = sb - sa;
    if dot(d, d) < 1e-12 {
        d = vec2<f32>(1.0, 0.0);
    }
    let perp = normalize(vec2<f32>(-d.y, d.x));
    let width = object.params.w * object.params.z;
    var clip = mix(ca, cb, along);
    clip = vec4<f32>(clip.xy + perp * across * width * 2.0 * frame.viewport.zw * clip.w, clip.zw);
    out.position = clip;
    out.view_pos = mix(pa, pb, along);
    out.group = group;
    return out;
}
