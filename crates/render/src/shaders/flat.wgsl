// What the unlit, screen-sized primitives (points, lines) share: their vertex output, a
// flat-coloured front face with fog, the colour outputs and the pick output.
#import common.wgsl

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) view_pos: vec3<f32>,
    @location(1) @interpolate(flat) group: u32,
};

// Flat primitives have a front only.
fn surface(in: VsOut, front: bool) -> Surf {
    var s: Surf;
    s.ok = FACE != 2u;
    if !s.ok {
        return s;
    }
    let base = group_color(in.group);
    s.color = out_color(fog(base.rgb, in.view_pos.z), base.a);
    s.depth = in.position.z;
    return s;
}

#import oit_out.wgsl

@fragment
fn fs_pick(in: VsOut) -> @location(0) vec4<u32> {
    return pick_value(in.group, in.position.z);
}
