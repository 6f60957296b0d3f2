//! The two-level scene: per-object geometry BVHs plus an instance-level BVH over
//! (object, transform) pairs; camera rays, nearest hits and shadow queries in world space.

use crate::bvh::{self, Bounds, Bvh, Primitives, RayBox};
use crate::geom::{Geometry, LocalRay, NO_ELEMENT};
use crate::pixel::PixelPrimitive;
use crate::vec3::{v3, V3};
use ferromol_data::scene::{
    math, Backfaces, ColorSource, Mat4, Material, Primitive, Projection, Scene, Xray,
};
use rayon::prelude::*;

/// What a ray hit, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) world ray.
    pub t: f32,
    /// World position.
    pub position: V3,
    /// Unit world normal (geometric orientation, not yet facing the viewer).
    pub normal: V3,
    /// Object index in the scene.
    pub object: u32,
    /// Instance index within the object.
    pub instance: u32,
    /// Group id of the element hit.
    pub group: u32,
    /// Index of the element hit in its object's BVH order (a hint for rays leaving it).
    pub element: u32,
}

/// The nearest hit while tracing: t, local normal, group, element, instance slot.
pub(crate) type LocalBest = (f32, V3, u32, u32, usize);

/// The styling of one object, resolved the way the raster engine resolves it.
pub struct ObjectStyle {
    /// Colours by group and instance; all but a uniform colour quantised to RGBA8 like the
    /// raster engine's data texture, and never empty.
    pub colors: ColorSource,
    /// Lighting material.
    pub material: Material,
    /// Opacity in `[0, 1]`.
    pub alpha: f32,
    /// Emissive strength in `[0, 1]`.
    pub emissive: f32,
    /// Skip lighting.
    pub unlit: bool,
    /// Reported by picking.
    pub pickable: bool,
    /// How back faces show when the object is transparent.
    pub backfaces: Backfaces,
    /// X-ray shading.
    pub xray: Xray,
}

impl ObjectStyle {
    /// Whether the object is see-through (opacity below 1 or x-ray), as in the raster engine.
    pub fn transparent(&self) -> bool {
        self.alpha < 1.0 || self.xray != Xray::Off
    }

    /// The opacity of a hit with geometric `normal` on a ray along `dir`, or `None` where
    /// the object hides its back faces; the raster engine's backface and x-ray rules.
    pub fn hit_alpha(&self, normal: V3, dir: V3) -> Option<f32> {
        if !self.transparent() {
            return Some(1.0);
        }
        let cos = normal.dot(dir);
        if cos > 0.0 {
            match self.backfaces {
                Backfaces::Off => return None,
                Backfaces::Opaque => return Some(1.0),
                Backfaces::On => {}
            }
        }
        Some(self.xray.alpha(self.alpha, cos))
    }

    /// The RGBA colour of `group` in `instance`.
    #[inline]
    pub fn color(&self, instance: u32, group: u32) -> [f32; 4] {
        self.colors.colors()[self.colors.index(instance, group)]
    }
}

fn quantize(c: [f32; 4]) -> [f32; 4] {
    c.map(|x| (x.clamp(0.0, 1.0) * 255.0 + 0.5).floor() / 255.0)
}

/// One placed object: the object index and its transforms.
#[derive(Clone, Copy, Debug)]
pub struct Instance {
    /// Object index.
    pub object: u32,
    /// Instance index within the object.
    pub index: u32,
    /// Object to world.
    pub to_world: Mat4,
    /// World to object.
    pub to_object: Mat4,
    /// Inverse transpose of the linear part (normals to world).
    pub normal_mat: Mat4,
    /// Whether `to_world` is the identity (rays need no transform).
    pub identity: bool,
}

struct InstanceBounds<'a>(&'a [Bounds]);

impl Primitives for InstanceBounds<'_> {
    fn count(&self) -> usize {
        self.0.len()
    }
    fn bounds(&self, i: usize) -> Bounds {
        self.0[i]
    }
}

/// Camera data for generating primary rays and window depths exactly like the raster engine.
#[derive(Clone, Copy, Debug)]
pub struct CameraRays {
    /// Inverse of `proj · view` for the image aspect.
    pub inv_view_proj: Mat4,
    /// `proj · view`.
    pub view_proj: Mat4,
    /// Eye position.
    pub eye: V3,
    /// Unit view direction.
    pub forward: V3,
    /// Orthographic projection.
    pub ortho: bool,
    /// Image width and height.
    pub size: (u32, u32),
    /// World points on the near (`[0]`) and far (`[1]`) planes at NDC (0, 0), and their
    /// changes per unit NDC x and y: both planes map affinely from NDC, so a ray needs no
    /// matrix inverse per pixel.
    pub(crate) planes: [[V3; 3]; 2],
}

impl CameraRays {
    /// The ray through window position `(fx, fy)` (pixels, top-left origin): origin on the
    /// near plane, unit direction, and the distance to the far plane.
    #[inline]
    pub fn ray(&self, fx: f32, fy: f32) -> (V3, V3, f32) {
        let nx = fx / self.size.0 as f32 * 2.0 - 1.0;
        let ny = 1.0 - fy / self.size.1 as f32 * 2.0;
        let at = |k: usize| {
            let [o, dx, dy] = self.planes[k];
            o + dx * nx + dy * ny
        };
        let (a, b) = (at(0), at(1));
        let d = b - a;
        let far = d.length();
        (a, d * (1.0 / far), far)
    }

    /// Window depth in `[0, 1]` of a world point (wgpu convention, 0 = near plane).
    #[inline]
    pub fn depth(&self, p: V3) -> f32 {
        let c = math::transform_vec4(&self.view_proj, [p.x, p.y, p.z, 1.0]);
        c[2] / c[3]
    }
}

/// A scene prepared for ray tracing: BVHs built, styles resolved, lights in world space.
pub struct Tracer {
    /// Geometry per scene object (`Geometry::Empty` for hidden or untraceable ones).
    pub geometry: Vec<Geometry>,
    /// Style per scene object.
    pub styles: Vec<ObjectStyle>,
    /// All instances of visible objects.
    pub instances: Vec<Instance>,
    /// Hierarchy over `instances` (leaves index `instances` directly).
    pub top: Bvh,
    /// The scene without its objects: camera, lights, background, fog.
    pub settings: Scene,
    /// World bounds of everything traceable.
    pub bounds: Bounds,
    /// Offset for secondary ray origins, relative to the scene size.
    pub epsilon: f32,
    /// Points and lines, turned into quads per image size.
    pub pixel_primitives: Vec<PixelPrimitive>,
    /// Text labels, placed per image size.
    pub text_primitives: Vec<crate::text::TextPrimitive>,
}

impl Tracer {
    /// Builds every object's BVH (objects in parallel, each build parallel inside) and the
    /// instance BVH over them.
    pub fn new(scene: &Scene) -> Tracer {
        let geometry: Vec<Geometry> = scene
            .objects
            .par_iter()
            .map(|o| {
                if o.flags.visible && o.primitive.validate().is_ok() {
                    Geometry::new(&o.primitive, o.style.size_factor, o.flags.flat_shaded)
                } else {
                    Geometry::Empty
                }
            })
            .collect();
        let styles = scene
            .objects
            .iter()
            .map(|o| {
                let s = &o.style;
                let colors = match &s.color {
                    ColorSource::Uniform(c) => ColorSource::Uniform(*c),
                    c if c.colors().is_empty() => ColorSource::Uniform([1.0; 4]),
                    c => c.map(quantize),
                };
                let material = s.material;
                // Points and lines are never lit by the raster engine.
                let pixel_sized = matches!(
                    o.primitive,
                    Primitive::Points { .. } | Primitive::Lines { .. }
                ) || crate::text::is_text(o);
                ObjectStyle {
                    colors,
                    material,
                    alpha: s.alpha.clamp(0.0, 1.0),
                    emissive: s.emissive.clamp(0.0, 1.0),
                    unlit: o.flags.unlit || pixel_sized,
                    pickable: o.flags.pickable,
                    backfaces: o.flags.backfaces,
                    xray: o.flags.xray,
                }
            })
            .collect();
        let mut instances = Vec::new();
        let mut inst_bounds = Vec::new();
        for (oi, o) in scene.objects.iter().enumerate() {
            let local = geometry[oi].bounds();
            if local.min.x > local.max.x {
                continue;
            }
            let lb = ferromol_data::scene::Aabb {
                min: local.min.arr(),
                max: local.max.arr(),
            };
            for (ii, m) in o.instance_transforms().iter().enumerate() {
                let Some(inv) = math::invert(m) else { continue };
                let mut normal_mat = math::transpose(&inv);
                normal_mat[3] = [0.0, 0.0, 0.0, 1.0];
                for col in normal_mat.iter_mut().take(3) {
                    col[3] = 0.0;
                }
                let wb = lb.transformed(m);
                inst_bounds.push(Bounds {
                    min: V3::from(wb.min),
                    max: V3::from(wb.max),
                });
                instances.push(Instance {
                    object: oi as u32,
                    index: ii as u32,
                    to_world: *m,
                    to_object: inv,
                    normal_mat,
                    identity: *m == math::IDENTITY,
                });
            }
        }
        let (top, order) = bvh::build(&InstanceBounds(&inst_bounds));
        let instances: Vec<Instance> = order.iter().map(|&i| instances[i as usize]).collect();
        let bounds = top.bounds;
        let size = if bounds.min.x <= bounds.max.x {
            (bounds.max - bounds.min).length().max(1e-3)
        } else {
            1.0
        };
        let pixel_primitives = scene
            .objects
            .iter()
            .enumerate()
            .filter_map(|(i, o)| {
                let size = match &o.primitive {
                    Primitive::Points { size_px, .. } => *size_px,
                    Primitive::Lines { width_px, .. } => *width_px,
                    _ => return None,
                };
                (o.flags.visible
                    && o.primitive.validate().is_ok()
                    && o.primitive.element_count() > 0)
                    .then(|| PixelPrimitive {
                        object: i as u32,
                        primitive: o.primitive.clone(),
                        size_px: size * o.style.size_factor,
                        transforms: o.instance_transforms(),
                        pickable: o.flags.pickable,
                    })
            })
            .collect();
        Tracer {
            text_primitives: crate::text::collect(scene),
            pixel_primitives,
            geometry,
            styles,
            instances,
            top,
            settings: Scene {
                objects: Vec::new(),
                camera: scene.camera.clone(),
                lights: scene.lights.clone(),
                background: scene.background,
                fog: scene.fog,
                backdrop: scene.backdrop.clone(),
            },
            bounds,
            epsilon: size * 2e-5,
        }
    }

    /// Bytes held by geometry and hierarchies (the tracer's scene memory).
    pub fn bytes(&self) -> usize {
        self.geometry.iter().map(Geometry::bytes).sum::<usize>()
            + self.top.bytes()
            + self.instances.len() * std::mem::size_of::<Instance>()
    }

    /// Primary-ray camera data for a `width × height` image.
    pub fn camera_rays(&self, width: u32, height: u32) -> CameraRays {
        let cam = &self.settings.camera;
        let aspect = width as f32 / height.max(1) as f32;
        let view_proj = math::mul(&cam.projection_matrix(aspect), &cam.view_matrix());
        let inv_view_proj = math::invert(&view_proj).unwrap_or(math::IDENTITY);
        let un = |x: f32, y: f32, z: f32| {
            let p = math::transform_vec4(&inv_view_proj, [x, y, z, 1.0]);
            v3(p[0] / p[3], p[1] / p[3], p[2] / p[3])
        };
        let plane = |z: f32| {
            let o = un(0.0, 0.0, z);
            [o, un(1.0, 0.0, z) - o, un(0.0, 1.0, z) - o]
        };
        CameraRays {
            planes: [plane(0.0), plane(1.0)],
            inv_view_proj,
            view_proj,
            eye: V3::from(cam.position),
            forward: V3::from(cam.forward()),
            ortho: cam.projection == Projection::Orthographic,
            size: (width, height),
        }
    }

    #[inline]
    fn local_ray(inst: &Instance, o: V3, d: V3) -> (LocalRay, f32) {
        if inst.identity {
            return (LocalRay { o, d }, 1.0);
        }
        let lo = V3::from(math::transform_point(&inst.to_object, o.arr()));
        let ld = V3::from(math::transform_vector(&inst.to_object, d.arr()));
        let len = ld.length();
        (
            LocalRay {
                o: lo,
                d: ld * (1.0 / len),
            },
            len,
        )
    }

    /// Nearest hit of the unit ray `o + t d` with `t` in `(tmin, tmax)`; `pick_only`
    /// skips objects that are not pickable.
    pub fn intersect(&self, o: V3, d: V3, tmin: f32, tmax: f32, pick_only: bool) -> Option<Hit> {
        let mut tmax = tmax;
        let mut best: Option<(f32, V3, u32, u32, usize)> = None;
        if let [inst] = self.instances.as_slice() {
            // One instance (the common case): no instance hierarchy to walk.
            if !pick_only || self.styles[inst.object as usize].pickable {
                let (lr, len) = Self::local_ray(inst, o, d);
                if let Some(h) =
                    self.geometry[inst.object as usize].intersect(&lr, tmin * len, tmax * len)
                {
                    best = Some((h.t / len, h.normal, h.group, h.element, 0));
                }
            }
            return best.map(|b| self.world_hit(o, d, b));
        }
        let rb = RayBox::new(o, d);
        self.top
            .traverse_with::<false>(&rb, tmin, &mut tmax, |first, count, tmax| {
                for k in first as usize..(first + count) as usize {
                    let inst = &self.instances[k];
                    if pick_only && !self.styles[inst.object as usize].pickable {
                        continue;
                    }
                    let (lr, len) = Self::local_ray(inst, o, d);
                    if let Some(h) =
                        self.geometry[inst.object as usize].intersect(&lr, tmin * len, *tmax * len)
                    {
                        *tmax = h.t / len;
                        best = Some((*tmax, h.normal, h.group, h.element, k));
                    }
                }
                false
            });
        best.map(|b| self.world_hit(o, d, b))
    }

    /// The world-space hit from the nearest local one.
    #[inline]
    pub(crate) fn world_hit(&self, o: V3, d: V3, (t, n, group, element, k): LocalBest) -> Hit {
        let inst = &self.instances[k];
        let normal = if inst.identity {
            n
        } else {
            V3::from(math::transform_vector(&inst.normal_mat, n.arr())).normalize()
        };
        Hit {
            t,
            position: o + d * t,
            normal,
            object: inst.object,
            instance: inst.index,
            group,
            element,
        }
    }

    /// Whether anything blocks the unit ray within `(tmin, tmax)`.
    pub fn occluded(&self, o: V3, d: V3, tmin: f32, tmax: f32) -> bool {
        self.occluded_from(o, d, tmin, tmax, None)
    }

    /// How many of the unit rays `dirs` from the common origin `o` nothing blocks within
    /// `(0, tmax)`, leaving the surface at `from`: the same count as [`Tracer::occluded_from`]
    /// ray by ray, traced as packets (see [`crate::packet`]) for one untransformed sphere
    /// object when there are at least [`crate::packet::PACKET_MIN`] of them.
    pub fn open_count_from(&self, o: V3, dirs: &[V3], tmax: f32, from: Option<&Hit>) -> u32 {
        if let [inst] = self.instances.as_slice() {
            if let (true, Geometry::Spheres(s), true) = (
                inst.identity,
                &self.geometry[inst.object as usize],
                packets_on(),
            ) {
                let near = match from {
                    Some(h) if h.object == inst.object => h.element,
                    _ => NO_ELEMENT,
                };
                return dirs
                    .chunks(crate::packet::PACKET)
                    .map(|c| {
                        if c.len() >= crate::packet::PACKET_MIN {
                            c.len() as u32 - s.occluded_packet(o, c, tmax, near).count_ones()
                        } else {
                            c.iter()
                                .filter(|&&d| !s.occluded(&LocalRay { o, d }, 0.0, tmax, near))
                                .count() as u32
                        }
                    })
                    .sum();
            }
        }
        dirs.iter()
            .filter(|&&d| !self.occluded_from(o, d, 0.0, tmax, from))
            .count() as u32
    }

    /// [`Tracer::occluded`] for a ray leaving the surface at `from`: the neighbours of the
    /// element hit there are tested first (same answer, usually much sooner).
    pub fn occluded_from(&self, o: V3, d: V3, tmin: f32, tmax: f32, from: Option<&Hit>) -> bool {
        if let [inst] = self.instances.as_slice() {
            let near = match from {
                Some(h) if h.object == inst.object => h.element,
                _ => NO_ELEMENT,
            };
            let (lr, len) = Self::local_ray(inst, o, d);
            return self.geometry[inst.object as usize].occluded_near(
                &lr,
                tmin * len,
                tmax * len,
                near,
            );
        }
        let rb = RayBox::new(o, d);
        let mut tmax = tmax;
        let mut hit = false;
        self.top
            .traverse_with::<false>(&rb, tmin, &mut tmax, |first, count, tmax| {
                for inst in &self.instances[first as usize..(first + count) as usize] {
                    let (lr, len) = Self::local_ray(inst, o, d);
                    if self.geometry[inst.object as usize].occluded(&lr, tmin * len, *tmax * len) {
                        hit = true;
                        return true;
                    }
                }
                false
            });
        hit
    }
}

/// Whether AO rays are traced as packets; `FERROMOL_RT_NO_PACKETS` turns them off (for
/// the paired benchmark and the agreement tests), checked once.
pub(crate) fn packets_on() -> bool {
    use std::sync::OnceLock;
    static ON: OnceLock<bool> = OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("FERROMOL_RT_NO_PACKETS").is_none())
}
