// Fragment outputs of the object shaders, one set per pass (chosen by defines):
//   (none)      colour only: opaque pass and plain blending;
//   OUT_WBOIT   weighted blended OIT: weighted premultiplied colour and revealage;
//   OUT_DPOIT   dual depth peeling: front colour, back colour and the next min-max depth;
//   OUT_TDEPTH  the nearest transparent surface's opacity (its depth goes to the depth
//               target), read by SSAO and outlines.
// The including shader provides `VsOut` (with `position`) and `surface(in, front) -> Surf`;
// FRAG_DEPTH marks primitives that write their own depth (impostors).

#ifdef OUT_DPOIT
// The previous peel's (−nearest, farthest) depth and accumulated front colour.
@group(2) @binding(0) var peel_depth: texture_2d<f32>;
@group(2) @binding(1) var peel_front: texture_2d<f32>;
#endif

struct FragOut {
#ifdef OUT_WBOIT
    @location(0) accum: vec4<f32>,
    @location(1) reveal: vec4<f32>,
#else
#ifdef OUT_DPOIT
    @location(0) front: vec4<f32>,
    @location(1) back: vec4<f32>,
    @location(2) depth: vec2<f32>,
#else
#ifdef OUT_TDEPTH
    @location(0) opacity: vec4<f32>,
#else
    @location(0) color: vec4<f32>,
#endif
#endif
#endif
#ifdef FRAG_DEPTH
    @builtin(frag_depth) frag_depth: f32,
#endif
};

#ifdef CONSERVATIVE_DEPTH
@early_depth_test(greater_equal)
#endif
@fragment
fn fs_main(in: VsOut, @builtin(front_facing) front: bool) -> FragOut {
    let s = surface(in, front);
    if !s.ok {
        discard;
    }
    var out: FragOut;
#ifdef FRAG_DEPTH
    out.frag_depth = s.depth;
#endif
    var c = s.color;
    if OPAQUE_OUT {
        c.a = 1.0;
    }
#ifdef OUT_WBOIT
    // Mol*'s weight: opacity times (1 − depth)², kept within [0.01, 1].
    let w = c.a * clamp(pow(1.0 - s.depth, 2.0), 0.01, 1.0);
    out.accum = vec4<f32>(c.rgb * c.a * w, c.a * w);
    out.reveal = vec4<f32>(c.a);
#else
#ifdef OUT_DPOIT
    // Dual depth peeling (Bavoil & Myers): every target blends with MAX, so fragments that
    // are not this peel's nearest or farthest layer write values that never win.
    let p = vec2<i32>(in.position.xy);
    let last = textureLoad(peel_depth, p, 0).xy;
    let last_front = textureLoad(peel_front, p, 0);
    let nearest = -last.x;
    let farthest = last.y;
    let d = s.depth;
    out.depth = vec2<f32>(-2.0);
    out.front = last_front;
    out.back = vec4<f32>(0.0);
    if d < nearest || d > farthest {
        // Peeled by an earlier pass.
        return out;
    }
    if d > nearest && d < farthest {
        // Still inside: a candidate for the next peel.
        out.depth = vec2<f32>(-d, d);
        return out;
    }
    if d == nearest {
        // Front to back, under the layers already peeled in front.
        let t = 1.0 - last_front.a;
        out.front = vec4<f32>(last_front.rgb + c.rgb * c.a * t, 1.0 - t * (1.0 - c.a));
    } else {
        out.back = c;
    }
#else
#ifdef OUT_TDEPTH
    out.opacity = vec4<f32>(c.a);
#else
    out.color = c;
#endif
#endif
#endif
    return out;
}
