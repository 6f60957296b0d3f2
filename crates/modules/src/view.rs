//! `View3D`: the graph's entry point for 3D scenes — camera, background, output size, engine.

use crate::calls::{SceneCall, ViewCall};
use ferromol_core::{
    key_of, Aabb, CallerSlot, Color, Context, Extent, FrameRequest, Memo, Module, ModuleBuilder,
    ModuleError, ModuleType, Param, ParamKind, ParamSpec, ParamValue, Versioned,
};
use ferromol_data::scene::{
    math, radius_at, Backfaces, Camera, Fog, Lights, Primitive, Projection, Scene, Xray,
};

/// Which engine a frontend should draw a view with.
pub const ENGINES: &[&str] = &["auto", "gpu", "cpu"];

/// How the GPU engine composites transparent objects (`transparency::mode`).
pub const TRANSPARENCY_MODES: &[&str] = &["wboit", "dpoit", "blended"];
/// Back faces of transparent objects (`transparency::backfaces`): each object's own
/// setting, or one mode for all.
pub const BACKFACE_MODES: &[&str] = &["per-object", "off", "on", "opaque"];
/// X-ray shading (`transparency::xray`): each object's own setting, or one mode for all.
pub const XRAY_MODES: &[&str] = &["per-object", "off", "on", "inverted"];

/// A 3D view: composes the objects of its renderers with a camera into a scene.
pub struct View3D {
    objects: CallerSlot<SceneCall>,
    width: Param<i64>,
    height: Param<i64>,
    background: Param<Color>,
    frame: Param<i64>,
    auto_fit: Param<bool>,
    projection: Param<String>,
    fov: Param<f64>,
    position: Param<[f32; 3]>,
    target: Param<[f32; 3]>,
    up: Param<[f32; 3]>,
    fog: Param<bool>,
    backfaces: Param<String>,
    xray: Param<String>,
    backdrop: crate::view_effects::BackdropParams,
    frames: u32,
    memo: Memo<Scene>,
}

/// Parameters of `View3D` (groups or names) that frontends read and the composed scene does not
/// depend on (`transparency::backfaces` and `::xray` do: they override object flags).
const FRONTEND_GROUPS: &[&str] = &[
    "marking::",
    "post::",
    "quality::",
    "transparency::mode",
    "transparency::dpoit_iterations",
];

impl Module for View3D {}

fn vec3(
    b: &mut ModuleBuilder<View3D>,
    name: &str,
    description: &str,
    v: [f32; 3],
) -> Param<[f32; 3]> {
    b.param(ParamSpec::new(
        name,
        description,
        ParamKind::Vec3,
        ParamValue::Vec3(v),
    ))
}

impl ModuleType for View3D {
    const NAME: &'static str = "View3D";
    const DESCRIPTION: &'static str =
        "a 3D view: camera, background and image size; frontends render it";

    fn build(b: &mut ModuleBuilder<Self>) -> Self {
        b.view();
        let objects =
            b.caller::<SceneCall>("objects", "what to draw (the last renderer of a chain)");
        b.data_callee::<ViewCall>("view", "the composed scene", Self::extent, Self::data);
        let width = b.int("width", "image width in pixels", 1920, 1, 65536);
        let height = b.int("height", "image height in pixels", 1080, 1, 65536);
        b.enumeration(
            "engine",
            "rendering engine: GPU raster, CPU ray tracer, or GPU when available",
            ENGINES,
            "auto",
        );
        // Screen-space effects, read by frontends (render settings, not scene data).
        crate::view_effects::declare_post(b);
        crate::view_marking::declare_marking(b);
        // Transparency: the compositing mode is read by the GPU frontend; back faces and
        // x-ray are applied to the scene's objects, so both engines see them.
        b.enumeration(
            "transparency::mode",
            "how the GPU composites transparent objects: weighted blended OIT (Mol*'s default), \
             dual depth peeling, or depth-sorted blending",
            TRANSPARENCY_MODES,
            "wboit",
        );
        b.int(
            "transparency::dpoit_iterations",
            "dual depth peeling iterations (each peels the nearest and farthest layer)",
            2,
            1,
            64,
        );
        let backfaces = b.enumeration(
            "transparency::backfaces",
            "back faces of transparent objects: hidden, transparent or opaque (per-object: as \
             each renderer sets it, hidden by default as in Mol*)",
            BACKFACE_MODES,
            "per-object",
        );
        let xray = b.enumeration(
            "transparency::xray",
            "x-ray shading: opacity fades towards faces seen head-on (inverted: towards the \
             silhouette); per-object: as each renderer sets it",
            XRAY_MODES,
            "per-object",
        );
        // Image quality, read by the frontends (both engines honour what they can).
        b.int(
            "quality::samples",
            "samples per pixel: jittered frames averaged on the GPU, jittered rays on the CPU",
            1,
            1,
            256,
        );
        b.int(
            "quality::ao_samples",
            "ambient-occlusion samples of the CPU engine (0: off)",
            0,
            0,
            1024,
        );
        b.enumeration(
            "quality::shadows",
            "shadows of the CPU engine",
            &["off", "hard", "soft"],
            "off",
        );
        View3D {
            objects,
            width,
            height,
            background: b.color(
                "background",
                "background colour (the first colour of gradients)",
                Color([1.0, 1.0, 1.0, 1.0]),
            ),
            frame: b.int(
                "frame",
                "the frame (time step) to show",
                0,
                0,
                i64::from(u32::MAX),
            ),
            auto_fit: b.bool(
                "camera::auto_fit",
                "frame the scene like Mol* on load (principal axes, whole scene visible)",
                true,
            ),
            projection: b.enumeration(
                "camera::projection",
                "projection",
                &["perspective", "orthographic"],
                "perspective",
            ),
            fov: b.float(
                "camera::fov",
                "vertical field of view in degrees",
                45.0,
                1.0,
                170.0,
            ),
            position: vec3(
                b,
                "camera::position",
                "eye position (when not auto-fitting)",
                [0.0, 0.0, 100.0],
            ),
            target: vec3(
                b,
                "camera::target",
                "point looked at (when not auto-fitting)",
                [0.0; 3],
            ),
            up: vec3(
                b,
                "camera::up",
                "up direction (when not auto-fitting)",
                [0.0, 1.0, 0.0],
            ),
            fog: b.bool("fog", "depth fog, as Mol* shows it", true),
            backfaces,
            xray,
            backdrop: crate::view_effects::BackdropParams::declare(b),
            frames: 1,
            memo: Memo::default(),
        }
    }
}

/// Every sphere centre and cylinder end of the scene with its radius, for framing.
fn sample_points(scene: &Scene) -> Vec<([f32; 3], f32)> {
    let mut pts = Vec::new();
    for o in &scene.objects {
        let f = o.style.size_factor;
        let local: Vec<([f32; 3], f32)> = match &o.primitive {
            Primitive::Spheres { centers, radii, .. } => centers
                .iter()
                .enumerate()
                .map(|(i, c)| (*c, radius_at(radii, i) * f))
                .collect(),
            Primitive::Cylinders {
                starts,
                ends,
                radii,
                ..
            } => starts
                .iter()
                .zip(ends)
                .enumerate()
                .flat_map(|(i, (s, e))| {
                    [(*s, radius_at(radii, i) * f), (*e, radius_at(radii, i) * f)]
                })
                .collect(),
            Primitive::Mesh { positions, .. } | Primitive::Points { positions, .. } => {
                positions.iter().map(|p| (*p, 0.0)).collect()
            }
            Primitive::Lines { starts, ends, .. } => {
                starts.iter().chain(ends).map(|p| (*p, 0.0)).collect()
            }
            Primitive::Text { labels, .. } => labels.iter().map(|l| (l.position, 0.0)).collect(),
        };
        for m in o.instance_transforms() {
            pts.extend(
                local
                    .iter()
                    .map(|(p, r)| (math::transform_point(&m, *p), *r)),
            );
        }
    }
    pts
}

/// Mol*'s framing: look along the axis of least extent with the largest extent horizontal,
/// centre the projected extents, and move in until the scene fits with a 15 % margin.
fn fit_camera(scene: &mut Scene, aspect: f32) {
    let pts = sample_points(scene);
    let centers: Vec<[f32; 3]> = pts.iter().map(|(p, _)| *p).collect();
    let Some((centroid, axes)) = ferromol_compute::principal_axes(&centers) else {
        return;
    };
    let (right, up, back) = (axes[0], axes[1], axes[2]);
    let local = |p: [f32; 3], c: [f32; 3]| {
        let d = math::sub(p, c);
        [math::dot(d, right), math::dot(d, up), math::dot(d, back)]
    };
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for (p, r) in &pts {
        let q = local(*p, centroid);
        for k in 0..3 {
            lo[k] = lo[k].min(q[k] - r);
            hi[k] = hi[k].max(q[k] + r);
        }
    }
    let shift = [
        0.5 * (lo[0] + hi[0]),
        0.5 * (lo[1] + hi[1]),
        0.5 * (lo[2] + hi[2]),
    ];
    let center = [0, 1, 2]
        .map(|k| centroid[k] + right[k] * shift[0] + up[k] * shift[1] + back[k] * shift[2]);
    let margin = 1.15;
    let t = (0.5 * scene.camera.fov_y_deg.to_radians()).tan();
    let aspect = aspect.max(1e-3);
    let (half_w, half_h) = (0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]));
    let depth = 0.5 * (hi[2] - lo[2]);
    let distance = match scene.camera.projection {
        // Every point must project inside the frustum: d ≥ z + |y|/t and d ≥ z + |x|/(t·aspect).
        Projection::Perspective => pts
            .iter()
            .map(|(p, r)| {
                let q = local(*p, center);
                let need_y = (q[1].abs() + r) * margin / t;
                let need_x = (q[0].abs() + r) * margin / (t * aspect);
                q[2] + r + need_x.max(need_y)
            })
            .fold(0.0f32, f32::max),
        // The visible height at the target distance is what an orthographic camera shows.
        Projection::Orthographic => (half_h * margin / t)
            .max(half_w * margin / (t * aspect))
            .max(depth * 2.0),
    }
    .max(depth + 1e-3);
    scene.camera.up = up;
    scene.camera.target = center;
    scene.camera.position = math::add(center, math::scale(back, distance));
    scene.camera.near = (distance - depth * 1.05).max(distance * 0.01);
    scene.camera.far = distance + depth * 1.05;
}

impl View3D {
    fn extent(&mut self, ctx: &Context, r: FrameRequest) -> Result<Extent, ModuleError> {
        let s = self.data(ctx, r)?;
        let b = s.data.bounds();
        Ok(Extent {
            frame_count: self.frames,
            bounds: (!b.is_empty()).then_some(Aabb {
                min: b.min,
                max: b.max,
            }),
        })
    }

    /// The scene at the view's own `frame` parameter (the request's frame is not used: the view
    /// decides what time it shows).
    fn data(&mut self, ctx: &Context, _r: FrameRequest) -> Result<Versioned<Scene>, ModuleError> {
        let frame = ctx.param(&self.frame) as u32;
        let objects = ctx.data(&self.objects, frame)?;
        self.frames = ctx.extent(&self.objects, frame)?.frame_count.max(1);
        // Marks, post effects, the compositing mode and the CPU engine's quality are read by
        // the frontends from the parameters; changing them must not make a new scene (a
        // viewer would upload all geometry again for a click).
        let key = key_of((
            objects.version,
            ctx.params_generation_except(FRONTEND_GROUPS),
        ));
        let aspect = ctx.param(&self.width) as f32 / ctx.param(&self.height).max(1) as f32;
        self.memo.get_or_try(key, objects.version.frame, || {
            let mut scene = Scene {
                objects: (*objects.data).clone(),
                camera: Camera {
                    fov_y_deg: ctx.param(&self.fov) as f32,
                    projection: if ctx.param(&self.projection) == "orthographic" {
                        Projection::Orthographic
                    } else {
                        Projection::Perspective
                    },
                    ..Camera::default()
                },
                lights: Lights::default(),
                background: ctx.param(&self.background).0,
                fog: None,
                backdrop: self.backdrop.backdrop(ctx, ctx.param(&self.background).0)?,
            };
            if ctx.param(&self.auto_fit) {
                fit_camera(&mut scene, aspect);
            } else {
                let c = Camera::look_at(
                    ctx.param(&self.position),
                    ctx.param(&self.target),
                    ctx.param(&self.up),
                );
                scene.camera = Camera {
                    fov_y_deg: scene.camera.fov_y_deg,
                    projection: scene.camera.projection,
                    ..c
                };
                let b = scene.bounds();
                if !b.is_empty() {
                    // Near and far follow the scene, whatever the eye.
                    let d = math::length(math::sub(b.center(), scene.camera.position));
                    scene.camera.near = (d - b.radius() * 1.5).max(d * 0.01).max(1e-3);
                    scene.camera.far = d + b.radius() * 1.5;
                }
            }
            if ctx.param(&self.fog) {
                scene.fog = Some(Fog::for_scene(&scene.camera, &scene.bounds()));
            }
            let backfaces = Backfaces::from_name(&ctx.param(&self.backfaces));
            let xray = Xray::from_name(&ctx.param(&self.xray));
            for o in &mut scene.objects {
                if let Some(b) = backfaces {
                    o.flags.backfaces = b;
                }
                if let Some(x) = xray {
                    o.flags.xray = x;
                }
            }
            Ok(scene)
        })
    }
}
