// Sphere impostors: one camera-facing quad per sphere (instanced), exact ray-sphere
// intersection per fragment, true depth written so spheres intersect everything exactly.
#import common.wgsl
#import lighting.wgsl

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) center: vec3<f32>,
    @location(1) @interpolate(flat) radius: f32,
    @location(2) @interpolate(flat) group: u32,
    @location(3) view_pos: vec3<f32>,
};

@vertex
fn vs_main(
    @builtin(vertex_index) vi: u32,
    @builtin(instance_index) ii: u32,
    @location(0) sphere: vec4<f32>,
#ifdef GROUP_BUFFER
    @location(1) group_in: u32,
#endif
) -> VsOut {
    var out: VsOut;
    let corner = vec2<f32>(f32(vi & 1u) * 2.0 - 1.0, f32((vi >> 1u) & 1u) * 2.0 - 1.0);
    let c = to_view(sphere.xyz);
    let r = sphere.w * instance.scale.x * object.params.z;
    // The quad lies in the plane touching the sphere's front (clamped to the near plane), so
    // its depth never exceeds the true one: conservative depth stays valid.
    let pn = frame.inv_proj * vec4<f32>(0.0, 0.0, 0.0, 1.0);
    let near = -pn.z / pn.w;
    var axis = vec3<f32>(0.0, 0.0, -1.0);
    var half = r;
    var base = vec3<f32>(c.xy, min(c.z + r, -near * 1.0001));
    let perspective = frame.proj[3][3] < 0.5;
    if perspective {
        let d = length(c);
        axis = c / d;
        // Cross-section of the silhouette cone at distance s from the eye.
        let s = max(d - r, near * 1.0001 / max(-axis.z, 1e-3));
        half = r * s / sqrt(max(d * d - r * r, 1e-12));
        base = axis * s;
        if d <= r {
            half = 0.0;
        }
    }
    var up0 = vec3<f32>(0.0, 1.0, 0.0);
    if abs(axis.y) > 0.99 {
        up0 = vec3<f32>(1.0, 0.0, 0.0);
    }
    let right = normalize(cross(up0, axis));
    let up = cross(axis, right);
    let p = base + (corner.x * right + corner.y * up) * half;
    out.position = frame.proj * vec4<f32>(p, 1.0);
    out.view_pos = p;
    out.center = c;
    out.radius = r;
#ifdef GROUP_BUFFER
    out.group = group_in;
#else
    out.group = ii;
#endif
    return out;
}

struct Hit {
    pos: vec3<f32>,
    normal: vec3<f32>,
    depth: f32,
    ok: bool,
};

// The entry hit of the eye ray, or the exit hit when `back` (the inside of the far side).
fn intersect(view_pos: vec3<f32>, c: vec3<f32>, r: f32, back: bool) -> Hit {
    var hit: Hit;
    hit.ok = false;
    let ray = view_ray(view_pos);
    let oc = ray.origin - c;
    let b = dot(oc, ray.dir);
    let k = dot(oc, oc) - r * r;
    let h = b * b - k;
    if h < 0.0 {
        return hit;
    }
    let t = select(-b - sqrt(h), -b + sqrt(h), back);
    if t < 0.0 {
        return hit;
    }
    hit.pos = ray.origin + t * ray.dir;
    hit.normal = (hit.pos - c) / r;
    hit.depth = view_depth(hit.pos);
    hit.ok = hit.depth >= 0.0 && hit.depth <= 1.0;
    return hit;
}

// This pipeline's face of the sphere: the entry hit, or the exit hit for back faces.
fn surface(in: VsOut, front: bool) -> Surf {
    var s: Surf;
    let hit = intersect(in.view_pos, in.center, in.radius, FACE == 2u);
    s.ok = hit.ok;
    if !hit.ok {
        return s;
    }
    let base = group_color(in.group);
    s.color = out_color_lit(shade(base.rgb, hit.normal, hit.pos), base.a, hit.normal, hit.pos);
    s.depth = hit.depth;
    return s;
}

#import oit_out.wgsl

struct PickOut {
    @location(0) id: vec4<u32>,
    @builtin(frag_depth) depth: f32,
};

#ifdef CONSERVATIVE_DEPTH
@early_depth_test(greater_equal)
#endif
@fragment
fn fs_pick(in: VsOut) -> PickOut {
    let hit = intersect(in.view_pos, in.center, in.radius, false);
    if !hit.ok {
        discard;
    }
    var out: PickOut;
    out.id = pick_value(in.group, hit.depth);
    out.depth = hit.depth;
    return out;
}
