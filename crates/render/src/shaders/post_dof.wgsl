// Depth of field: each pixel's circle of confusion grows with its distance from the focus
// (along the view axis for plane focus, from the eye for sphere focus); a disc of samples
// is gathered, and a nearer sample only counts where its own blur reaches this pixel, so
// sharp foreground does not smear and blurred foreground still spills over.
#import post_common.wgsl

const SAMPLES: i32 = 48;
const GOLDEN_ANGLE: f32 = 2.39996323;

fn focus_distance(v: vec3<f32>) -> f32 {
    if post.dof2.x > 0.5 {
        return length(v);
    }
    return -v.z;
}

// Blur radius in pixels at pixel `p`, and its distance measure.
fn coc_at(p: vec2<i32>) -> vec2<f32> {
    let d = focus_distance(view_pos_at(p));
    let off = max(abs(d - post.dof.x) - post.dof.y, 0.0);
    return vec2<f32>(post.dof.w * clamp(off / post.dof.z, 0.0, 1.0), d);
}

// First pass: every pixel's circle of confusion and distance, so the gather reads them
// instead of reconstructing positions for each of its samples.
@fragment
fn fs_dof_coc(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(coc_at(vec2<i32>(pos.xy)), 0.0, 1.0);
}

fn coc(p: vec2<i32>) -> vec2<f32> {
    return textureLoad(aux_tex, p, 0).xy;
}

@fragment
fn fs_dof(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(pos.xy);
    let own = coc(p);
    var acc = textureLoad(color_tex, p, 0);
    var wsum = 1.0;
    if post.dof.w < 0.5 {
        return acc;
    }
    for (var i = 0; i < SAMPLES; i = i + 1) {
        // A sunflower spiral covering the largest blur disc evenly.
        let r = post.dof.w * sqrt((f32(i) + 0.5) / f32(SAMPLES));
        let a = f32(i) * GOLDEN_ANGLE;
        let q = clamp_px(p + vec2<i32>(round(vec2<f32>(cos(a), sin(a)) * r)));
        let other = coc(q);
        var reach = own.x;
        if other.y < own.y {
            reach = other.x;
        }
        // Soft by half a pixel; a sharp pixel (reach 0) takes no neighbour.
        let w = clamp(reach - r + 0.5, 0.0, 1.0);
        acc = acc + textureLoad(color_tex, q, 0) * w;
        wsum = wsum + w;
    }
    return acc / wsum;
}
