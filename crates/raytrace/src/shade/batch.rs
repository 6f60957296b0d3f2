//! Tiles traced in packets: the camera rays of a 4 × 4 pixel block (1 sample per pixel) or
//! of one pixel's samples go through the BVH together ([`crate::packet_hit`]), then their
//! shadow rays (one packet per light) and short AO sets (fewer than
//! [`crate::packet::PACKET_MIN`] rays per hit; larger sets keep their shared-origin
//! packets). Only for scenes where that changes nothing: one untransformed, opaque sphere
//! object, no pixel primitives or labels, no path tracing or soft shadows. Every ray gets
//! its single-ray answer and the shading runs the same code in the same order, so the
//! image equals the ray-by-ray one.

use super::{finish, Frame, Surf};
use crate::brdf::Brdf;
use crate::geom::{Geometry, LocalRay, Spheres, NO_ELEMENT};
use crate::options::{Mode, Shadows};
use crate::packet::PACKET_MIN;
use crate::packet_hit::{Rays, RAYS};
use crate::render::Tile;
use crate::sample::{cosine_hemisphere, Rng};
use crate::tracer::Hit;
use crate::vec3::{v3, V3};
use crate::wide::RayBox;

#[cfg(target_arch = "x86_64")]
mod lanes;

/// Proof of AVX2 for the eight-lane shading ([`lanes`]); never made off x86-64.
#[cfg(target_arch = "x86_64")]
use crate::lane8::Avx2;
#[cfg(not(target_arch = "x86_64"))]
#[derive(Clone, Copy)]
enum Avx2 {}

/// Side of the pixel blocks traced together at one sample per pixel.
const BLOCK: u32 = 4;
/// Lights the shading uses (the raster engine's first four).
const LIGHTS: usize = 4;

/// One camera ray of a job: its tile pixel, image position and sample index.
#[derive(Clone, Copy)]
struct Sample {
    at: usize,
    x: u32,
    y: u32,
    s: u32,
}

impl<'a> Frame<'a> {
    /// The sphere object when this frame's tiles may be traced in packets.
    pub(crate) fn batch_spheres(&self) -> Option<&'a Spheres> {
        let tr = self.tracer;
        let modes = matches!(self.opts.mode, Mode::Shaded | Mode::AmbientOcclusion { .. })
            && matches!(self.opts.shadows, Shadows::Off | Shadows::Hard);
        if !modes || self.overlay.is_some() || self.text.is_some() || !crate::tracer::packets_on() {
            return None;
        }
        let [inst] = tr.instances.as_slice() else {
            return None;
        };
        let obj = inst.object as usize;
        match &tr.geometry[obj] {
            Geometry::Spheres(s) if inst.identity && !tr.styles[obj].transparent() => Some(s),
            _ => None,
        }
    }

    /// [`Frame::tile`] traced in packets (see the module notes); `s` from
    /// [`Frame::batch_spheres`].
    pub(crate) fn tile_batched(&self, s: &Spheres, t: Tile, pass: u32) -> Vec<[f32; 4]> {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::has_avx2() {
            // SAFETY: the CPU has AVX2 and FMA.
            return unsafe { self.tile_batched_avx2(s, t, pass) };
        }
        self.tile_batched_impl(s, t, pass)
    }

    /// [`Frame::tile_batched`] with the shading compiled for AVX2 + FMA: the same operations
    /// (Rust never fuses a multiply and an add by itself, so the colours are bit for bit the
    /// same), with three-operand encodings and `roundss` instead of libm's `truncf`.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn tile_batched_avx2(&self, s: &Spheres, t: Tile, pass: u32) -> Vec<[f32; 4]> {
        self.tile_batched_impl(s, t, pass)
    }

    #[inline(always)]
    fn tile_batched_impl(&self, s: &Spheres, t: Tile, pass: u32) -> Vec<[f32; 4]> {
        let n = self.opts.samples_per_pixel.max(1);
        let mut out = vec![[0.0f32; 4]; (t.w * t.h) as usize];
        let mut job = Vec::with_capacity(RAYS);
        let mut scratch = Scratch::new();
        #[cfg(target_arch = "x86_64")]
        let lanes = self.lanes_ok();
        #[cfg(not(target_arch = "x86_64"))]
        let lanes = None;
        if n == 1 {
            for by in (0..t.h).step_by(BLOCK as usize) {
                for bx in (0..t.w).step_by(BLOCK as usize) {
                    job.clear();
                    for y in by..(by + BLOCK).min(t.h) {
                        for x in bx..(bx + BLOCK).min(t.w) {
                            let at = (y * t.w + x) as usize;
                            let (x, y) = (t.x + x, t.y + y);
                            job.push(Sample { at, x, y, s: 0 });
                        }
                    }
                    self.trace_job(s, &job, (n, pass, lanes), &mut out, &mut scratch);
                }
            }
        } else {
            for y in 0..t.h {
                for x in 0..t.w {
                    let at = (y * t.w + x) as usize;
                    for first in (0..n).step_by(RAYS) {
                        job.clear();
                        job.extend((first..n.min(first + RAYS as u32)).map(|s| Sample {
                            at,
                            x: t.x + x,
                            y: t.y + y,
                            s,
                        }));
                        self.trace_job(s, &job, (n, pass, lanes), &mut out, &mut scratch);
                    }
                }
            }
        }
        // As `Frame::pixel`: the samples summed in order, then divided.
        for c in &mut out {
            *c = c.map(|v| v / n as f32);
        }
        out
    }

    /// Traces and shades the camera rays of `job` (at most [`RAYS`]; `n` samples per
    /// pixel, pass `pass`), adding each colour to its pixel in `out`; `lanes` from
    /// [`Frame::lanes_ok`] shades eight hits at a time.
    #[inline(always)]
    fn trace_job(
        &self,
        s: &Spheres,
        job: &[Sample],
        (n, pass, lanes): (u32, u32, Option<Avx2>),
        out: &mut [[f32; 4]],
        scratch: &mut Scratch,
    ) {
        let m = job.len();
        let seed = self.opts.seed;
        let Scratch { rays, hits, surfs } = scratch;
        rays.clear();
        // Plain loops writing in place: `array::from_fn` here compiled to one out-of-line
        // closure call per slot, its result copied back through the stack (store-forwarding
        // stalls), about a third of this function's time.
        let mut rngs = [const { Rng::IDLE }; RAYS];
        let (mut fx, mut fy) = ([0.0f32; RAYS], [0.0f32; RAYS]);
        if n > 1 {
            // Jobs of several samples are one pixel's: its lattice shift is drawn once, and
            // each sample's generator first draws its jitter.
            let q0 = job[0];
            let shift = Rng::pixel_shift(seed, q0.x, q0.y, pass);
            for (j, q) in job.iter().enumerate() {
                let rng = &mut rngs[j];
                *rng = Rng::in_pixel_with(seed, q.x, q.y, pass, q.s, n, shift);
                let (jx, jy) = (rng.uniform(), rng.uniform());
                (fx[j], fy[j]) = (q.x as f32 + jx, q.y as f32 + jy);
            }
        } else {
            // Pixel centres; the generators (only AO draws from them) wait for the hits.
            for (j, q) in job.iter().enumerate() {
                (fx[j], fy[j]) = (q.x as f32 + 0.5, q.y as f32 + 0.5);
            }
        }
        self.cam.push_rays(&fx[..m], &fy[..m], rays);
        let mut elem = [NO_ELEMENT; RAYS];
        s.intersect_rays(rays, &mut elem);
        #[cfg(target_arch = "x86_64")]
        if let Some(t) = lanes {
            let at = (&fx, &fy);
            // SAFETY: the token proves the CPU has AVX2 and FMA.
            unsafe {
                self.shade_job_lanes(t, s, job, (n, pass), &elem, at, &mut rngs, rays, hits, out)
            };
            return;
        }
        let ao_on = matches!(self.opts.mode, Mode::AmbientOcclusion { .. });
        let mut bgs = [[0.0f32; 4]; RAYS];
        // The colour and material of the last group hit: one pixel's samples mostly hit
        // one sphere, so `surface_prep`'s lookups and `Brdf::new` run once for them.
        let mut last: Option<(u32, [f32; 4], Option<Brdf>)> = None;
        for j in 0..m {
            if elem[j] == NO_ELEMENT {
                bgs[j] = self.backdrop.at(fx[j], fy[j], rays.dir(j));
                hits[j] = None;
                surfs[j] = None;
                continue;
            }
            let (o, d) = (rays.origin(j), rays.dir(j));
            let lh = s.local_hit(&LocalRay { o, d }, rays.tmax[j], elem[j] as usize);
            let h = self
                .tracer
                .world_hit(o, d, (lh.t, lh.normal, lh.group, lh.element, 0));
            let (rgba, brdf) = match last {
                Some((g, rgba, b)) if g == h.group => (rgba, b),
                _ => {
                    let (rgba, b) = self.surface_material(&h);
                    last = Some((h.group, rgba, b));
                    (rgba, b)
                }
            };
            surfs[j] = Some(self.surface_prep_with(&h, rgba, brdf));
            hits[j] = Some(h);
            if n == 1 && ao_on {
                rngs[j] = self.ao_rng(job[j], n, pass);
            }
        }
        // The camera packet is done with: its storage serves the AO and shadow packets.
        let (hits, surfs) = (&hits[..m], &surfs[..m]);
        let mut lit = [None; RAYS];
        for (j, l) in lit.iter_mut().enumerate().take(m) {
            *l = lit_hit(&hits[j], &surfs[j]);
        }
        let ao = self.batch_ao(s, &lit[..m], &mut rngs, rays);
        let vis = self.batch_shadows(s, &lit[..m], rays);
        for (j, q) in job.iter().enumerate() {
            // As `Frame::pixel` with one opaque layer (its `0 + x · 1` is `x`).
            let c = match (&hits[j], &surfs[j]) {
                (Some(h), Some(sf)) => {
                    let (c, a) = self.surface_finish(h, sf, ao[j], |i, _| vis[j][i]);
                    finish(c, a)
                }
                _ => {
                    let bg = bgs[j];
                    finish(v3(bg[0], bg[1], bg[2]), bg[3])
                }
            };
            let acc = &mut out[q.at];
            for k in 0..4 {
                acc[k] += c[k];
            }
        }
    }

    /// The generator of camera sample `q` of a one-sample job whose hit draws AO rays,
    /// seeded as `Frame::pixel` seeds it.
    #[inline(always)]
    fn ao_rng(&self, q: Sample, n: u32, pass: u32) -> Rng {
        let seed = self.opts.seed;
        let shift = Rng::pixel_shift(seed, q.x, q.y, pass);
        Rng::in_pixel_with(seed, q.x, q.y, pass, q.s, n, shift)
    }

    /// Ambient occlusion of each lit hit (`lit`: the hit and its normal facing the viewer):
    /// sets of at least [`PACKET_MIN`] rays as in the single-ray path (shared-origin
    /// packets), smaller ones pooled into packets.
    #[inline(always)]
    fn batch_ao(
        &self,
        s: &Spheres,
        lit: &[Option<(&Hit, V3)>],
        rngs: &mut [Rng; RAYS],
        rays: &mut Rays,
    ) -> [f32; RAYS] {
        let mut ao = [1.0f32; RAYS];
        let ns = match self.opts.mode {
            Mode::AmbientOcclusion { samples, .. } => samples.max(1),
            _ => return ao,
        };
        let mut open = [0u32; RAYS];
        rays.clear();
        let mut owner = [0usize; RAYS];
        let flush = |rays: &mut Rays, owner: &[usize; RAYS], open: &mut [u32; RAYS]| {
            let blocked = s.occluded_rays(rays);
            for (k, &j) in owner.iter().enumerate().take(rays.len) {
                open[j] += u32::from(blocked >> k & 1 == 0);
            }
            rays.clear();
        };
        for (j, &l) in lit.iter().enumerate() {
            let Some((h, n)) = l else {
                continue;
            };
            if ns >= PACKET_MIN as u32 {
                ao[j] = self.ambient_occlusion(h, n, &mut rngs[j]);
                continue;
            }
            let o = h.position + n * self.eps;
            let set = rngs[j].lattice_set(ns);
            for k in 0..ns {
                let (u1, u2) = set.point(k);
                if rays.is_full() {
                    flush(rays, &owner, &mut open);
                }
                owner[rays.len] = j;
                rays.push(o, cosine_hemisphere(n, u1, u2), 0.0, self.ao_distance);
            }
        }
        if rays.len > 0 {
            flush(rays, &owner, &mut open);
        }
        if ns < PACKET_MIN as u32 {
            for (j, l) in lit.iter().enumerate() {
                // A select, not a conditional store: LLVM vectorises the latter into
                // `vmaskmovps`, which Zen runs microcoded (a tenth of this function's time).
                let v = open[j] as f32 / ns as f32;
                ao[j] = if l.is_some() { v } else { ao[j] };
            }
        }
        ao
    }

    /// Light visibility (1 or 0) per lit hit (as for [`Frame::batch_ao`]) and light, one
    /// packet of shadow rays per light.
    #[inline(always)]
    fn batch_shadows(
        &self,
        s: &Spheres,
        lit: &[Option<(&Hit, V3)>],
        rays: &mut Rays,
    ) -> [[f32; LIGHTS]; RAYS] {
        let mut vis = [[1.0f32; LIGHTS]; RAYS];
        if self.opts.shadows != Shadows::Hard {
            return vis;
        }
        for (i, &(l, _)) in self.lights.iter().enumerate().take(LIGHTS) {
            rays.clear();
            let mut owner = [0usize; RAYS];
            // One light's shadow rays share their direction: its reciprocal once.
            let proto = RayBox::new(V3::default(), l);
            for (j, &lh) in lit.iter().enumerate() {
                let Some((h, n)) = lh else {
                    continue;
                };
                if n.dot(l) <= 0.0 {
                    continue;
                }
                owner[rays.len] = j;
                rays.push_from(&proto, h.position + n * self.eps, l, 0.0, f32::INFINITY);
            }
            if rays.len == 0 {
                continue;
            }
            let blocked = s.occluded_rays(rays);
            for (k, &j) in owner.iter().enumerate().take(rays.len) {
                if blocked >> k & 1 == 1 {
                    vis[j][i] = 0.0;
                }
            }
        }
        vis
    }
}

/// Per-tile storage the jobs reuse (a fresh packet and hit arrays per job cost about 3 KiB
/// of stores each).
pub(crate) struct Scratch {
    rays: Rays,
    hits: [Option<Hit>; RAYS],
    surfs: [Option<Surf>; RAYS],
}

impl Scratch {
    fn new() -> Scratch {
        Scratch {
            rays: Rays::default(),
            hits: [None; RAYS],
            surfs: [const { None }; RAYS],
        }
    }
}

/// A slot's hit and shading normal, when its surface is lit (the slots AO and shadow rays
/// leave from).
fn lit_hit<'a>(hit: &'a Option<Hit>, surf: &Option<Surf>) -> Option<(&'a Hit, V3)> {
    match (hit, surf) {
        (
            Some(h),
            Some(Surf {
                lit: Some((_, n, _)),
                ..
            }),
        ) => Some((h, *n)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use crate::options::{Mode, RenderOptions, Shadows};
    use crate::render::Tile;
    use crate::shade::Frame;
    use crate::tracer::Tracer;
    use ferromol_data::scene::{
        DirectionalLight, Fog, Primitive, Projection, RenderObject, Scene, Style,
    };

    /// Packet-traced tiles equal the ray-by-ray pixels bit for bit: 1 and 13 samples,
    /// plain, hard shadows, small (pooled) and large (shared-origin) AO sets, both cameras.
    #[test]
    fn batched_tiles_equal_single_rays() {
        if !crate::tracer::packets_on() {
            return; // `FERROMOL_RT_NO_PACKETS`: no batched path to compare
        }
        let mut s = 3u64;
        let mut rnd = || {
            s = crate::sample::mix64(s.wrapping_add(0x9e37_79b9_7f4a_7c15));
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let centers: Vec<[f32; 3]> = (0..3000)
            .map(|_| [rnd() * 20.0, rnd() * 20.0, rnd() * 20.0])
            .collect();
        let radii: Vec<f32> = (0..3000).map(|_| 0.4 + 0.6 * rnd()).collect();
        let obj = RenderObject::new(Primitive::Spheres {
            centers,
            radii,
            groups: None,
        })
        .with_style(Style::uniform([0.7, 0.5, 0.3, 1.0]));
        let mut scene = Scene {
            objects: vec![obj],
            ..Scene::default()
        };
        let (w, h) = (37, 29);
        scene.fit_camera(w as f32 / h as f32);
        let mut ortho = scene.clone();
        ortho.camera.projection = Projection::Orthographic;
        // Fog, three lights, a half-metal emissive material: every term of the lane shading.
        let mut lit = scene.clone();
        lit.fog = Some(Fog {
            start: 10.0,
            end: 40.0,
            color: Some([0.1, 0.2, 0.6]),
        });
        lit.lights.directional = (0..3)
            .map(|i| {
                DirectionalLight::from_spherical(
                    150.0 - 50.0 * i as f32,
                    320.0 - 90.0 * i as f32,
                    0.5,
                )
            })
            .collect();
        lit.objects[0].style.material.metalness = 0.5;
        lit.objects[0].style.material.specular = 0.7;
        lit.objects[0].style.emissive = 0.15;
        let cases = [
            (Mode::Shaded, Shadows::Off, 1),
            (Mode::Shaded, Shadows::Hard, 1),
            (ao(2), Shadows::Hard, 1),
            (ao(6), Shadows::Hard, 1),
            (ao(1), Shadows::Hard, 13),
            (ao(3), Shadows::Off, 5),
        ];
        for sc in [&scene, &ortho, &lit] {
            let tracer = Tracer::new(sc);
            for &(mode, shadows, spp) in &cases {
                let opts = RenderOptions {
                    mode,
                    shadows,
                    samples_per_pixel: spp,
                    seed: 9,
                    ..RenderOptions::default()
                };
                let frame = Frame::new(&tracer, w, h, &opts);
                let sph = frame.batch_spheres().expect("a batchable scene");
                let t = Tile {
                    x: 3,
                    y: 2,
                    w: w - 5,
                    h: h - 3,
                };
                let got = frame.tile_batched(sph, t, 1);
                let mut k = 0;
                for y in t.y..t.y + t.h {
                    for x in t.x..t.x + t.w {
                        let want = frame.pixel(x, y, 1);
                        assert_eq!(
                            got[k].map(f32::to_bits),
                            want.map(f32::to_bits),
                            "{mode:?} {x} {y}"
                        );
                        k += 1;
                    }
                }
            }
        }
    }

    fn ao(samples: u32) -> Mode {
        Mode::AmbientOcclusion {
            samples,
            distance: 0.0,
        }
    }
}
