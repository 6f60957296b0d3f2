// Applies occlusion (darkening lit surfaces, never the background), screen-space shadows
// and depth-discontinuity outlines to the scene colour.
#import post_common.wgsl

fn shadow_hash(p: vec2<f32>) -> f32 {
    return fract(sin(dot(p, vec2<f32>(12.9898, 78.233))) * 43758.5453);
}

// 1 when a surface in the depth buffer blocks the way from pixel `p` towards the light:
// march the view-space ray and look for depth-buffer surfaces in front of it by less than
// the tolerance (thicker gaps are surfaces floating far in front, not occluders).
fn shadow_at(p: vec2<i32>) -> f32 {
    let c = view_pos_at(p);
    let l = normalize(post.light.xyz);
    // Cap the march on screen so tiles' guard bands bound every lookup.
    let end_px = project_px(c + l * post.shadow.y);
    let here = vec2<f32>(p) + vec2<f32>(0.5);
    let len_px = length(end_px - here);
    let dist = post.shadow.y * min(1.0, post.ssao2.w / max(len_px, 1e-6));
    let steps = i32(post.shadow.x);
    // Per-pixel offset along the ray (full-image pixels: tiles agree) breaks up banding.
    let j = shadow_hash(here + post.origin.xy);
    // A start offset keeps the surface from shadowing itself through depth quantisation.
    let start = max(0.02 * dist, 1e-3 * -c.z);
    for (var i = 0; i < steps; i = i + 1) {
        let t = start + (dist - start) * (f32(i) + j) / f32(steps);
        let s = c + l * t;
        let q = vec2<i32>(floor(project_px(s)));
        if any(q < vec2<i32>(0)) || any(q >= vec2<i32>(post.size.xy)) {
            break;
        }
        if depth_at(q) >= 1.0 {
            continue;
        }
        let gap = (-s.z) - linear_depth(q);
        if gap > 0.02 && gap < post.shadow.z {
            return 1.0;
        }
    }
    return 0.0;
}

@fragment
fn fs_composite(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    var c = textureLoad(color_tex, p, 0);
    let d = depth_at(p);
    let fog = fog_amount(linear_depth(p));
    if post.outline.w > 0.5 && (d < 1.0 || layer_opacity(p) > 0.0) {
        let ao = textureLoad(aux_tex, p, 0).r * (1.0 - fog);
        c = vec4<f32>(c.rgb * (1.0 - clamp(post.ssao.z * ao, 0.0, 1.0)), c.a);
    }
    if post.light.w > 0.5 && d < 1.0 {
        let s = shadow_at(p) * post.shadow.w * (1.0 - fog);
        c = vec4<f32>(c.rgb * (1.0 - s), c.a);
    }
    if post.outline.z > 0.5 {
        // Edges of the opaque image, and of the transparent layer over it.
        var e = outline_edge(p, false);
        if has_layer() {
            let t = outline_edge(p, true);
            if t.x > e.x || (t.x == e.x && t.y < e.y) {
                e = t;
            }
        }
        // Fogged like the nearer surface of the edge.
        let a = e.x * post.outline_color.a * (1.0 - fog_amount(e.y));
        c = mix(c, vec4<f32>(post.outline_color.rgb, 1.0), a);
    }
    return c;
}

// Whether the view depth jumps at `p` (x: 1 or 0) and the nearer depth of the edge (y), in
// the opaque image or the transparent layer.
fn outline_edge(p: vec2<i32>, layer: bool) -> vec2<f32> {
    {
        let s = i32(max(round(post.outline.x), 1.0));
        let z0 = -surface_pos_at(p, layer).z;
        var edge = 0.0;
        var near = z0;
        for (var k = 0; k < 4; k = k + 1) {
            var o = vec2<i32>(s, 0);
            if k == 1 { o = vec2<i32>(-s, 0); }
            if k == 2 { o = vec2<i32>(0, s); }
            if k == 3 { o = vec2<i32>(0, -s); }
            let q = p + o;
            // Beyond the target counts as the same surface, not as background.
            if any(q < vec2<i32>(0)) || any(q >= vec2<i32>(post.size.xy)) {
                continue;
            }
            let z = -surface_pos_at(q, layer).z;
            if abs(z - z0) > post.outline.y {
                edge = 1.0;
                near = min(near, z);
            }
        }
        return vec2<f32>(edge, near);
    }
}
