// Depth of field: each pixel's circle of confusion grows with its distance from the focus
// (along the view axis for plane focus, from the eye for sphere focus); a disc of samples
// is gathered, and a nearer sample only counts where its own blur reaches this pixel, so
// sharp foreground does not smear and blurred foreground still spills over.
#import post_common.wgsl

const SAMPLES: i32 = 48;
// A sunflower spiral over the unit disc (xy offset, z its radius): sample i at radius
// sqrt((i + 0.5) / 48) and angle i × the golden angle, precomputed.
const DISC = array<vec3<f32>, 48>(
    vec3<f32>(0.10206, 0.00000, 0.10206),
    vec3<f32>(-0.13035, 0.11941, 0.17678),
    vec3<f32>(0.01995, -0.22734, 0.22822),
    vec3<f32>(0.16430, 0.21430, 0.27003),
    vec3<f32>(-0.30151, -0.05333, 0.30619),
    vec3<f32>(0.28561, -0.18168, 0.33850),
    vec3<f32>(-0.09553, 0.35537, 0.36799),
    vec3<f32>(-0.18219, -0.35079, 0.39528),
    vec3<f32>(0.39528, 0.14436, 0.42081),
    vec3<f32>(-0.41122, 0.16975, 0.44488),
    vec3<f32>(0.19824, -0.42362, 0.46771),
    vec3<f32>(0.14649, 0.46704, 0.48947),
    vec3<f32>(-0.44153, -0.25587, 0.51031),
    vec3<f32>(0.51796, -0.11387, 0.53033),
    vec3<f32>(-0.31610, 0.44962, 0.54962),
    vec3<f32>(-0.07303, -0.56355, 0.56826),
    vec3<f32>(0.44832, 0.37784, 0.58630),
    vec3<f32>(-0.60329, 0.02495, 0.60381),
    vec3<f32>(0.44006, -0.43791, 0.62082),
    vec3<f32>(-0.02944, 0.63670, 0.63738),
    vec3<f32>(-0.41871, -0.50176, 0.65352),
    vec3<f32>(0.66329, 0.08924, 0.66927),
    vec3<f32>(-0.56200, 0.39103, 0.68465),
    vec3<f32>(0.15357, -0.68264, 0.69970),
    vec3<f32>(0.35520, 0.61988, 0.71443),
    vec3<f32>(-0.69439, -0.22153, 0.72887),
    vec3<f32>(0.67451, -0.31164, 0.74302),
    vec3<f32>(-0.29221, 0.69823, 0.75691),
    vec3<f32>(-0.26079, -0.72508, 0.77055),
    vec3<f32>(0.69395, 0.36472, 0.78395),
    vec3<f32>(-0.77080, 0.20318, 0.79713),
    vec3<f32>(0.43813, -0.68139, 0.81009),
    vec3<f32>(0.13937, 0.81096, 0.82285),
    vec3<f32>(-0.66050, -0.51153, 0.83541),
    vec3<f32>(0.84490, -0.07000, 0.84779),
    vec3<f32>(-0.58400, 0.63129, 0.85999),
    vec3<f32>(0.00425, -0.87201, 0.87202),
    vec3<f32>(0.59387, 0.65465, 0.88388),
    vec3<f32>(-0.89177, -0.08265, 0.89559),
    vec3<f32>(0.72260, -0.54843, 0.90715),
    vec3<f32>(-0.16441, 0.90373, 0.91856),
    vec3<f32>(-0.49523, -0.78697, 0.92983),
    vec3<f32>(0.90750, 0.24871, 0.94097),
    vec3<f32>(-0.84696, 0.43464, 0.95197),
    vec3<f32>(0.33470, -0.90281, 0.96285),
    vec3<f32>(0.36709, 0.90175, 0.97361),
    vec3<f32>(-0.88942, -0.42151, 0.98425),
    vec3<f32>(0.95062, -0.29309, 0.99478)
);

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
        let o = DISC[i] * post.dof.w;
        let r = o.z;
        let q = clamp_px(p + vec2<i32>(round(o.xy)));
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
