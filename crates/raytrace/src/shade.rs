//! Per-pixel shading: the raster engine's physically based lighting ([`crate::brdf`];
//! camera-fixed lights, emissive mix, linear fog) with optional ambient occlusion and shadows, simple front-to-back
//! transparency, and a path tracer.

use crate::brdf::Brdf;
use crate::options::{Mode, RenderOptions, Shadows};
use crate::pixel::{nearer, Overlay};
use crate::sample::{cone, cosine_hemisphere, power_cosine, reflect, Rng};
use crate::text::TextOverlay;
use crate::tracer::{CameraRays, Hit, Tracer};
use crate::vec3::{v3, V3};
use ferromol_data::scene::math;

mod batch;

/// A hit prepared for lighting ([`Frame::surface_prep`]).
struct Surf {
    rgba: [f32; 4],
    base: V3,
    /// Material, viewer-facing normal and view direction; `None` for unlit styles.
    lit: Option<(Brdf, V3, V3)>,
}

/// Layers a ray may pass through transparent surfaces before it stops.
const MAX_LAYERS: u32 = 32;

/// Everything fixed for one image: camera, world-space lights, fog, options.
pub struct Frame<'a> {
    /// The scene.
    pub tracer: &'a Tracer,
    /// Primary rays.
    pub cam: CameraRays,
    /// Unit vectors towards each light (world space) and colour × intensity.
    lights: Vec<(V3, V3)>,
    ambient: f32,
    fog: Option<(f32, f32, V3)>,
    background: [f32; 4],
    backdrop: crate::background::Backdrop,
    opts: RenderOptions,
    ao_distance: f32,
    eps: f32,
    overlay: Option<Overlay>,
    text: Option<TextOverlay>,
}

impl<'a> Frame<'a> {
    /// Prepares a `width × height` image of `tracer` with `opts`.
    pub fn new(tracer: &'a Tracer, width: u32, height: u32, opts: &RenderOptions) -> Frame<'a> {
        let s = &tracer.settings;
        let view = s.camera.view_matrix();
        let inv_view = math::invert(&view).unwrap_or(math::IDENTITY);
        // The raster engine uses the first four lights.
        let lights = s
            .lights
            .directional
            .iter()
            .take(4)
            .map(|l| {
                let towards = math::normalize(math::scale(l.direction, -1.0));
                let w = V3::from(math::transform_vector(&inv_view, towards)).normalize();
                (w, V3::from(l.color) * l.intensity)
            })
            .collect();
        let bg = s.background;
        let fog = s.fog.map(|f| {
            let c = f.color.unwrap_or([bg[0], bg[1], bg[2]]);
            (f.start, f.end, V3::from(c))
        });
        let radius = 0.5 * (tracer.bounds.max - tracer.bounds.min).length();
        let ao_distance = match opts.mode {
            Mode::AmbientOcclusion { distance, .. } if distance > 0.0 => distance,
            _ => 0.25 * radius.max(1e-3),
        };
        Frame {
            tracer,
            cam: tracer.camera_rays(width, height),
            lights,
            ambient: s.lights.ambient,
            fog,
            background: bg,
            backdrop: crate::background::Backdrop::new(s, width, height),
            opts: *opts,
            ao_distance,
            eps: tracer.epsilon,
            overlay: None,
            text: None,
        }
        .with_overlay(width, height)
    }

    fn with_overlay(mut self, width: u32, height: u32) -> Self {
        self.overlay = Overlay::build(self.tracer, &self.cam, width, height);
        self.text = TextOverlay::build(self.tracer, &self.cam, width, height);
        self
    }

    /// Nearest hit of surfaces and pixel-sized points and lines (those never cast shadows).
    pub fn nearest(&self, o: V3, d: V3, tmin: f32, tmax: f32, pick_only: bool) -> Option<Hit> {
        let h = self.tracer.intersect(o, d, tmin, tmax, pick_only);
        let h = match &self.overlay {
            Some(ov) => nearer(
                h,
                ov.intersect(o, d, tmin, h.map_or(tmax, |h| h.t), pick_only),
            ),
            None => h,
        };
        match &self.text {
            Some(t) => nearer(
                h,
                t.intersect(o, d, tmin, h.map_or(tmax, |h| h.t), pick_only),
            ),
            None => h,
        }
    }

    /// The RGBA colour of a hit: the style's, or for labels what their box and glyphs show.
    fn base_color(&self, h: &Hit) -> [f32; 4] {
        let rgba = self.tracer.styles[h.object as usize].color(h.instance, h.group);
        match self.text.as_ref().and_then(|t| t.sample(h)) {
            Some(s) => s.color(rgba),
            None => rgba,
        }
    }

    /// The linear RGBA of pixel `(x, y)` for pass `pass` (averaged over its samples).
    pub fn pixel(&self, x: u32, y: u32, pass: u32) -> [f32; 4] {
        let (n, jitter) = match self.opts.mode {
            Mode::PathTrace {
                samples_per_pass, ..
            } => (samples_per_pass.max(1), true),
            _ => {
                let n = self.opts.samples_per_pixel.max(1);
                (n, n > 1)
            }
        };
        let mut acc = [0.0f32; 4];
        for s in 0..n {
            let mut rng = Rng::in_pixel(self.opts.seed, x, y, pass, s, n);
            let (jx, jy) = if jitter {
                (rng.uniform(), rng.uniform())
            } else {
                (0.5, 0.5)
            };
            let (o, d, far) = self.cam.ray(x as f32 + jx, y as f32 + jy);
            let bg = self.backdrop.at(x as f32 + jx, y as f32 + jy, d);
            let c = match self.opts.mode {
                Mode::PathTrace { max_bounces, .. } => {
                    self.path(o, d, far, max_bounces, bg, &mut rng)
                }
                _ => self.primary(o, d, far, bg, &mut rng),
            };
            for k in 0..4 {
                acc[k] += c[k];
            }
        }
        acc.map(|v| v / n as f32)
    }

    /// Window depth of the nearest opaque surface (1 for background), as a depth buffer.
    pub fn depth(&self, x: u32, y: u32) -> f32 {
        let (o, d, far) = self.cam.ray(x as f32 + 0.5, y as f32 + 0.5);
        let mut tmin = 0.0;
        for _ in 0..MAX_LAYERS {
            match self.nearest(o, d, tmin, far, false) {
                None => return 1.0,
                Some(h) if self.tracer.styles[h.object as usize].transparent() => {
                    tmin = h.t + self.eps;
                }
                Some(h) => return self.cam.depth(h.position),
            }
        }
        1.0
    }

    #[inline(always)]
    fn view_dir(&self, p: V3) -> V3 {
        if self.cam.ortho {
            -self.cam.forward
        } else {
            (self.cam.eye - p).normalize()
        }
    }

    #[inline(always)]
    fn fog(&self, c: V3, p: V3) -> V3 {
        match self.fog {
            Some((start, end, color)) => {
                let d = (p - self.cam.eye).dot(self.cam.forward);
                let f = ((d - start) / (end - start).max(1e-6)).clamp(0.0, 1.0);
                c.lerp(color, f)
            }
            None => c,
        }
    }

    /// Fraction of the light seen from `p` (normal `n`) towards the unit direction `l`.
    fn light_visibility(&self, h: &Hit, n: V3, l: V3, rng: &mut Rng) -> f32 {
        let o = h.position + n * self.eps;
        match self.opts.shadows {
            Shadows::Off => 1.0,
            Shadows::Hard => {
                if self.tracer.occluded_from(o, l, 0.0, f32::INFINITY, Some(h)) {
                    0.0
                } else {
                    1.0
                }
            }
            Shadows::Soft { angle_deg, samples } => {
                let n_s = samples.max(1);
                let cos_max = (0.5 * angle_deg.to_radians()).cos();
                let mut seen = 0;
                for _ in 0..n_s {
                    let dir = cone(l, cos_max, rng.uniform(), rng.uniform());
                    if !self
                        .tracer
                        .occluded_from(o, dir, 0.0, f32::INFINITY, Some(h))
                    {
                        seen += 1;
                    }
                }
                seen as f32 / n_s as f32
            }
        }
    }

    fn ambient_occlusion(&self, h: &Hit, n: V3, rng: &mut Rng) -> f32 {
        let Mode::AmbientOcclusion { samples, .. } = self.opts.mode else {
            return 1.0;
        };
        let ns = samples.max(1);
        let o = h.position + n * self.eps;
        // Stratified directions (one rotated lattice per pixel, shared by its samples), traced
        // as packets.
        let set = rng.lattice_set(ns);
        let mut dirs = [V3::default(); crate::packet::PACKET];
        let (mut open, mut k) = (0, 0);
        while k < ns {
            let m = (ns - k).min(dirs.len() as u32);
            for (j, d) in dirs[..m as usize].iter_mut().enumerate() {
                let (u1, u2) = set.point(k + j as u32);
                *d = cosine_hemisphere(n, u1, u2);
            }
            open += self
                .tracer
                .open_count_from(o, &dirs[..m as usize], self.ao_distance, Some(h));
            k += m;
        }
        open as f32 / ns as f32
    }

    /// The surface colour and alpha at a hit, lit like the raster engine's `shade`.
    fn surface(&self, h: &Hit, rng: &mut Rng) -> (V3, f32) {
        let s = self.surface_prep(h);
        let ao = match &s.lit {
            Some((_, n, _)) => self.ambient_occlusion(h, *n, rng),
            None => 1.0,
        };
        let n = s.lit.as_ref().map_or(h.normal, |l| l.1);
        self.surface_finish(h, &s, ao, |_, l| self.light_visibility(h, n, l, rng))
    }

    /// What lighting a hit needs: its colour and, unless unlit, material, normal (facing
    /// the viewer) and view direction.
    fn surface_prep(&self, h: &Hit) -> Surf {
        let (rgba, b) = self.surface_material(h);
        self.surface_prep_with(h, rgba, b)
    }

    /// The parts of [`Frame::surface_prep`] that depend only on what was hit, not where:
    /// the colour and, unless unlit, the material.
    fn surface_material(&self, h: &Hit) -> ([f32; 4], Option<Brdf>) {
        let style = &self.tracer.styles[h.object as usize];
        let rgba = self.base_color(h);
        let base = v3(rgba[0], rgba[1], rgba[2]);
        (
            rgba,
            (!style.unlit).then(|| Brdf::new(base, &style.material)),
        )
    }

    /// [`Frame::surface_prep`] given [`Frame::surface_material`]'s answer for `h`.
    #[inline(always)]
    fn surface_prep_with(&self, h: &Hit, rgba: [f32; 4], b: Option<Brdf>) -> Surf {
        let base = v3(rgba[0], rgba[1], rgba[2]);
        let lit = b.map(|b| {
            let v = self.view_dir(h.position);
            let n = if h.normal.dot(v) < 0.0 {
                -h.normal
            } else {
                h.normal
            };
            (b, n, v)
        });
        Surf { rgba, base, lit }
    }

    /// The lit colour and alpha of a prepared hit, given its ambient occlusion and
    /// `vis(light index, direction)`, asked only for lights above the horizon.
    #[inline(always)]
    fn surface_finish(
        &self,
        h: &Hit,
        s: &Surf,
        ao: f32,
        mut vis: impl FnMut(usize, V3) -> f32,
    ) -> (V3, f32) {
        let style = &self.tracer.styles[h.object as usize];
        let mut c = match &s.lit {
            None => s.base,
            Some((b, n, v)) => {
                let (n, v) = (*n, *v);
                let mut c = b.ambient(n, v) * (self.ambient * ao);
                for (i, &(l, lc)) in self.lights.iter().enumerate() {
                    if n.dot(l) <= 0.0 {
                        continue;
                    }
                    let vis = vis(i, l);
                    if vis <= 0.0 {
                        continue;
                    }
                    c = c + b.direct(n, v, l).hadamard(lc) * vis;
                }
                c
            }
        };
        c = c.lerp(s.base, style.emissive);
        (self.fog(c, h.position), s.rgba[3])
    }

    /// Shaded / AO primary ray with front-to-back blending through transparent objects.
    /// A camera ray's colour; `bg` is what it shows if it escapes.
    fn primary(&self, o: V3, d: V3, far: f32, bg: [f32; 4], rng: &mut Rng) -> [f32; 4] {
        let mut acc = V3::default();
        let mut acc_a = 0.0;
        let mut trans = 1.0f32;
        let mut tmin = 0.0;
        for _ in 0..MAX_LAYERS {
            let Some(h) = self.nearest(o, d, tmin, far, false) else {
                break;
            };
            let Some(style_alpha) = self.tracer.styles[h.object as usize].hit_alpha(h.normal, d)
            else {
                // A hidden back face.
                tmin = h.t + self.eps;
                continue;
            };
            let (c, a) = self.surface(&h, rng);
            if style_alpha >= 1.0 {
                return finish(acc + c * trans, acc_a + a * trans);
            }
            let a = a * style_alpha;
            acc = acc + c * (trans * a);
            acc_a += trans * a;
            trans *= 1.0 - a;
            if trans < 1.0 / 512.0 {
                return finish(acc, acc_a);
            }
            tmin = h.t + self.eps;
        }
        finish(acc + v3(bg[0], bg[1], bg[2]) * trans, acc_a + bg[3] * trans)
    }

    /// One path: directional lights by next-event estimation, emissive surfaces and the
    /// background (scaled by the ambient intensity) as light sources.
    fn path(
        &self,
        o: V3,
        d: V3,
        far: f32,
        max_bounces: u32,
        backdrop: [f32; 4],
        rng: &mut Rng,
    ) -> [f32; 4] {
        let bg = self.background;
        let env = v3(bg[0], bg[1], bg[2]) * self.ambient;
        let mut radiance = V3::default();
        let mut throughput = v3(1.0, 1.0, 1.0);
        let (mut o, mut d) = (o, d);
        let mut tmin = 0.0;
        let mut tmax = far;
        let mut bounce = 0;
        let mut first: Option<V3> = None;
        let mut layers = 0;
        loop {
            let Some(h) = self.nearest(o, d, tmin, tmax, false) else {
                if first.is_none() {
                    return backdrop;
                }
                radiance = radiance + throughput.hadamard(env);
                break;
            };
            let style = &self.tracer.styles[h.object as usize];
            // Stochastic transparency: pass through with probability 1 - alpha (always
            // through hidden back faces).
            let alpha = style.hit_alpha(h.normal, d).unwrap_or(0.0);
            if alpha < 1.0 && layers < MAX_LAYERS && rng.uniform() >= alpha {
                layers += 1;
                tmin = h.t + self.eps;
                continue;
            }
            if first.is_none() {
                first = Some(h.position);
            }
            let rgba = self.base_color(&h);
            let base = v3(rgba[0], rgba[1], rgba[2]);
            if style.unlit {
                radiance = radiance + throughput.hadamard(base);
                break;
            }
            radiance = radiance + throughput.hadamard(base) * style.emissive;
            let b = Brdf::new(base, &style.material);
            let n = if h.normal.dot(d) > 0.0 {
                -h.normal
            } else {
                h.normal
            };
            let v = -d;
            let p = h.position + n * self.eps;
            for &(l, lc) in &self.lights {
                if n.dot(l) <= 0.0
                    || self
                        .tracer
                        .occluded_from(p, l, 0.0, f32::INFINITY, Some(&h))
                {
                    continue;
                }
                radiance = radiance + throughput.hadamard(b.direct(n, v, l).hadamard(lc));
            }
            if bounce >= max_bounces {
                break;
            }
            bounce += 1;
            // Pick the specular or diffuse lobe by their albedos; the specular one is
            // sampled as a power-cosine lobe about the mirror direction, weighted by the
            // split-sum albedo the raster engine uses for ambient light.
            let env = b.env(n, v) * b.specular_k.max(0.0);
            let diff = b.diffuse_color.hadamard(v3(1.0, 1.0, 1.0) - env) * b.diffuse_k.max(0.0);
            let ws = env.x.max(env.y).max(env.z);
            let wd = diff.x.max(diff.y).max(diff.z);
            let ps = if wd + ws > 0.0 { ws / (wd + ws) } else { 0.0 };
            if rng.uniform() < ps {
                let r = reflect(d, n);
                d = power_cosine(r, b.lobe_exponent(), rng.uniform(), rng.uniform());
                if d.dot(n) <= 0.0 {
                    break;
                }
                throughput = throughput.hadamard(env * (1.0 / ps));
            } else {
                d = cosine_hemisphere(n, rng.uniform(), rng.uniform());
                throughput = throughput.hadamard(diff * (1.0 / (1.0 - ps)));
            }
            if bounce >= 3 {
                let q = throughput
                    .x
                    .max(throughput.y)
                    .max(throughput.z)
                    .clamp(0.05, 0.95);
                if rng.uniform() >= q {
                    break;
                }
                throughput = throughput * (1.0 / q);
            }
            o = p;
            tmin = 0.0;
            tmax = f32::INFINITY;
        }
        let c = match first {
            Some(p) => self.fog(radiance, p),
            None => radiance,
        };
        [c.x, c.y, c.z, 1.0]
    }
}

fn finish(c: V3, a: f32) -> [f32; 4] {
    [c.x, c.y, c.z, a.min(1.0)]
}
