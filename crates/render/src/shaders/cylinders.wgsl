// Cylinder impostors: a view-space box around each cylinder (instanced 14-vertex strip),
// exact ray intersection with the tube, flat discs or hemispherical caps, true depth.
// Each half takes the colour of its end's group (ball-and-stick bonds).
#import common.wgsl
#import lighting.wgsl

const FLAG_CAP_FLAT: u32 = 4u;
const FLAG_CAP_ROUND: u32 = 8u;

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) a: vec3<f32>,
    @location(1) @interpolate(flat) b: vec3<f32>,
    @location(2) @interpolate(flat) radius: f32,
    @location(3) @interpolate(flat) groups: vec2<u32>,
    @location(4) view_pos: vec3<f32>,
};

@vertex
fn vs_main(
    @builtin(vertex_index) vi: u32,
    @location(0) start: vec3<f32>,
    @location(1) end: vec3<f32>,
    @location(2) radius: f32,
    @location(3) groups: vec2<u32>,
) -> VsOut {
    var out: VsOut;
    // A cube as one 14-vertex triangle strip, corners from bit masks.
    let bit = 1u << vi;
    let x = f32((0x287au & bit) != 0u);
    let y = f32((0x02afu & bit) != 0u);
    let z = f32((0x31e3u & bit) != 0u);
    let a = to_view(start);
    let b = to_view(end);
    let r = radius * instance.scale.x * object.params.z;
    let ab = b - a;
    let len = length(ab);
    var axis = vec3<f32>(0.0, 0.0, 1.0);
    if len > 0.0 {
        axis = ab / len;
    }
    var ext = 0.0;
    if (object.ids.w & FLAG_CAP_ROUND) != 0u {
        ext = r;
    }
    var h = vec3<f32>(0.0, 1.0, 0.0);
    if abs(axis.y) > 0.9 {
        h = vec3<f32>(1.0, 0.0, 0.0);
    }
    let u = normalize(cross(axis, h));
    let v = cross(axis, u);
    let p = a + axis * mix(-ext, len + ext, z) + (u * (x * 2.0 - 1.0) + v * (y * 2.0 - 1.0)) * r;
    out.position = frame.proj * vec4<f32>(p, 1.0);
    out.view_pos = p;
    if len <= 0.0 || r <= 0.0 {
        out.position = vec4<f32>(0.0, 0.0, -1.0, 1.0);
    }
    out.a = a;
    out.b = b;
    out.radius = r;
    out.groups = groups;
    return out;
}

struct Hit {
    pos: vec3<f32>,
    normal: vec3<f32>,
    depth: f32,
    side: u32,
    ok: bool,
};

// Whether hit distance `t` beats `best`: nearer for front faces, farther for back faces.
fn better(t: f32, best: f32, back: bool) -> bool {
    return select((t < best), (t > best), back);
}

// First hit of a ray with a full sphere, or a huge t.
fn sphere_t(ro: vec3<f32>, rd: vec3<f32>, c: vec3<f32>, r: f32) -> f32 {
    let oc = ro - c;
    let b = dot(oc, rd);
    let h = b * b - (dot(oc, oc) - r * r);
    if h < 0.0 {
        return 1e30;
    }
    let t = -b - sqrt(h);
    return select(1e30, t, t > 0.0);
}

// First hit of the eye ray with a full sphere, or its exit when `back`; 1e30 when none.
fn sphere_t_far(ro: vec3<f32>, rd: vec3<f32>, c: vec3<f32>, r: f32) -> f32 {
    let oc = ro - c;
    let b = dot(oc, rd);
    let h = b * b - (dot(oc, oc) - r * r);
    if h < 0.0 {
        return -1e30;
    }
    let t = -b + sqrt(h);
    return select(-1e30, t, t > 0.0);
}

// The nearest hit of the eye ray with the tube and its caps, or the farthest when `back`.
fn intersect(view_pos: vec3<f32>, a: vec3<f32>, b: vec3<f32>, r: f32, back: bool) -> Hit {
    var hit: Hit;
    hit.ok = false;
    let ray = view_ray(view_pos);
    let ro = ray.origin;
    let rd = ray.dir;
    let ba = b - a;
    let baba = dot(ba, ba);
    let oc = ro - a;
    let bard = dot(ba, rd);
    let baoc = dot(ba, oc);
    var best = select(1e30, -1e30, back);
    var normal = vec3<f32>(0.0, 0.0, 1.0);
    var side = 0u;
    // The tube: the union's first hit is the minimum of every part's first hit, so the
    // back wall also counts (seen through open ends) and caps simply compete.
    let k2 = baba - bard * bard;
    if k2 > 1e-7 * baba {
        let k1 = baba * dot(oc, rd) - baoc * bard;
        let k0 = baba * dot(oc, oc) - baoc * baoc - r * r * baba;
        var h = k1 * k1 - k2 * k0;
        if h >= 0.0 {
            h = sqrt(h);
            for (var s = 0; s < 2; s = s + 1) {
                let t = (-k1 + select(-h, h, s == 1)) / k2;
                let y = baoc + t * bard;
                if t > 0.0 && better(t, best, back) && y >= 0.0 && y <= baba {
                    best = t;
                    normal = (oc + t * rd - ba * (y / baba)) / r;
                    side = select(0u, 1u, y > 0.5 * baba);
                }
            }
        }
    }
    let flags = object.ids.w;
    if (flags & FLAG_CAP_FLAT) != 0u {
        let n = ba / sqrt(baba);
        for (var e = 0u; e < 2u; e = e + 1u) {
            let p = select(a, b, e == 1u);
            let nn = select(-n, n, e == 1u);
            let den = dot(rd, nn);
            if abs(den) > 1e-8 {
                let t = dot(p - ro, nn) / den;
                let q = ro + t * rd - p;
                if t > 0.0 && better(t, best, back) && dot(q, q) <= r * r {
                    best = t;
                    normal = nn;
                    side = e;
                }
            }
        }
    }
    if (flags & FLAG_CAP_ROUND) != 0u {
        for (var e = 0u; e < 2u; e = e + 1u) {
            let p = select(a, b, e == 1u);
            var t = sphere_t(ro, rd, p, r);
            if back {
                t = sphere_t_far(ro, rd, p, r);
            }
            if t < 1e29 && t > -1e29 && better(t, best, back) {
                best = t;
                normal = (ro + t * rd - p) / r;
                side = e;
            }
        }
    }
    if abs(best) >= 1e29 {
        return hit;
    }
    hit.pos = ro + best * rd;
    hit.normal = normal;
    hit.side = side;
    hit.depth = view_depth(hit.pos);
    hit.ok = hit.depth >= 0.0 && hit.depth <= 1.0;
    return hit;
}

// This pipeline's face of the cylinder: the nearest hit, or the farthest for back faces.
fn surface(in: VsOut, front: bool) -> Surf {
    var s: Surf;
    // A pixel lies on a front and a back face of the bounding box: blending passes take the
    // front one only, so each surface counts once.
    if FACE != 0u && !front {
        s.ok = false;
        return s;
    }
    let hit = intersect(in.view_pos, in.a, in.b, in.radius, FACE == 2u);
    s.ok = hit.ok;
    if !hit.ok {
        return s;
    }
    let base = group_color(select(in.groups.x, in.groups.y, hit.side == 1u));
    s.color = out_color_lit(shade(base.rgb, hit.normal, hit.pos), base.a, hit.normal, hit.pos);
    s.depth = hit.depth;
    return s;
}

#import oit_out.wgsl

struct PickOut {
    @location(0) id: vec4<u32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_pick(in: VsOut) -> PickOut {
    let hit = intersect(in.view_pos, in.a, in.b, in.radius, false);
    if !hit.ok {
        discard;
    }
    var out: PickOut;
    out.id = pick_value(select(in.groups.x, in.groups.y, hit.side == 1u), hit.depth);
    out.depth = hit.depth;
    return out;
}
