// Text labels: camera-facing glyph quads cut from the signed-distance-field atlas, with an
// optional background box; unlit (fog only). Sizes are world units or pixels per em.
#import common.wgsl

@group(2) @binding(0) var atlas: texture_2d<f32>;

const FLAG_TEXT_PIXELS: u32 = 32u;
// Keep equal to ferromol_data::scene::text::{EM_PX, SPREAD}.
const EM_PX: f32 = 40.0;
const SPREAD: f32 = 5.0;

struct VsOut {
    @builtin(position) position: vec4<f32>,
    // Atlas pixel coordinates.
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) group: u32,
    @location(2) @interpolate(flat) background: vec4<f32>,
    // x: 1 for a glyph, 0 for a background box; y: atlas pixels per screen pixel.
    @location(3) @interpolate(flat) kind_scale: vec2<f32>,
    @location(4) view_z: f32,
};

@vertex
fn vs_main(
    @builtin(vertex_index) vi: u32,
    @location(0) anchor: vec4<f32>,
    @location(1) rect: vec4<f32>,
    @location(2) uv: vec4<f32>,
    @location(3) background: vec4<f32>,
    @location(4) group: u32,
) -> VsOut {
    var out: VsOut;
    let corner = vec2<f32>(f32(vi & 1u), f32((vi >> 1u) & 1u));
    let ortho = frame.proj[3][3] > 0.5;
    var p = to_view(anchor.xyz);
    // Towards the camera along the eye ray, so the label stays over its anchor.
    if ortho {
        p.z = p.z + anchor.w;
    } else {
        p = p + normalize(-p) * anchor.w;
    }
    let w = frame.proj[2][3] * p.z + frame.proj[3][3];
    let world_per_px = 2.0 * w / (frame.proj[1][1] * frame.viewport.y);
    var em = object.params.w * object.params.z;
    if (object.ids.w & FLAG_TEXT_PIXELS) != 0u {
        em = em * world_per_px;
    } else {
        em = em * instance.scale.x;
    }
    let e = mix(rect.xy, rect.zw, corner);
    p = vec3<f32>(p.xy + e * em, p.z);
    out.position = frame.proj * vec4<f32>(p, 1.0);
    out.uv = vec2<f32>(mix(uv.x, uv.z, corner.x), mix(uv.w, uv.y, corner.y));
    out.group = group;
    out.background = background;
    let glyph = select(0.0, 1.0, uv.z > uv.x);
    out.kind_scale = vec2<f32>(glyph, EM_PX * world_per_px / max(em, 1e-12));
    out.view_z = p.z;
    return out;
}

fn texel(x: i32, y: i32) -> f32 {
    let size = vec2<i32>(textureDimensions(atlas));
    if x < 0 || y < 0 || x >= size.x || y >= size.y {
        return 0.0;
    }
    return textureLoad(atlas, vec2<i32>(x, y), 0).r;
}

// Bilinear field value, as GlyphAtlas::sample computes it.
fn field(uv: vec2<f32>) -> f32 {
    let q = uv - vec2<f32>(0.5);
    let f0 = floor(q);
    let f = q - f0;
    let i = vec2<i32>(f0);
    let top = texel(i.x, i.y) * (1.0 - f.x) + texel(i.x + 1, i.y) * f.x;
    let bottom = texel(i.x, i.y + 1) * (1.0 - f.x) + texel(i.x + 1, i.y + 1) * f.x;
    return top * (1.0 - f.y) + bottom * f.y;
}

// The label colour at a fragment, or alpha < 0 where nothing is drawn: boxes are solid; on
// a box glyph edges blend into it; without one, opaque objects cut at half coverage.
fn label_color(in: VsOut) -> vec4<f32> {
    let text = group_color(in.group);
    if in.kind_scale.x < 0.5 {
        return in.background;
    }
    let d = (field(in.uv) - 0.5) * 2.0 * SPREAD;
    let cov = clamp(d / max(in.kind_scale.y, 1e-6) + 0.5, 0.0, 1.0);
    if in.background.a > 0.0 {
        if cov <= 0.0 {
            return vec4<f32>(-1.0);
        }
        return mix(in.background, text, cov);
    }
    if object.params.x < 1.0 {
        if cov <= 0.0 {
            return vec4<f32>(-1.0);
        }
        return vec4<f32>(text.rgb, text.a * cov);
    }
    if cov < 0.5 {
        return vec4<f32>(-1.0);
    }
    return text;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let c = label_color(in);
    if c.a < 0.0 {
        discard;
    }
    return out_color(fog(c.rgb, in.view_z), c.a);
}

@fragment
fn fs_pick(in: VsOut) -> @location(0) vec4<u32> {
    if label_color(in).a < 0.0 {
        discard;
    }
    return pick_value(in.group, in.position.z);
}
