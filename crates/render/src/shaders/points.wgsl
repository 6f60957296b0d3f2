// Points: unlit screen-aligned squares of a fixed pixel size (instanced quads).
#import common.wgsl

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) view_pos: vec3<f32>,
    @location(1) @interpolate(flat) group: u32,
};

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

// Flat primitives have a front only.
fn surface(in: VsOut, front: bool) -> Surf {
    var s: Surf;
    s.ok = FACE != 2u;
    if !s.ok {
        return s;
    }
    let base = group_color(in.group);
    var c = base.rgb;
    if frame.fog_color.a > 0.5 {
        let f = clamp((-in.view_pos.z - frame.ambient_fog.z) / max(frame.ambient_fog.w - frame.ambient_fog.z, 1e-6), 0.0, 1.0);
        c = mix(c, frame.fog_color.rgb, f);
    }
    s.color = out_color(c, base.a);
    s.depth = in.position.z;
    return s;
}

#import oit_out.wgsl


@fragment
fn fs_pick(in: VsOut) -> @location(0) vec4<u32> {
    return pick_value(in.group, in.position.z);
}
