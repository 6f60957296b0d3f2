// Physically based lighting (Mol*'s metalness/roughness model): GGX microfacet specular with
// Smith height-correlated visibility and Schlick Fresnel, Lambert diffuse scaled by
// (1 - F) so reflected and refracted light never exceed the incoming light, camera-fixed
// directional lights, and an ambient term split into diffuse and split-sum specular parts.
// The CPU ray tracer's `brdf.rs` evaluates the same formulas.
#import common.wgsl

const PI: f32 = 3.14159265;
// Mol*'s floor on roughness: keeps highlights of perfect impostor normals finite.
const MIN_ROUGHNESS: f32 = 0.0525;

// Schlick's Fresnel at cosine `c` between the half vector and the view.
fn fresnel_schlick(f0: vec3<f32>, c: f32) -> vec3<f32> {
    return f0 + (vec3<f32>(1.0) - f0) * pow(1.0 - clamp(c, 0.0, 1.0), 5.0);
}

// GGX (Trowbridge-Reitz) normal distribution for alpha = roughness squared.
fn ggx_distribution(a: f32, ndh: f32) -> f32 {
    let a2 = a * a;
    let d = ndh * ndh * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

// Smith height-correlated visibility term, G / (4 n.l n.v).
fn smith_visibility(a: f32, ndl: f32, ndv: f32) -> f32 {
    let a2 = a * a;
    let gv = ndl * sqrt(ndv * ndv * (1.0 - a2) + a2);
    let gl = ndv * sqrt(ndl * ndl * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-6);
}

// Karis' analytic fit of the split-sum environment BRDF: the fraction of uniform ambient
// light a specular lobe reflects towards the viewer.
fn env_brdf(f0: vec3<f32>, roughness: f32, ndv: f32) -> vec3<f32> {
    let c0 = vec4<f32>(-1.0, -0.0275, -0.572, 0.022);
    let c1 = vec4<f32>(1.0, 0.0425, 1.04, -0.04);
    let r = roughness * c0 + c1;
    let a004 = min(r.x * r.x, exp2(-9.28 * ndv)) * r.x + r.y;
    let ab = vec2<f32>(-1.04, 1.04) * a004 + r.zw;
    return f0 * ab.x + vec3<f32>(ab.y);
}

// Lit colour of `base` with unit normal `n` and unit view vector `v` (both facing the
// viewer). Light colours are premultiplied by pi (Mol*'s punctual-light convention), so a
// white light at normal incidence on a matte surface returns the base colour.
fn pbr_light(base: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let m = object.material;
    let metal = clamp(object.pbr.x, 0.0, 1.0);
    let rough = clamp(object.pbr.y, MIN_ROUGHNESS, 1.0);
    let a = rough * rough;
    let diff_col = base * (1.0 - metal);
    let f0 = mix(vec3<f32>(0.04), base, metal);
    let ndv = clamp(dot(n, v), 1e-4, 1.0);
    let env = env_brdf(f0, rough, ndv);
    var c = frame.ambient_fog.x * m.x * (diff_col * (vec3<f32>(1.0) - env) + env * m.z);
    let count = u32(frame.ambient_fog.y);
    for (var i = 0u; i < 4u; i = i + 1u) {
        if i >= count {
            break;
        }
        let l = frame.light_dir[i].xyz;
        let ndl = dot(n, l);
        if ndl <= 0.0 {
            continue;
        }
        let h = normalize(l + v);
        let f = fresnel_schlick(f0, dot(v, h));
        let spec = f * (PI * ggx_distribution(a, max(dot(n, h), 0.0)) * smith_visibility(a, ndl, ndv));
        let diffuse = diff_col * (vec3<f32>(1.0) - f);
        c = c + frame.light_color[i].rgb * ndl * (diffuse * m.y + spec * m.z);
    }
    return c;
}

// Lit colour of a surface point, then emissive mix and linear fog.
fn shade(base: vec3<f32>, n_in: vec3<f32>, view_pos: vec3<f32>) -> vec3<f32> {
    var c: vec3<f32>;
    if (object.ids.w & FLAG_UNLIT) != 0u {
        c = base;
    } else {
        var n = normalize(n_in);
        // The eye direction; orthographic views look along -z everywhere.
        var v = normalize(-view_pos);
        if frame.proj[3][3] > 0.5 {
            v = vec3<f32>(0.0, 0.0, 1.0);
        }
        if dot(n, v) < 0.0 {
            n = -n;
        }
        c = pbr_light(base, n, v);
    }
    c = mix(c, base, object.params.y);
    return fog(c, view_pos.z);
}
