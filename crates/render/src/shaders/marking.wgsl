// Marking composite (Mol*'s highlight and selection look): visible fragments of marked groups
// are tinted with the highlight or select colour, and a band `edge_scale` pixels wide around
// each marked region is drawn in that colour; where the marked region is hidden behind other
// geometry the band is drawn at the weaker ghost strength. Blended over the colour target.
//
// Inputs: the id pass of the marked objects drawn against their own depth (object + 1,
// instance, group, depth bits), the colour pass's depth (to tell visible from hidden), the
// per-group marks of every object (R8Uint, row-major) and each object's (offset, count) in
// them.

struct Marking {
    highlight: vec4<f32>,
    select_color: vec4<f32>,
    // tint strength, edge strength, ghost edge strength, depth tolerance
    params: vec4<f32>,
    // edge scale (px), width, height, marks texture width
    sizes: vec4<u32>,
};

@group(0) @binding(0) var<uniform> u: Marking;
@group(0) @binding(1) var ids: texture_2d<u32>;
// GLSL (WebGL2) cannot `textureLoad` a depth texture: there it is read as an unfilterable
// float texture through a nearest sampler, like the post passes do.
#ifdef DEPTH_AS_FLOAT
@group(0) @binding(2) var scene_depth: texture_2d<f32>;
@group(0) @binding(5) var depth_nearest: sampler;
#else
@group(0) @binding(2) var scene_depth: texture_depth_2d;
#endif
@group(0) @binding(3) var marks: texture_2d<u32>;
@group(0) @binding(4) var ranges: texture_2d<u32>;

const MARK_HIGHLIGHT: u32 = 1u;
const RANGES_WIDTH: u32 = 2048u;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn scene_depth_at(p: vec2<i32>) -> f32 {
#ifdef DEPTH_AS_FLOAT
    let uv = (vec2<f32>(p) + vec2<f32>(0.5)) / vec2<f32>(textureDimensions(scene_depth));
    return textureSampleLevel(scene_depth, depth_nearest, uv, 0.0).r;
#else
    return textureLoad(scene_depth, p, 0);
#endif
}

struct Sample {
    mark: u32,
    visible: bool,
};

fn sample_at(p: vec2<i32>) -> Sample {
    var s: Sample;
    s.mark = 0u;
    s.visible = false;
    let size = vec2<i32>(i32(u.sizes.y), i32(u.sizes.z));
    if any(p < vec2<i32>(0)) || any(p >= size) {
        return s;
    }
    let t = textureLoad(ids, p, 0);
    if t.x == 0u {
        return s;
    }
    let o = t.x - 1u;
    let r = textureLoad(ranges, vec2<i32>(i32(o % RANGES_WIDTH), i32(o / RANGES_WIDTH)), 0).xy;
    if t.z >= r.y {
        return s;
    }
    let k = r.x + t.z;
    let w = u.sizes.w;
    s.mark = textureLoad(marks, vec2<i32>(i32(k % w), i32(k / w)), 0).x;
    s.visible = bitcast<f32>(t.w) <= scene_depth_at(p) + u.params.w;
    return s;
}

// Hover wins over selection, as in Mol* (marker priority 1).
fn mark_color(m: u32) -> vec3<f32> {
    if (m & MARK_HIGHLIGHT) != 0u {
        return u.highlight.rgb;
    }
    return u.select_color.rgb;
}

@fragment
fn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let c = sample_at(p);
    if c.mark != 0u {
        if c.visible && u.params.x > 0.0 {
            return vec4<f32>(mark_color(c.mark), u.params.x);
        }
        discard;
    }
    let s = i32(u.sizes.x);
    var best = 0.0;
    var color = vec3<f32>(0.0);
    for (var dy = -s; dy <= s; dy++) {
        for (var dx = -s; dx <= s; dx++) {
            let n = sample_at(p + vec2<i32>(dx, dy));
            if n.mark != 0u {
                let a = select(u.params.z, u.params.y, n.visible);
                if a > best {
                    best = a;
                    color = mark_color(n.mark);
                }
            }
        }
    }
    if best <= 0.0 {
        discard;
    }
    return vec4<f32>(color, best);
}
