// Triangle meshes: per-vertex normals (or flat normals from screen derivatives) and
// per-vertex group colours interpolated across triangles (flat group ids for picking).
#import common.wgsl
#import lighting.wgsl

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) view_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) @interpolate(flat) group: u32,
    @location(3) color: vec4<f32>,
};

@vertex
fn vs_main(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) group: u32,
) -> VsOut {
    var out: VsOut;
    let p = to_view(position);
    out.position = frame.proj * vec4<f32>(p, 1.0);
    out.view_pos = p;
    out.normal = (frame.view * (instance.normal_mat * vec4<f32>(normal, 0.0))).xyz;
    out.group = group;
    out.color = group_color(group);
    return out;
}

const FLAG_SINGLE_SIDED: u32 = 16u;

// This pipeline's face: all triangles, or only front- or back-facing ones.
fn surface(in: VsOut, front: bool) -> Surf {
    var s: Surf;
    // Derivatives first: they need uniform control flow.
    let flat_n = cross(dpdx(in.view_pos), dpdy(in.view_pos));
    s.ok = !(!front && (object.ids.w & FLAG_SINGLE_SIDED) != 0u)
        && !(FACE == 1u && !front) && !(FACE == 2u && front);
    if !s.ok {
        return s;
    }
    var n = in.normal;
    if (object.ids.w & FLAG_FLAT) != 0u || dot(n, n) < 1e-12 {
        n = flat_n;
    }
    let base = in.color;
    s.color = out_color_lit(shade(base.rgb, n, in.view_pos), base.a, n, in.view_pos);
    s.depth = in.position.z;
    return s;
}

#import oit_out.wgsl

@fragment
fn fs_pick(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4<u32> {
    if !front && (object.ids.w & FLAG_SINGLE_SIDED) != 0u {
        discard;
    }
    return pick_value(in.group, in.position.z);
}
