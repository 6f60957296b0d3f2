//! Pixel-sized primitives (points and lines) for one image size: the raster engine draws
//! them as screen-aligned quads of a fixed pixel size, so they become world-space quads
//! (two triangles each) at their own depth, rebuilt per resolution. One overlay object per
//! (object, instance) keeps instance indices and per-instance colours right.

use crate::tracer::{CameraRays, Hit, Tracer};
use crate::vec3::V3;
use ferromol_data::scene::{math, Mat4, Primitive, RenderObject, Scene};

/// A points or lines object kept for per-resolution conversion.
#[derive(Clone, Debug)]
pub struct PixelPrimitive {
    /// Object index in the scene.
    pub object: u32,
    /// The points or lines.
    pub primitive: Primitive,
    /// Pixel size times the style's size factor.
    pub size_px: f32,
    /// Instance transforms.
    pub transforms: Vec<Mat4>,
    /// Reported by picking.
    pub pickable: bool,
}

/// Quads for one image size and the map back to scene objects and instances.
pub struct Overlay {
    tracer: Tracer,
    map: Vec<(u32, u32, bool)>,
}

struct View {
    eye: V3,
    forward: V3,
    right: V3,
    up: V3,
    tan_half: f32,
    ortho_px: Option<f32>,
    height: f32,
}

impl View {
    /// World size of one pixel at `p`.
    fn pixel(&self, p: V3) -> f32 {
        match self.ortho_px {
            Some(px) => px,
            None => 2.0 * (p - self.eye).dot(self.forward).max(0.0) * self.tan_half / self.height,
        }
    }
}

impl Overlay {
    /// Builds the quads of `prims` for `tracer`'s camera at `width × height`.
    pub fn build(tracer: &Tracer, cam: &CameraRays, width: u32, height: u32) -> Option<Overlay> {
        if tracer.pixel_primitives.is_empty() {
            return None;
        }
        let c = &tracer.settings.camera;
        let right = V3::from(c.right());
        let forward = V3::from(c.forward());
        let height_f = height as f32;
        let view = View {
            eye: V3::from(c.position),
            forward,
            right,
            up: right.cross(forward),
            tan_half: (0.5 * c.fov_y_deg.to_radians()).tan(),
            ortho_px: cam
                .ortho
                .then(|| 2.0 * c.half_height_at_target() / height_f),
            height: height_f,
        };
        let screen = |p: V3| {
            let q = math::transform_vec4(&cam.view_proj, [p.x, p.y, p.z, 1.0]);
            (q[0] / q[3] * width as f32, q[1] / q[3] * height_f)
        };
        let mut objects = Vec::new();
        let mut map = Vec::new();
        for pp in &tracer.pixel_primitives {
            for (ii, m) in pp.transforms.iter().enumerate() {
                let world = |p: &[f32; 3]| V3::from(math::transform_point(m, *p));
                let mut positions = Vec::new();
                let mut groups = Vec::new();
                let half = 0.5 * pp.size_px;
                match &pp.primitive {
                    Primitive::Points {
                        positions: ps,
                        groups: g,
                        ..
                    } => {
                        for (i, p) in ps.iter().enumerate() {
                            let w = world(p);
                            let h = half * view.pixel(w);
                            let (r, u) = (view.right * h, view.up * h);
                            positions.extend([w - r - u, w + r - u, w - r + u, w + r + u]);
                            groups.extend([g.as_ref().map_or(i as u32, |g| g[i]); 4]);
                        }
                    }
                    Primitive::Lines {
                        starts,
                        ends,
                        groups: g,
                        ..
                    } => {
                        for (i, (s, e)) in starts.iter().zip(ends).enumerate() {
                            let (a, b) = (world(s), world(e));
                            let (sa, sb) = (screen(a), screen(b));
                            let mut d = (sb.0 - sa.0, sb.1 - sa.1);
                            if d.0 * d.0 + d.1 * d.1 < 1e-12 {
                                d = (1.0, 0.0);
                            }
                            let l = (d.0 * d.0 + d.1 * d.1).sqrt();
                            let perp = view.right * (-d.1 / l) + view.up * (d.0 / l);
                            let (oa, ob) =
                                (perp * (half * view.pixel(a)), perp * (half * view.pixel(b)));
                            positions.extend([a - oa, a + oa, b - ob, b + ob]);
                            groups.extend([g.as_ref().map_or(i as u32, |g| g[i]); 4]);
                        }
                    }
                    _ => continue,
                }
                let n = positions.len() as u32 / 4;
                let indices = (0..n)
                    .flat_map(|q| [4 * q, 4 * q + 1, 4 * q + 3, 4 * q, 4 * q + 3, 4 * q + 2])
                    .collect();
                objects.push(RenderObject::new(Primitive::Mesh {
                    positions: positions.iter().map(|p| p.arr()).collect(),
                    normals: None,
                    indices,
                    groups: Some(groups),
                }));
                map.push((pp.object, ii as u32, pp.pickable));
            }
        }
        let scene = Scene {
            objects,
            camera: c.clone(),
            ..Scene::default()
        };
        Some(Overlay {
            tracer: Tracer::new(&scene),
            map,
        })
    }

    /// Nearest quad hit, reported with the original object and instance.
    pub fn intersect(&self, o: V3, d: V3, tmin: f32, tmax: f32, pick_only: bool) -> Option<Hit> {
        let mut tmin = tmin;
        loop {
            let mut h = self.tracer.intersect(o, d, tmin, tmax, false)?;
            let (object, instance, pickable) = self.map[h.object as usize];
            if pick_only && !pickable {
                // Look past quads that picking ignores.
                tmin = h.t + self.tracer.epsilon;
                continue;
            }
            h.object = object;
            h.instance = instance;
            return Some(h);
        }
    }
}

/// The nearer of two optional hits.
pub fn nearer(a: Option<Hit>, b: Option<Hit>) -> Option<Hit> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if b.t < a.t { b } else { a }),
        (a, None) => a,
        (None, b) => b,
    }
}
