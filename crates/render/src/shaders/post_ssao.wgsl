// Screen-space ambient occlusion from the depth buffer: view positions reconstructed with
// the inverse projection, normals from neighbouring depths, a rotated hemisphere kernel
// with a range check, then a separable depth-aware (bilateral) blur.
#import post_common.wgsl

fn hash(p: vec2<f32>) -> f32 {
    let q = fract(p * vec2<f32>(0.1031, 0.1030));
    let r = q + dot(q, q.yx + 33.33);
    return fract((r.x + r.y) * r.x);
}

// Normal from the neighbour on each axis whose depth is closer (avoids silhouettes).
fn normal_at(p: vec2<i32>, c: vec3<f32>, layer: bool) -> vec3<f32> {
    let l = surface_pos_at(p - vec2<i32>(1, 0), layer);
    let r = surface_pos_at(p + vec2<i32>(1, 0), layer);
    let u = surface_pos_at(p - vec2<i32>(0, 1), layer);
    let d = surface_pos_at(p + vec2<i32>(0, 1), layer);
    var dx = r - c;
    if abs(c.z - l.z) < abs(r.z - c.z) {
        dx = c - l;
    }
    var dy = c - u;
    if abs(d.z - c.z) < abs(c.z - u.z) {
        dy = d - c;
    }
    var n = normalize(cross(dy, dx));
    if dot(n, -c) < 0.0 {
        n = -n;
    }
    return n;
}

// Fraction of hemisphere samples of `radius` around `c` that lie behind the depth buffer.
fn occlusion(c: vec3<f32>, n: vec3<f32>, radius_in: f32, angle: f32) -> f32 {
    // Cap the radius on screen so tiles' guard bands bound every lookup.
    let w = post.proj[2][3] * c.z + post.proj[3][3];
    let px = radius_in * post.proj[1][1] * post.size.y * 0.5 / max(w, 1e-6);
    let radius = radius_in * min(1.0, post.ssao2.z / max(px, 1e-6));
    var t = vec3<f32>(1.0, 0.0, 0.0);
    if abs(n.x) > 0.9 {
        t = vec3<f32>(0.0, 1.0, 0.0);
    }
    t = normalize(t - n * dot(t, n));
    let b = cross(n, t);
    let count = u32(post.ssao.w);
    var occ = 0.0;
    for (var i = 0u; i < count; i = i + 1u) {
        let fi = f32(i) + 0.5;
        let fc = f32(count);
        // A golden-angle spiral covering the hemisphere evenly; lengths from an independent
        // sequence (denser near the centre) so direction and distance do not correlate.
        let z = 1.0 - fi / fc;
        let r = sqrt(max(1.0 - z * z, 0.0));
        let phi = fi * 2.39996323 + angle;
        let dir = t * (r * cos(phi)) + b * (r * sin(phi)) + n * z;
        let s = fract(fi * 0.7548777 + 0.5698403 * angle);
        let len = radius * mix(0.1, 1.0, s * s);
        let sp = c + dir * len;
        let q = vec2<i32>(floor(project_px(sp)));
        let scene = view_pos_at(q);
        // Occluded when the visible surface there is in front of the sample point.
        let range = smoothstep(0.0, 1.0, radius / max(abs(c.z - scene.z), 1e-6));
        var o = select(0.0, range, scene.z >= sp.z + post.ssao.y);
        // Transparent surfaces occlude by their opacity.
        let a = layer_opacity(q);
        if a > 0.0 {
            let ts = layer_view_pos_at(q);
            let tr = smoothstep(0.0, 1.0, radius / max(abs(c.z - ts.z), 1e-6));
            if ts.z >= sp.z + post.ssao.y {
                o = max(o, tr * a);
            }
        }
        occ = occ + o;
    }
    return occ / max(f32(count), 1.0);
}

@fragment
fn fs_ao(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let d = depth_at(p);
    // Noise keyed on the full image's pixel, so tiles agree with one-shot renders.
    let angle = hash(pos.xy + post.origin.xy + vec2<f32>(post.origin.z * 7.0, 0.0)) * 6.2831853;
    // A transparent surface in front: its own occlusion, weighted by its opacity.
    let a = layer_opacity(p);
    var ao_layer = 0.0;
    if a > 0.0 {
        let ct = layer_view_pos_at(p);
        ao_layer = surface_occlusion(ct, normal_at(p, ct, true), angle);
    }
    if d >= 1.0 {
        return vec4<f32>(a * ao_layer, 0.0, 0.0, 1.0);
    }
    let c = view_pos(pos.xy, d);
    let ao = surface_occlusion(c, normal_at(p, c, false), angle);
    return vec4<f32>(mix(ao, ao_layer, a), 0.0, 0.0, 1.0);
}

// Occlusion of the surface point `c` with normal `n`, over one radius or several.
fn surface_occlusion(c: vec3<f32>, n: vec3<f32>, angle: f32) -> f32 {
    var ao = 0.0;
    let scales = u32(post.ssao2.y);
    if scales == 0u {
        ao = occlusion(c, n, post.ssao.x, angle);
    } else {
        for (var k = 0u; k < 4u; k = k + 1u) {
            if k >= scales {
                break;
            }
            ao = max(ao, occlusion(c, n, post.radii[k], angle));
        }
    }
    return ao;
}

fn blur(pos: vec2<f32>, axis: vec2<i32>) -> vec4<f32> {
    let p = vec2<i32>(pos);
    let z0 = linear_depth(p);
    let half = i32(post.ssao2.x) / 2;
    let sigma = max(f32(half) * 0.5, 0.5);
    var sum = 0.0;
    var wsum = 0.0;
    for (var k = -half; k <= half; k = k + 1) {
        let q = clamp_px(p + axis * k);
        let z = linear_depth(q);
        // Depth-aware: neighbours on another surface barely count.
        let dz = abs(z - z0) / max(post.ssao.x * 0.25, 1e-4);
        let w = exp(-f32(k * k) / (2.0 * sigma * sigma)) * exp(-dz * dz);
        sum = sum + textureLoad(aux_tex, q, 0).r * w;
        wsum = wsum + w;
    }
    return vec4<f32>(sum / max(wsum, 1e-6), 0.0, 0.0, 1.0);
}

@fragment
fn fs_blur_x(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return blur(pos.xy, vec2<i32>(1, 0));
}

@fragment
fn fs_blur_y(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return blur(pos.xy, vec2<i32>(0, 1));
}
