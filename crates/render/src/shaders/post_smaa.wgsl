// SMAA, orthogonal patterns (see post/smaa.rs): edges from luma contrast, blending weights
// from the run of edges through each pixel and a precomputed area table, then each pixel
// blended with the neighbours across its edges.
#import post_common.wgsl

const THRESHOLD: f32 = 0.1;
const CONTRAST_ADAPTATION: f32 = 2.0;
const MAX_SEARCH: i32 = 32;

fn luma_px(p: vec2<i32>) -> f32 {
    return dot(textureLoad(color_tex, clamp_px(p), 0).rgb, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// Edges of pixel `p`: red = its left edge, green = its top edge.
@fragment
fn fs_smaa_edges(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let l = luma_px(p);
    let d_left = abs(l - luma_px(p + vec2<i32>(-1, 0)));
    let d_top = abs(l - luma_px(p + vec2<i32>(0, -1)));
    var e = step(vec2<f32>(THRESHOLD), vec2<f32>(d_left, d_top));
    if e.x + e.y == 0.0 {
        return vec4<f32>(0.0);
    }
    // Local contrast adaptation: an edge much weaker than a neighbouring one is dropped,
    // so a strong edge does not drag its faint parallels along.
    let d_right = abs(l - luma_px(p + vec2<i32>(1, 0)));
    let d_bottom = abs(l - luma_px(p + vec2<i32>(0, 1)));
    let d_left2 = abs(luma_px(p + vec2<i32>(-1, 0)) - luma_px(p + vec2<i32>(-2, 0)));
    let d_top2 = abs(luma_px(p + vec2<i32>(0, -1)) - luma_px(p + vec2<i32>(0, -2)));
    let m = max(max(max(d_left, d_top), max(d_right, d_bottom)), max(d_left2, d_top2));
    e = e * step(vec2<f32>(m), CONTRAST_ADAPTATION * vec2<f32>(d_left, d_top));
    return vec4<f32>(e, 0.0, 1.0);
}

// Edge flags of pixel `p` (outside the drawn region: none).
fn edges_at(p: vec2<i32>) -> vec2<f32> {
    if any(p < vec2<i32>(0)) || any(p >= vec2<i32>(post.size.xy)) {
        return vec2<f32>(0.0);
    }
    return textureLoad(color_tex, p, 0).rg;
}

// Crossing code at a run end: 0 none, 1 towards the neighbour across the edge, 2 towards
// the pixel's own side (both or neither: 0).
fn crossing(towards_other: f32, towards_own: f32) -> i32 {
    let a = towards_other > 0.5;
    let b = towards_own > 0.5;
    if a && !b {
        return 1;
    }
    if b && !a {
        return 2;
    }
    return 0;
}

fn area(dl: i32, dr: i32, cl: i32, cr: i32) -> vec2<f32> {
    let n = MAX_SEARCH + 1;
    return textureLoad(aux_tex, vec2<i32>(cl * n + dl, cr * n + dr), 0).rg;
}

// Blending weights: red/green for the top edge (this pixel from above, the pixel above from
// this), blue/alpha for the left edge (this from the left, the left one from this).
@fragment
fn fs_smaa_weights(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let e = edges_at(p);
    var w = vec4<f32>(0.0);
    if e.y > 0.5 {
        // A horizontal run of top edges.
        var dl = 0;
        loop {
            if dl >= MAX_SEARCH || edges_at(p - vec2<i32>(dl + 1, 0)).y < 0.5 { break; }
            dl = dl + 1;
        }
        var dr = 0;
        loop {
            if dr >= MAX_SEARCH || edges_at(p + vec2<i32>(dr + 1, 0)).y < 0.5 { break; }
            dr = dr + 1;
        }
        var cl = 0;
        var cr = 0;
        if dl < MAX_SEARCH {
            let s = p - vec2<i32>(dl, 0);
            cl = crossing(edges_at(s + vec2<i32>(0, -1)).x, edges_at(s).x);
        }
        if dr < MAX_SEARCH {
            let s = p + vec2<i32>(dr + 1, 0);
            cr = crossing(edges_at(s + vec2<i32>(0, -1)).x, edges_at(s).x);
        }
        w = vec4<f32>(area(dl, dr, cl, cr), w.zw);
    }
    if e.x > 0.5 {
        // A vertical run of left edges; "across" is the left neighbour.
        var du = 0;
        loop {
            if du >= MAX_SEARCH || edges_at(p - vec2<i32>(0, du + 1)).x < 0.5 { break; }
            du = du + 1;
        }
        var dd = 0;
        loop {
            if dd >= MAX_SEARCH || edges_at(p + vec2<i32>(0, dd + 1)).x < 0.5 { break; }
            dd = dd + 1;
        }
        var cu = 0;
        var cd = 0;
        if du < MAX_SEARCH {
            let s = p - vec2<i32>(0, du);
            cu = crossing(edges_at(s + vec2<i32>(-1, 0)).y, edges_at(s).y);
        }
        if dd < MAX_SEARCH {
            let s = p + vec2<i32>(0, dd + 1);
            cd = crossing(edges_at(s + vec2<i32>(-1, 0)).y, edges_at(s).y);
        }
        w = vec4<f32>(w.xy, area(du, dd, cu, cd));
    }
    return w;
}

fn weights_at(p: vec2<i32>) -> vec4<f32> {
    if any(p < vec2<i32>(0)) || any(p >= vec2<i32>(post.size.xy)) {
        return vec4<f32>(0.0);
    }
    return textureLoad(aux_tex, p, 0);
}

// Neighbourhood blending: colour = own colour mixed with the neighbours across each edge by
// the areas of the silhouette that cross into this pixel.
@fragment
fn fs_smaa_blend(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let w0 = weights_at(p);
    let top = w0.x;
    let left = w0.z;
    let bottom = weights_at(p + vec2<i32>(0, 1)).y;
    let right = weights_at(p + vec2<i32>(1, 0)).w;
    let sum = top + left + bottom + right;
    let c = textureLoad(color_tex, p, 0);
    if sum <= 0.0 {
        return c;
    }
    let k = 1.0 / max(sum, 1.0);
    var acc = c * (1.0 - min(sum, 1.0));
    acc = acc + textureLoad(color_tex, clamp_px(p + vec2<i32>(0, -1)), 0) * (top * k);
    acc = acc + textureLoad(color_tex, clamp_px(p + vec2<i32>(-1, 0)), 0) * (left * k);
    acc = acc + textureLoad(color_tex, clamp_px(p + vec2<i32>(0, 1)), 0) * (bottom * k);
    acc = acc + textureLoad(color_tex, clamp_px(p + vec2<i32>(1, 0)), 0) * (right * k);
    return acc;
}
