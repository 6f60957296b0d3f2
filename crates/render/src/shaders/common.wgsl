// Shared declarations: frame uniforms (group 0), object + instance data (group 1),
// colour lookup from the style data texture, output helpers (lighting: lighting.wgsl).

struct Frame {
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
    inv_proj: mat4x4<f32>,
    // x, y: target size in pixels; z, w: reciprocals.
    viewport: vec4<f32>,
    // xyz: unit vector towards the light in view space.
    light_dir: array<vec4<f32>, 4>,
    // rgb: colour times intensity.
    light_color: array<vec4<f32>, 4>,
    // x: ambient, y: light count, z: fog start, w: fog end.
    ambient_fog: vec4<f32>,
    // rgb: fog colour, a: 1 when fog is on.
    fog_color: vec4<f32>,
};

struct Object {
    // x: ambient, y: diffuse, z: specular multipliers; w unused.
    material: vec4<f32>,
    // x: metalness, y: roughness; zw unused.
    pbr: vec4<f32>,
    // x: alpha, y: emissive, z: size factor, w: pixel size (points, lines).
    params: vec4<f32>,
    uniform_color: vec4<f32>,
    // x: object id, y: colour mode (0 uniform, 1 per group, 2 per instance, 3 per group in
    // each instance), z: colour texture width, w: flags (1 flat, 2 unlit).
    ids: vec4<u32>,
    // x: number of colours in the texture, y: colours per instance (mode 3).
    counts: vec4<u32>,
};

struct Instance {
    model: mat4x4<f32>,
    // Inverse transpose of model's linear part, for normals.
    normal_mat: mat4x4<f32>,
    // x: instance index.
    ids: vec4<u32>,
    // x: uniform scale of model (radii, widths).
    scale: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> object: Object;
@group(1) @binding(1) var colors: texture_2d<f32>;
@group(1) @binding(2) var<uniform> instance: Instance;

const FLAG_FLAT: u32 = 1u;
const FLAG_UNLIT: u32 = 2u;
const FLAG_XRAY: u32 = 32u;
const FLAG_XRAY_INVERTED: u32 = 64u;

// Which surface a pipeline draws: 0 the nearest (opaque and id passes), 1 front faces only,
// 2 back faces only (the exit side of impostors, back-facing triangles). Transparent
// objects are drawn once per face so both sides of a sphere reach the blending.
override FACE: u32 = 0u;
// Back faces drawn in the opaque pass (backfaces "opaque"): written at full opacity.
override OPAQUE_OUT: bool = false;

// What a primitive's fragment shows: colour with opacity, window depth, and whether the
// fragment exists in this pipeline's face.
struct Surf {
    color: vec4<f32>,
    depth: f32,
    ok: bool,
};

// The colour of `group` in this instance, from the style data texture.
fn group_color(group: u32) -> vec4<f32> {
    let mode = object.ids.y;
    if mode == 0u {
        return object.uniform_color;
    }
    var idx = group;
    if mode == 2u {
        idx = instance.ids.x;
    } else if mode == 3u {
        // As `ColorSource::index`: group and instance clamped to the table.
        let n = max(object.counts.y, 1u);
        idx = min(instance.ids.x, (object.counts.x - 1u) / n) * n + min(group, n - 1u);
    }
    idx = min(idx, object.counts.x - 1u);
    let w = object.ids.z;
    return textureLoad(colors, vec2<i32>(i32(idx % w), i32(idx / w)), 0);
}

// The view-space model-view transform of a point.
fn to_view(p: vec3<f32>) -> vec3<f32> {
    return (frame.view * (instance.model * vec4<f32>(p, 1.0))).xyz;
}

// Normal (view space) of a model-space normal.
fn normal_to_view(n: vec3<f32>) -> vec3<f32> {
    return normalize((frame.view * (instance.normal_mat * vec4<f32>(n, 0.0))).xyz);
}

// The eye ray through a view-space point (e.g. an interpolated impostor vertex, exact on
// its plane): from the eye for perspective, along -z for orthographic projections.
struct Ray {
    origin: vec3<f32>,
    dir: vec3<f32>,
};

fn view_ray(p: vec3<f32>) -> Ray {
    var r: Ray;
    if frame.proj[3][3] > 0.5 {
        r.origin = vec3<f32>(p.xy, 0.0);
        r.dir = vec3<f32>(0.0, 0.0, -1.0);
    } else {
        r.origin = vec3<f32>(0.0);
        r.dir = normalize(p);
    }
    return r;
}

// Window depth of a view-space point.
// Tile adjustments only touch x and y, so the z and w rows suffice.
fn view_depth(p: vec3<f32>) -> f32 {
    let z = frame.proj[2][2] * p.z + frame.proj[3][2];
    let w = frame.proj[2][3] * p.z + frame.proj[3][3];
    return z / w;
}

// Final colour output with the object's opacity.
// Linear depth fog between the frame's fog start and end (view-space distances), when on.
fn fog(rgb: vec3<f32>, view_z: f32) -> vec3<f32> {
    if frame.fog_color.a <= 0.5 {
        return rgb;
    }
    let f = clamp((-view_z - frame.ambient_fog.z) / max(frame.ambient_fog.w - frame.ambient_fog.z, 1e-6), 0.0, 1.0);
    return mix(rgb, frame.fog_color.rgb, f);
}

fn out_color(rgb: vec3<f32>, a: f32) -> vec4<f32> {
    return vec4<f32>(rgb, a * object.params.x);
}

// Final colour of a lit surface: the object's opacity, scaled by the view angle for x-ray
// objects (Mol*'s xrayShaded with falloff 1, kept strictly between 0 and 1).
fn out_color_lit(rgb: vec3<f32>, a: f32, n: vec3<f32>, view_pos: vec3<f32>) -> vec4<f32> {
    var alpha = a * object.params.x;
    let f = object.ids.w;
    if (f & (FLAG_XRAY | FLAG_XRAY_INVERTED)) != 0u {
        var v = normalize(-view_pos);
        if frame.proj[3][3] > 0.5 {
            v = vec3<f32>(0.0, 0.0, 1.0);
        }
        let c = min(abs(dot(normalize(n), v)), 1.0);
        if (f & FLAG_XRAY) != 0u {
            alpha = alpha * (1.0 - c);
        } else {
            alpha = alpha * c;
        }
        alpha = clamp(alpha, 0.001, 0.999);
    }
    return vec4<f32>(rgb, alpha);
}

// Id-pass output: object id + 1 (0 is background), instance, group, depth bits.
fn pick_value(group: u32, depth: f32) -> vec4<u32> {
    return vec4<u32>(object.ids.x + 1u, instance.ids.x, group, bitcast<u32>(depth));
}
