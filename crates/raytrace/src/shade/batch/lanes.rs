//! A packet job's hits shaded eight at a time in AVX2 ([`crate::lane8`]): the hit geometry
//! (position, sphere normal, view direction, the normal facing the viewer) and the lighting
//! (material, split-sum ambient term, up to four lights' GGX / Smith / Schlick terms,
//! emissive mix, fog), one register per quantity. Each lane does the scalar code's IEEE
//! operations in the same order (`V3`, `Brdf::new`, `Brdf::direct`, `Frame::surface_finish`;
//! branches become selects of values computed anyway), so every colour is bit for bit the
//! one-hit-at-a-time colour. Only for lit styles whose ambient term needs no `exp2`
//! ([`crate::brdf::exp_free`]: roughness 1, Mol*'s default) on CPUs with AVX2; other
//! frames shade one hit at a time.

use super::{Sample, LIGHTS};
use crate::brdf::{env_scale_bias_exp_free, exp_free, MIN_ROUGHNESS};
use crate::geom::{Spheres, NO_ELEMENT};
use crate::lane8::{Avx2, F8, V8};
use crate::options::{Mode, Shadows};
use crate::packet_hit::{Rays, RAYS};
use crate::sample::Rng;
use crate::shade::{finish, Frame};
use crate::tracer::Hit;
use crate::vec3::{v3, V3};
use ferromol_data::scene::Material;
use std::f32::consts::PI;

/// Hits shaded together (one AVX2 register of `f32`).
pub(super) const LANES: usize = 8;

/// Lane groups per packet job.
const GROUPS: usize = RAYS / LANES;
const _: () = assert!(GROUPS * LANES == RAYS, "a job is whole lane groups");

/// Eight 3-vectors in memory, component-wise (what [`V8`] loads and stores).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct A3 {
    x: [f32; LANES],
    y: [f32; LANES],
    z: [f32; LANES],
}

impl A3 {
    /// Lane `k`.
    #[inline(always)]
    pub(super) fn get(&self, k: usize) -> V3 {
        v3(self.x[k], self.y[k], self.z[k])
    }

    /// Sets lane `k`.
    #[inline(always)]
    pub(super) fn set(&mut self, k: usize, v: V3) {
        (self.x[k], self.y[k], self.z[k]) = (v.x, v.y, v.z);
    }

    #[inline(always)]
    fn load(&self, t: Avx2) -> V8 {
        V8 {
            x: F8::load(t, &self.x),
            y: F8::load(t, &self.y),
            z: F8::load(t, &self.z),
        }
    }

    #[inline(always)]
    fn store(v: V8) -> A3 {
        A3 {
            x: v.x.arr(),
            y: v.y.arr(),
            z: v.z.arr(),
        }
    }
}

/// Eight camera rays (origin, unit direction, hit distance) and the spheres they hit
/// (centre, radius).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Rays8 {
    pub(super) o: A3,
    pub(super) d: A3,
    pub(super) t: [f32; LANES],
    pub(super) c: A3,
    pub(super) r: [f32; LANES],
}

/// Where eight rays hit, as [`Frame::lane_geometry`] leaves it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Geo8 {
    /// World positions.
    pub(super) p: A3,
    /// Unit outward sphere normals.
    pub(super) normal: A3,
    /// The normals facing the viewer.
    pub(super) n: A3,
    /// Unit directions towards the viewer.
    pub(super) v: A3,
}

/// What lights eight hits beyond their geometry: base colours, ambient occlusion and the
/// visibility of each light (lane-wise).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Light8 {
    pub(super) base: A3,
    pub(super) ao: [f32; LANES],
    pub(super) vis: [[f32; LANES]; LIGHTS],
}

/// `crate::brdf::fresnel_schlick` in eight lanes, with its products `x · (x²)²` in its order.
#[inline(always)]
fn fresnel8(t: Avx2, f0: V8, c: F8) -> V8 {
    let (zero, one) = (F8::splat(t, 0.0), F8::splat(t, 1.0));
    let x = one - c.clamp(zero, one);
    let x2 = x * x;
    let k = x * (x2 * x2);
    f0 + (V8::splat(t, v3(1.0, 1.0, 1.0)) - f0) * k
}

impl<'a> Frame<'a> {
    /// The AVX2 token when this frame's batched jobs shade eight hits at a time (see the
    /// module notes).
    pub(super) fn lanes_ok(&self) -> Option<Avx2> {
        let tr = self.tracer;
        let [inst] = tr.instances.as_slice() else {
            return None;
        };
        let style = &tr.styles[inst.object as usize];
        let ok = !style.unlit && exp_free(style.material.roughness.clamp(MIN_ROUGHNESS, 1.0));
        ok.then(Avx2::get).flatten()
    }

    /// The hit geometry of eight rays on their spheres, as `Spheres::local_hit`, then
    /// `Tracer::world_hit` for an identity instance and `Frame::surface_prep_with` give it
    /// (lanes without a hit compute values nobody reads).
    #[inline(always)]
    pub(super) fn lane_geometry(&self, t: Avx2, r: &Rays8) -> Geo8 {
        let sp = |x| F8::splat(t, x);
        let (o, d, tt) = (r.o.load(t), r.d.load(t), F8::load(t, &r.t));
        // `o + d t` is both the local hit point and the world position.
        let p = o + d * tt;
        let normal = ((p - r.c.load(t)) * (sp(1.0) / F8::load(t, &r.r))).normalize(t);
        let v = if self.cam.ortho {
            V8::splat(t, -self.cam.forward)
        } else {
            (V8::splat(t, self.cam.eye) - p).normalize(t)
        };
        let n = V8::select(normal.dot(v).lt(sp(0.0)), -normal, normal);
        Geo8 {
            p: A3::store(p),
            normal: A3::store(normal),
            n: A3::store(n),
            v: A3::store(v),
        }
    }

    /// The colours (before alpha) of eight lit hits of material `m`, as `Brdf::new` and
    /// `Frame::surface_finish` give them: the lights' terms added in the same order and only
    /// where the scalar code adds them (above the horizon and visible).
    #[inline(always)]
    pub(super) fn lane_colors(
        &self,
        t: Avx2,
        m: &Material,
        emissive: f32,
        g: &Geo8,
        l8: &Light8,
    ) -> A3 {
        let sp = |x| F8::splat(t, x);
        let (zero, one) = (sp(0.0), sp(1.0));
        let ones = V8::splat(t, v3(1.0, 1.0, 1.0));
        // `Brdf::new`: its scalar terms, then the per-colour ones.
        let metal = m.metalness.clamp(0.0, 1.0);
        let rough = m.roughness.clamp(MIN_ROUGHNESS, 1.0);
        let alpha = rough * rough;
        let base = l8.base.load(t);
        let diffuse_color = base * sp(1.0 - metal);
        let f0 = V8::splat(t, v3(0.04, 0.04, 0.04)).lerp(base, sp(metal));
        let (dk, sk) = (sp(m.diffuse), sp(m.specular));
        let (n, v) = (g.n.load(t), g.v.load(t));
        // `Brdf::ambient`: the environment term is `f0 · a + b` for this roughness.
        let (ea, eb) = env_scale_bias_exp_free(rough);
        let env = f0 * sp(ea) + V8::splat(t, v3(eb, eb, eb));
        let amb = (diffuse_color.hadamard(ones - env) + env * sk) * sp(m.ambient);
        let mut c = amb * (sp(self.ambient) * F8::load(t, &l8.ao));
        // `Brdf::direct`'s view-only terms, and the GGX / Smith constants.
        let ndv = n.dot(v).clamp(sp(1e-4), one);
        let a2 = alpha * alpha;
        let (ggx_k, smith_k) = (sp(a2 - 1.0), sp(1.0 - a2));
        let a2 = sp(a2);
        for (i, &(l, lc)) in self.lights.iter().enumerate().take(LIGHTS) {
            let vis = F8::load(t, &l8.vis[i]);
            let l = V8::splat(t, l);
            let ndl = n.dot(l);
            let h = (l + v).normalize(t);
            let f = fresnel8(t, f0, v.dot(h));
            // `ggx_distribution`, `smith_visibility`.
            let ndh = n.dot(h).max_num(zero);
            let dd = ndh * ndh * ggx_k + one;
            let ggx = a2 / (sp(PI) * dd * dd);
            let gv = ndl * (ndv * ndv * smith_k + a2).sqrt();
            let gl = ndv * (ndl * ndl * smith_k + a2).sqrt();
            let smith = sp(0.5) / (gv + gl).max_num(sp(1e-6));
            let spec = f * (sp(PI) * ggx * smith);
            let diffuse = diffuse_color.hadamard(ones - f);
            let direct = (diffuse * dk + spec * sk) * ndl;
            let add = direct.hadamard(V8::splat(t, lc)) * vis;
            let on = ndl.not_le(zero) & vis.not_le(zero);
            c = V8::select(on, c + add, c);
        }
        c = c.lerp(base, sp(emissive));
        if let Some((start, end, color)) = self.fog {
            // `Frame::fog`.
            let p = g.p.load(t);
            let d = (p - V8::splat(t, self.cam.eye)).dot(V8::splat(t, self.cam.forward));
            let f = ((d - sp(start)) / sp((end - start).max(1e-6))).clamp(zero, one);
            c = c.lerp(V8::splat(t, color), f);
        }
        A3::store(c)
    }

    /// [`Frame::trace_job`]'s shading when [`Frame::lanes_ok`]: the camera rays of `job`
    /// in `rays` (at window positions `fx`, `fy`) hit the spheres `elem` (or nothing); each
    /// colour is added to its pixel in `out`. `hits` is storage for the AO and shadow rays'
    /// origins. Compiled for AVX2 + FMA, which the token `t` proves.
    #[allow(clippy::too_many_arguments)]
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn shade_job_lanes(
        &self,
        t: Avx2,
        s: &Spheres,
        job: &[Sample],
        (n, pass): (u32, u32),
        elem: &[u32; RAYS],
        (fx, fy): (&[f32; RAYS], &[f32; RAYS]),
        rngs: &mut [Rng; RAYS],
        rays: &mut Rays,
        hits: &mut [Option<Hit>; RAYS],
        out: &mut [[f32; 4]],
    ) {
        let m = job.len();
        let groups = m.div_ceil(LANES);
        let tr = self.tracer;
        let inst = &tr.instances[0];
        let style = &tr.styles[inst.object as usize];
        // Lane groups with a hit: about 60 % of a typical frame's blocks show only backdrop.
        let mut live = [false; GROUPS];
        for (j, &e) in elem.iter().enumerate().take(m) {
            live[j / LANES] |= e != NO_ELEMENT;
        }
        let mut geo = [Geo8::default(); GROUPS];
        for (gi, g) in geo.iter_mut().enumerate().take(groups) {
            if !live[gi] {
                continue;
            }
            let mut r = Rays8::default();
            for k in 0..LANES {
                let j = gi * LANES + k;
                if j >= m || elem[j] == NO_ELEMENT {
                    continue;
                }
                r.o.set(k, rays.origin(j));
                r.d.set(k, rays.dir(j));
                r.t[k] = rays.tmax[j];
                let (c, rad) = s.data.get(elem[j] as usize);
                r.c.set(k, c);
                r.r[k] = rad;
            }
            *g = self.lane_geometry(t, &r);
        }
        // Per slot: the backdrop or the base colour (the last group's reused, as one hit at
        // a time), and where AO or shadow rays leave from.
        let ao_on = matches!(self.opts.mode, Mode::AmbientOcclusion { .. });
        let need_hits = ao_on || self.opts.shadows == Shadows::Hard;
        let mut l8 = [Light8::default(); GROUPS];
        let mut alpha = [0.0f32; RAYS];
        let mut bgs = [[0.0f32; 4]; RAYS];
        let mut last: Option<(u32, [f32; 4])> = None;
        for j in 0..m {
            let (gi, k) = (j / LANES, j % LANES);
            if elem[j] == NO_ELEMENT {
                bgs[j] = self.backdrop.at(fx[j], fy[j], rays.dir(j));
                hits[j] = None;
                continue;
            }
            let e = elem[j];
            let group = s.groups[e as usize];
            let rgba = match last {
                Some((g, c)) if g == group => c,
                _ => {
                    let c = style.color(inst.index, group);
                    last = Some((group, c));
                    c
                }
            };
            l8[gi].base.set(k, v3(rgba[0], rgba[1], rgba[2]));
            alpha[j] = rgba[3];
            if need_hits {
                let g = &geo[gi];
                hits[j] = Some(Hit {
                    t: rays.tmax[j],
                    position: g.p.get(k),
                    normal: g.normal.get(k),
                    object: inst.object,
                    instance: inst.index,
                    group,
                    element: e,
                });
            }
            if n == 1 && ao_on {
                rngs[j] = self.ao_rng(job[j], n, pass);
            }
        }
        let mut lit: [Option<(&Hit, V3)>; RAYS] = [None; RAYS];
        if need_hits {
            for (j, l) in lit.iter_mut().enumerate().take(m) {
                *l = hits[j]
                    .as_ref()
                    .map(|h| (h, geo[j / LANES].n.get(j % LANES)));
            }
        }
        let ao = self.batch_ao(s, &lit[..m], rngs, rays);
        let vis = self.batch_shadows(s, &lit[..m], rays);
        // The pixel being summed, kept out of memory while consecutive slots share it (all of
        // a several-sample job's do): the same additions in the same order, without a
        // store-to-load round trip per sample.
        let (mut at, mut acc) = (job[0].at, out[job[0].at]);
        for gi in 0..groups {
            let l = &mut l8[gi];
            for k in 0..LANES.min(m - gi * LANES) {
                let j = gi * LANES + k;
                l.ao[k] = ao[j];
                for (i, v) in l.vis.iter_mut().enumerate() {
                    v[k] = vis[j][i];
                }
            }
            let c = if live[gi] {
                self.lane_colors(t, &style.material, style.emissive, &geo[gi], l)
            } else {
                A3::default()
            };
            for k in 0..LANES.min(m - gi * LANES) {
                let j = gi * LANES + k;
                // As `Frame::pixel` with one opaque layer (its `0 + x · 1` is `x`).
                let col = if elem[j] == NO_ELEMENT {
                    let bg = bgs[j];
                    finish(v3(bg[0], bg[1], bg[2]), bg[3])
                } else {
                    finish(c.get(k), alpha[j])
                };
                if job[j].at != at {
                    out[at] = acc;
                    at = job[j].at;
                    acc = out[at];
                }
                for q in 0..4 {
                    acc[q] += col[q];
                }
            }
        }
        out[at] = acc;
    }
}

#[cfg(test)]
mod tests {
    use super::{Geo8, Light8, Rays8, LANES};
    use crate::brdf::Brdf;
    use crate::lane8::{Avx2, F8};
    use crate::options::RenderOptions;
    use crate::shade::{Frame, Surf};
    use crate::tracer::{Hit, Tracer};
    use crate::vec3::{v3, V3};
    use ferromol_data::scene::{
        DirectionalLight, Fog, Material, Primitive, Projection, RenderObject, Scene, Style,
    };

    fn rng(seed: u64) -> impl FnMut() -> f32 {
        let mut s = seed;
        move || {
            s = crate::sample::mix64(s.wrapping_add(0x9e37_79b9_7f4a_7c15));
            (s >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    fn unit(rnd: &mut impl FnMut() -> f32) -> V3 {
        loop {
            let p = v3(2.0 * rnd() - 1.0, 2.0 * rnd() - 1.0, 2.0 * rnd() - 1.0);
            if (0.01..=1.0).contains(&p.dot(p)) {
                return p.normalize();
            }
        }
    }

    /// Scenes covering the lanes' branches: one to four lights, fog or none, both cameras.
    fn scenes() -> Vec<Scene> {
        let mut rnd = rng(5);
        let centers: Vec<[f32; 3]> = (0..50)
            .map(|_| [rnd() * 10.0, rnd() * 10.0, rnd() * 10.0])
            .collect();
        let obj = RenderObject::new(Primitive::Spheres {
            radii: vec![0.7; centers.len()],
            centers,
            groups: None,
        })
        .with_style(Style::uniform([0.7, 0.5, 0.3, 1.0]));
        let mut out = Vec::new();
        for (k, lights) in [1usize, 2, 4].into_iter().enumerate() {
            let mut sc = Scene {
                objects: vec![obj.clone()],
                ..Scene::default()
            };
            sc.fit_camera(1.3);
            sc.lights.directional = (0..lights)
                .map(|i| {
                    // Grazing lights too: wide light-view angles exercise the Fresnel
                    // term, which nearly vanishes for lights behind the viewer.
                    DirectionalLight::from_spherical(
                        [150.0, 95.0, 60.0, 120.0][i],
                        77.0 * i as f32 + 320.0,
                        0.3 + 0.2 * i as f32,
                    )
                })
                .collect();
            if k == 1 {
                sc.fog = Some(Fog {
                    start: 5.0,
                    end: 25.0,
                    color: Some([0.2, 0.3, 0.9]),
                });
            }
            if k == 2 {
                sc.camera.projection = Projection::Orthographic;
            }
            out.push(sc);
        }
        out
    }

    /// The eight-lane Schlick term equals `fresnel_schlick` bit for bit over cosines in
    /// and beyond `[0, 1]` and varied `f0`.
    #[test]
    fn fresnel_lanes_equal_scalar() {
        let Some(t) = Avx2::get() else {
            return;
        };
        let mut rnd = rng(17);
        for i in 0..20_000 {
            let mut c = [0.0f32; LANES];
            let mut f0 = super::A3::default();
            for (k, ck) in c.iter_mut().enumerate() {
                *ck = if i % 7 == 0 { 1.2 * rnd() - 0.1 } else { rnd() };
                f0.set(k, v3(rnd(), rnd(), 0.04));
            }
            let got = super::A3::store(super::fresnel8(t, f0.load(t), F8::load(t, &c)));
            for (k, &ck) in c.iter().enumerate() {
                let want = crate::brdf::fresnel_schlick(f0.get(k), ck);
                assert_eq!(
                    got.get(k).arr().map(f32::to_bits),
                    want.arr().map(f32::to_bits)
                );
            }
        }
    }

    /// Eight-lane geometry and colours equal the scalar `local_hit` / `world_hit` /
    /// `surface_prep_with` / `surface_finish` bit for bit, over random rays, spheres, base
    /// colours, materials (roughness 1), AO values and light visibilities.
    #[test]
    fn lanes_equal_scalar_shading() {
        let Some(t) = Avx2::get() else {
            return; // no AVX2 (or `FERROMOL_RT_NO_SIMD`): the lanes never run
        };
        let mut rnd = rng(11);
        for sc in scenes() {
            let mut tracer = Tracer::new(&sc);
            for round in 0..40 {
                let m = Material {
                    ambient: rnd() * 1.5,
                    diffuse: rnd() * 1.5,
                    specular: rnd() * 1.5,
                    metalness: [0.0, 1.0, rnd()][round % 3],
                    roughness: 1.0,
                };
                tracer.styles[0].material = m;
                tracer.styles[0].emissive = [0.0, rnd()][round % 2];
                let frame = Frame::new(&tracer, 64, 48, &RenderOptions::default());
                assert!(frame.lanes_ok().is_some());
                let mut r = Rays8::default();
                let mut l8 = Light8::default();
                for k in 0..LANES {
                    let c = v3(rnd() * 10.0, rnd() * 10.0, rnd() * 10.0);
                    let rad = 0.05 + 2.0 * rnd();
                    let d = unit(&mut rnd);
                    let tt = 0.5 + 30.0 * rnd();
                    // A point near the sphere, reached from `o` along `d` after `tt`.
                    let p = c + unit(&mut rnd) * (rad * (0.999 + 0.002 * rnd()));
                    let o = p - d * tt;
                    r.o.set(k, o);
                    r.d.set(k, d);
                    r.t[k] = tt;
                    r.c.set(k, c);
                    r.r[k] = rad;
                    l8.base.set(k, v3(rnd(), rnd(), rnd()));
                    l8.ao[k] = [1.0, 0.0, rnd()][k % 3];
                    for v in &mut l8.vis {
                        v[k] = if rnd() < 0.3 { 0.0 } else { 1.0 };
                    }
                }
                let g: Geo8 = frame.lane_geometry(t, &r);
                let col = frame.lane_colors(t, &m, tracer.styles[0].emissive, &g, &l8);
                for k in 0..LANES {
                    let (o, d) = (r.o.get(k), r.d.get(k));
                    let p = o + d * r.t[k];
                    let normal = ((p - r.c.get(k)) * (1.0 / r.r[k])).normalize();
                    let h = Hit {
                        t: r.t[k],
                        position: o + d * r.t[k],
                        normal,
                        object: 0,
                        instance: 0,
                        group: 0,
                        element: 0,
                    };
                    let base = l8.base.get(k);
                    let rgba = [base.x, base.y, base.z, 1.0];
                    let sf: Surf = frame.surface_prep_with(&h, rgba, Some(Brdf::new(base, &m)));
                    let (_, n, v) = sf.lit.unwrap();
                    let bits = |v: V3| v.arr().map(f32::to_bits);
                    assert_eq!(bits(g.p.get(k)), bits(h.position));
                    assert_eq!(bits(g.normal.get(k)), bits(h.normal));
                    assert_eq!(bits(g.n.get(k)), bits(n));
                    assert_eq!(bits(g.v.get(k)), bits(v));
                    let (want, _) = frame.surface_finish(&h, &sf, l8.ao[k], |i, _| l8.vis[i][k]);
                    assert_eq!(bits(col.get(k)), bits(want), "round {round} lane {k}");
                }
            }
        }
    }
}
