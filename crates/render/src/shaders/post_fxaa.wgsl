// Fast approximate antialiasing (the luma-based algorithm of Lottes' FXAA 3.11, quality
// flavour written afresh): local contrast test, edge orientation, search along the edge for
// its ends, then a sub-pixel shifted bilinear fetch across it.
#import post_common.wgsl

const EDGE_MIN: f32 = 0.0312;
const EDGE_REL: f32 = 0.125;
const SUBPIX: f32 = 0.75;
const STEPS: i32 = 10;

fn luma(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.299, 0.587, 0.114));
}

// Bilinear fetch at `uv` (of the texture, which may be larger than the drawn region),
// clamped to the drawn region's pixel centres.
fn fetch(uv: vec2<f32>) -> vec4<f32> {
    let dims = vec2<f32>(textureDimensions(color_tex));
    let px = clamp(uv * dims, vec2<f32>(0.5), post.size.xy - vec2<f32>(0.5));
    return textureSampleLevel(color_tex, lin, px / dims, 0.0);
}

fn luma_at(uv: vec2<f32>) -> f32 {
    return luma(fetch(uv).rgb);
}

fn luma_px(p: vec2<i32>) -> f32 {
    return luma(textureLoad(color_tex, clamp_px(p), 0).rgb);
}

@fragment
fn fs_fxaa(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let texel = 1.0 / vec2<f32>(textureDimensions(color_tex));
    let uv = pos.xy * texel;
    let centre = textureLoad(color_tex, p, 0);
    let m = luma(centre.rgb);
    let n = luma_px(p + vec2<i32>(0, -1));
    let s = luma_px(p + vec2<i32>(0, 1));
    let e = luma_px(p + vec2<i32>(1, 0));
    let w = luma_px(p + vec2<i32>(-1, 0));
    let hi = max(max(max(n, s), max(e, w)), m);
    let lo = min(min(min(n, s), min(e, w)), m);
    let range = hi - lo;
    if range < max(EDGE_MIN, hi * EDGE_REL) {
        return centre;
    }
    let nw = luma_px(p + vec2<i32>(-1, -1));
    let ne = luma_px(p + vec2<i32>(1, -1));
    let sw = luma_px(p + vec2<i32>(-1, 1));
    let se = luma_px(p + vec2<i32>(1, 1));
    // Sub-pixel aliasing amount from the 3×3 low-pass.
    let avg = (2.0 * (n + s + e + w) + nw + ne + sw + se) / 12.0;
    let sub = clamp(abs(avg - m) / range, 0.0, 1.0);
    let sub_blend = smoothstep(0.0, 1.0, sub) * smoothstep(0.0, 1.0, sub) * SUBPIX;
    let edge_h = abs(nw + sw - 2.0 * w) + 2.0 * abs(n + s - 2.0 * m) + abs(ne + se - 2.0 * e);
    let edge_v = abs(nw + ne - 2.0 * n) + 2.0 * abs(w + e - 2.0 * m) + abs(sw + se - 2.0 * s);
    let horizontal = edge_h >= edge_v;
    // Step across the edge towards the side with the larger gradient.
    var l1 = w;
    var l2 = e;
    var step_len = texel.x;
    if horizontal {
        l1 = n;
        l2 = s;
        step_len = texel.y;
    }
    let g1 = abs(l1 - m);
    let g2 = abs(l2 - m);
    var side_luma = l2;
    var grad = g2;
    if g1 >= g2 {
        step_len = -step_len;
        side_luma = l1;
        grad = g1;
    }
    let local = 0.5 * (m + side_luma);
    var edge_uv = uv;
    var along = vec2<f32>(0.0, texel.y);
    if horizontal {
        edge_uv.y = edge_uv.y + 0.5 * step_len;
        along = vec2<f32>(texel.x, 0.0);
    } else {
        edge_uv.x = edge_uv.x + 0.5 * step_len;
    }
    // Walk both ways until the luma along the edge leaves the local average.
    let thresh = 0.25 * grad;
    var uv1 = edge_uv - along;
    var uv2 = edge_uv + along;
    var d1 = luma_at(uv1) - local;
    var d2 = luma_at(uv2) - local;
    var done1 = abs(d1) >= thresh;
    var done2 = abs(d2) >= thresh;
    for (var i = 0; i < STEPS; i = i + 1) {
        if done1 && done2 {
            break;
        }
        let grow = select(1.0, 1.5, i > 3);
        if !done1 {
            uv1 = uv1 - along * grow;
            d1 = luma_at(uv1) - local;
            done1 = abs(d1) >= thresh;
        }
        if !done2 {
            uv2 = uv2 + along * grow;
            d2 = luma_at(uv2) - local;
            done2 = abs(d2) >= thresh;
        }
    }
    var dist1 = uv.y - uv1.y;
    var dist2 = uv2.y - uv.y;
    if horizontal {
        dist1 = uv.x - uv1.x;
        dist2 = uv2.x - uv.x;
    }
    let near1 = dist1 < dist2;
    let dist = min(dist1, dist2);
    let span = dist1 + dist2;
    // Blend only when the nearer end's luma turns the way the centre does.
    let centre_smaller = m < local;
    let ok = select((d2 < 0.0) != centre_smaller, (d1 < 0.0) != centre_smaller, near1);
    var edge_blend = 0.0;
    if ok {
        edge_blend = 0.5 - dist / max(span, 1e-6);
    }
    let amount = max(edge_blend, sub_blend);
    var out_uv = uv;
    if horizontal {
        out_uv.y = out_uv.y + amount * step_len;
    } else {
        out_uv.x = out_uv.x + amount * step_len;
    }
    return vec4<f32>(fetch(out_uv).rgb, centre.a);
}
