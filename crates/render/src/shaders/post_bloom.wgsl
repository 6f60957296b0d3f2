// Bloom: the glowing pixels (emissive objects, or everything above a luminance threshold)
// are downsampled through a chain of half-size levels, summed back up with a tent filter
// (each level weighted by the radius), and the glow is added to the image.
#import post_common.wgsl

fn lum(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// What glows at full-size pixel `q` (level.xy is the drawn size).
fn glow(q: vec2<i32>) -> vec4<f32> {
    let p = clamp(q, vec2<i32>(0), vec2<i32>(post.level.xy) - vec2<i32>(1));
    if post.bloom.z < 0.5 {
        // Emissive: the emissive pass's colour (each object's × its strength).
        // Cleared to transparent black, so colour already carries coverage and strength.
        return textureLoad(aux_tex, p, 0);
    }
    let c = textureLoad(color_tex, p, 0);
    let k = smoothstep(post.bloom.x, post.bloom.x + 0.1, lum(c.rgb));
    // The background glows too only when it is brighter than the threshold.
    return vec4<f32>(c.rgb * k, k);
}

// Level 0: the glow source at half size, a 2 × 2 box.
@fragment
fn fs_bloom_prefilter(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let q = vec2<i32>(pos.xy) * 2;
    return 0.25 * (glow(q) + glow(q + vec2<i32>(1, 0)) + glow(q + vec2<i32>(0, 1))
        + glow(q + vec2<i32>(1, 1)));
}

fn sample_level(uv: vec2<f32>) -> vec4<f32> {
    return textureSampleLevel(aux_tex, lin, uv, 0.0);
}

// Level k+1 from level k: four bilinear taps around the 2 × 2 block (a 4 × 4 tent).
@fragment
fn fs_bloom_down(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = 1.0 / post.level.xy;
    let uv = pos.xy * 2.0 * texel;
    return 0.25 * (sample_level(uv + vec2<f32>(-1.0, -1.0) * texel)
        + sample_level(uv + vec2<f32>(1.0, -1.0) * texel)
        + sample_level(uv + vec2<f32>(-1.0, 1.0) * texel)
        + sample_level(uv + vec2<f32>(1.0, 1.0) * texel));
}

// Upsampled sum at level k: this level weighted, plus the coarser sum through a 3 × 3 tent.
@fragment
fn fs_bloom_up(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let own = textureLoad(color_tex, vec2<i32>(pos.xy), 0) * post.level2.x;
    if post.level2.y < 0.5 {
        return own;
    }
    // The coarser level's texel k covers this level's texels 2k and 2k + 1 (whatever the
    // sizes' rounding), so tiles on the alignment grid sample what a one-shot render does.
    let dims = vec2<f32>(textureDimensions(aux_tex));
    let uv = pos.xy * 0.5 / dims;
    let t = 1.0 / dims;
    var s = sample_level(uv) * 4.0;
    s = s + (sample_level(uv + vec2<f32>(t.x, 0.0)) + sample_level(uv - vec2<f32>(t.x, 0.0))
        + sample_level(uv + vec2<f32>(0.0, t.y)) + sample_level(uv - vec2<f32>(0.0, t.y))) * 2.0;
    s = s + sample_level(uv + t) + sample_level(uv - t) + sample_level(uv + vec2<f32>(t.x, -t.y))
        + sample_level(uv + vec2<f32>(-t.x, t.y));
    return own + s / 16.0;
}

// The image plus the glow (level 0's sum, bilinear to full size).
@fragment
fn fs_bloom_composite(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let c = textureLoad(color_tex, vec2<i32>(pos.xy), 0);
    let g = textureSampleLevel(aux_tex, lin, pos.xy / (2.0 * vec2<f32>(textureDimensions(aux_tex))), 0.0)
        * post.bloom.y;
    return vec4<f32>(c.rgb + g.rgb, max(c.a, clamp(g.a, 0.0, 1.0)));
}
