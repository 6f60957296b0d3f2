//! Ray packets with their own origins and intervals: camera rays of neighbouring pixels or
//! of one pixel's samples (closest hit), and shadow or short AO rays leaving nearby hit
//! points (any hit). Each wide node is fetched once for the packet and every live ray is
//! tested against its eight child boxes with the single-ray arithmetic (`b · 1/d − o · 1/d`,
//! same operation order), so every ray gets exactly the answer it gets alone: the same
//! boxes pass, and the leaves run the single-ray sphere kernels. A child is visited with
//! the rays that hit its box, nearest entry (over those rays) first; a popped child drops
//! the rays whose current `tmax` is already nearer than its entry (closest hit), as the
//! single-ray traversal does.

use crate::geom::{Spheres, NO_ELEMENT};
use crate::packet::{push_children, Entry};
use crate::packet_fat::{self, Fat};
use crate::simd::{self, avx2_dispatch};
use crate::vec3::V3;
use crate::wide::{RayBox, WideNode, WIDTH};
use std::mem::MaybeUninit;

/// Rays per packet (bits of the ray masks).
pub const RAYS: usize = 16;
/// Traversal stack entries (as for single rays: at most 7 pushes per level).
const STACK: usize = 512;

/// Up to [`RAYS`] unit rays with their intervals `(tmin, tmax)`; closest-hit tracing
/// shrinks `tmax` to the hit distance.
#[derive(Clone, Debug)]
#[repr(C, align(32))]
pub struct Rays {
    /// Upper ends (the hit distance after a closest-hit trace).
    pub tmax: [f32; RAYS],
    /// Lower ends.
    pub tmin: [f32; RAYS],
    /// Number of rays.
    pub len: usize,
    /// Box-test data (origin, 1/d, o/d, near planes) per ray.
    rb: [RayBox; RAYS],
    /// Unit directions.
    d: [V3; RAYS],
}

impl Default for Rays {
    fn default() -> Self {
        // Unused slots are never read: a constant, not `RayBox::new` (three divisions each).
        let rb = RayBox {
            o: V3::default(),
            inv: V3::default(),
            oi: V3::default(),
            near: [0, 2, 4],
        };
        Rays {
            tmax: [0.0; RAYS],
            tmin: [0.0; RAYS],
            len: 0,
            rb: [rb; RAYS],
            d: [V3::default(); RAYS],
        }
    }
}

impl Rays {
    /// Adds the unit ray `o + t d`, `t` in `(tmin, tmax)`; returns its slot.
    #[inline]
    pub fn push(&mut self, o: V3, d: V3, tmin: f32, tmax: f32) -> usize {
        self.push_box(RayBox::new(o, d), d, tmin, tmax)
    }

    /// Adds the unit ray along `d` whose box-test data `rb` is already prepared (equal to
    /// `RayBox::new(rb.o, d)`): the same slot as [`Rays::push`].
    #[inline]
    pub fn push_box(&mut self, rb: RayBox, d: V3, tmin: f32, tmax: f32) -> usize {
        let k = self.len;
        assert!(k < RAYS, "packet full");
        self.rb[k] = rb;
        self.d[k] = d;
        self.tmin[k] = tmin;
        self.tmax[k] = tmax;
        self.len += 1;
        k
    }

    /// Adds one ray per row of `head` (its `o`, `inv`, `oi.x`, `oi.y`; lane `j` of `tail`
    /// holds ray `j`'s `oi.z`, `d.x`, `d.y`, `d.z`, `tmax`), all from `tmin`: the slots
    /// [`Rays::push_box`] makes of the same values, the box floats copied as one block.
    #[inline]
    pub(crate) fn push_lanes(&mut self, head: &[[f32; 8]], tail: &[[f32; 8]; 5], tmin: f32) {
        for (j, h) in head.iter().enumerate() {
            let k = self.len + j;
            assert!(k < RAYS, "packet full");
            let row = |a: usize, i: f32| if i >= 0.0 { 2 * a } else { 2 * a + 1 };
            let rb = &mut self.rb[k];
            // SAFETY: `RayBox` and `V3` are `repr(C)`: `o`, `inv`, `oi` are nine adjacent
            // `f32`s at its start, of which `h` fills the first eight.
            unsafe { std::ptr::copy_nonoverlapping(h.as_ptr(), (rb as *mut RayBox).cast(), 8) };
            rb.oi.z = tail[0][j];
            rb.near = [row(0, h[3]), row(1, h[4]), row(2, h[5])];
            self.d[k] = V3 {
                x: tail[1][j],
                y: tail[2][j],
                z: tail[3][j],
            };
            self.tmin[k] = tmin;
            self.tmax[k] = tail[4][j];
        }
        self.len += head.len();
    }

    /// Slot `k`'s box-test data and direction (for tests comparing packets).
    #[cfg(test)]
    pub(crate) fn slot(&self, k: usize) -> (RayBox, V3) {
        (self.rb[k], self.d[k])
    }

    /// Adds the unit ray `o + t d` for the direction `d` that `proto` was made for
    /// (`RayBox::new(_, d)`): the same slot as [`Rays::push`], its reciprocal reused.
    #[inline]
    pub fn push_from(&mut self, proto: &RayBox, o: V3, d: V3, tmin: f32, tmax: f32) -> usize {
        self.push_box(proto.with_origin(o), d, tmin, tmax)
    }

    /// Empties the packet for reuse: cheaper than a new one (about 1 KiB), and the stale
    /// slots are never read (every test is masked by the rays in use).
    #[inline]
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Whether no more rays fit.
    pub fn is_full(&self) -> bool {
        self.len == RAYS
    }

    /// Box-test data of ray `k`.
    #[inline(always)]
    pub(crate) fn ray_box(&self, k: usize) -> &RayBox {
        &self.rb[k]
    }

    /// Origin of ray `k`.
    pub fn origin(&self, k: usize) -> V3 {
        self.rb[k].o
    }

    /// Direction of ray `k`.
    pub fn dir(&self, k: usize) -> V3 {
        self.d[k]
    }

    /// All rays, as bits.
    fn all(&self) -> u32 {
        ((1u64 << self.len) - 1) as u32
    }

    /// The rays among `rays` whose `tmax` is at least `t`.
    #[inline(always)]
    fn reaching(&self, mut rays: u32, t: f32) -> u32 {
        let mut out = rays;
        while rays != 0 {
            let k = rays.trailing_zeros() as usize;
            rays &= rays - 1;
            if self.tmax[k] < t {
                out &= !(1 << k);
            }
        }
        out
    }
}

/// For every live ray, the child boxes it crosses within its interval, gathered per child
/// (bit `k` of `kid[i]`: ray `k` hits child `i`), and per child the nearest entry distance
/// over the rays that hit it (`tn`).
#[inline(always)]
fn kids_scalar(
    n: &WideNode,
    p: &Rays,
    mut live: u32,
    kid: &mut [u32; WIDTH],
    tn: &mut [f32; WIDTH],
) {
    let mut dist = [0.0f32; WIDTH];
    while live != 0 {
        let k = live.trailing_zeros() as usize;
        live &= live - 1;
        let mut h = simd::node_hits_scalar(n, &p.rb[k], p.tmin[k], p.tmax[k], &mut dist);
        while h != 0 {
            let i = h.trailing_zeros() as usize;
            h &= h - 1;
            kid[i] |= 1 << k;
            tn[i] = tn[i].min(dist[i]);
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::*;
    use std::arch::x86_64::*;

    /// [`Rays::reaching`] with AVX2 (two compares of the sixteen `tmax`); only for code
    /// compiled with AVX2 + FMA.
    #[inline(always)]
    pub unsafe fn reaching(p: &Rays, rays: u32, t: f32) -> u32 {
        let tv = _mm256_set1_ps(t);
        let lo = _mm256_load_ps(p.tmax.as_ptr());
        let hi = _mm256_load_ps(p.tmax.as_ptr().add(8));
        // Not less than (unordered true): the scalar test keeps the ray unless `tmax < t`.
        let keep_lo = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_NLT_UQ>(lo, tv)) as u32;
        let keep_hi = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_NLT_UQ>(hi, tv)) as u32;
        rays & (keep_lo | keep_hi << 8)
    }

    /// [`packet_fat::max_tmax`] with AVX2: the sixteen `tmax`, those of rays outside `live`
    /// (and NaNs, which `f32::max` skips) replaced by `-inf`, reduced with `maxps`. The
    /// values left are ordered, so their maximum is the scalar loop's (the serial chain of
    /// NaN-aware `max`es was an eighth of the closest-hit packets' time).
    #[inline(always)]
    pub unsafe fn max_tmax(p: &Rays, live: u32) -> f32 {
        let bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        let lane = |v: __m256, bits: u32| {
            let on = _mm256_castsi256_ps(_mm256_cmpeq_epi32(
                _mm256_and_si256(_mm256_set1_epi32(bits as i32), bit),
                bit,
            ));
            let keep = _mm256_and_ps(on, _mm256_cmp_ps::<_CMP_ORD_Q>(v, v));
            _mm256_blendv_ps(_mm256_set1_ps(f32::NEG_INFINITY), v, keep)
        };
        let lo = lane(_mm256_load_ps(p.tmax.as_ptr()), live);
        let hi = lane(_mm256_load_ps(p.tmax.as_ptr().add(8)), live >> 8);
        let m8 = _mm256_max_ps(lo, hi);
        let m4 = _mm_max_ps(_mm256_castps256_ps128(m8), _mm256_extractf128_ps::<1>(m8));
        let m2 = _mm_max_ps(m4, _mm_movehl_ps(m4, m4));
        _mm_cvtss_f32(_mm_max_ss(m2, _mm_shuffle_ps::<1>(m2, m2)))
    }

    /// [`kids_scalar`] with AVX2 (the arithmetic of [`simd::node_hits_avx2`] per ray, the
    /// node's rows loaded once); only for code compiled with AVX2 + FMA.
    #[inline(always)]
    pub unsafe fn kids(
        n: &WideNode,
        p: &Rays,
        mut live: u32,
        kid: &mut [u32; WIDTH],
        tn: &mut [f32; WIDTH],
    ) {
        let b = n.b.as_ptr() as *const f32;
        let rows: [__m256; 6] = std::array::from_fn(|j| _mm256_load_ps(b.add(j * WIDTH)));
        let inf = _mm256_set1_ps(f32::INFINITY);
        let mut acc = _mm256_setzero_si256();
        let mut near = inf;
        while live != 0 {
            let k = live.trailing_zeros() as usize;
            live &= live - 1;
            let r = &p.rb[k];
            let [nx, ny, nz] = r.near;
            // A plain function, not a closure: closures do not inherit AVX2.
            #[inline(always)]
            unsafe fn slab(rows: &[__m256; 6], near: usize, inv: f32, oi: f32) -> (__m256, __m256) {
                let (i, o) = (_mm256_set1_ps(inv), _mm256_set1_ps(oi));
                (
                    _mm256_fmsub_ps(rows[near], i, o),
                    _mm256_fmsub_ps(rows[near ^ 1], i, o),
                )
            }
            let (x0, x1) = slab(&rows, nx, r.inv.x, r.oi.x);
            let (y0, y1) = slab(&rows, ny, r.inv.y, r.oi.y);
            let (z0, z1) = slab(&rows, nz, r.inv.z, r.oi.z);
            let t0 = _mm256_max_ps(
                _mm256_max_ps(x0, y0),
                _mm256_max_ps(z0, _mm256_set1_ps(p.tmin[k])),
            );
            let t1 = _mm256_min_ps(
                _mm256_min_ps(x1, y1),
                _mm256_min_ps(z1, _mm256_set1_ps(p.tmax[k])),
            );
            let hit = _mm256_cmp_ps::<_CMP_LE_OQ>(t0, t1);
            acc = _mm256_or_si256(
                acc,
                _mm256_and_si256(_mm256_castps_si256(hit), _mm256_set1_epi32(1 << k)),
            );
            near = _mm256_min_ps(near, _mm256_blendv_ps(inf, t0, hit));
        }
        _mm256_storeu_si256(kid.as_mut_ptr() as *mut __m256i, acc);
        _mm256_storeu_ps(tn.as_mut_ptr(), near);
    }
}

/// [`kids_scalar`], with AVX2 when `AVX` (only from code compiled with AVX2 + FMA).
#[inline(always)]
fn ray_kids<const AVX: bool>(
    n: &WideNode,
    p: &Rays,
    live: u32,
    kid: &mut [u32; WIDTH],
    tn: &mut [f32; WIDTH],
) {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: `AVX` is only set from code compiled with AVX2 + FMA.
        unsafe { avx::kids(n, p, live, kid, tn) };
        return;
    }
    kids_scalar(n, p, live, kid, tn);
}

/// Which packets share one box test per node ([`crate::packet_fat`]): bit 0 any-hit,
/// bit 1 closest-hit. `FERROMOL_RT_NO_FAT` turns both off (as its documentation always
/// said; it used to be ignored), `FERROMOL_RT_FAT=N` picks the bits (for A/B timing).
fn fat_mode() -> u32 {
    static ON: std::sync::OnceLock<u32> = std::sync::OnceLock::new();
    *ON.get_or_init(|| {
        if std::env::var_os("FERROMOL_RT_NO_FAT").is_some() {
            return 0;
        }
        std::env::var("FERROMOL_RT_FAT")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(3)
    })
}

/// [`Rays::reaching`] with AVX2 when `AVX` (only from code compiled with AVX2 + FMA).
#[inline(always)]
fn reaching<const AVX: bool>(p: &Rays, rays: u32, t: f32) -> u32 {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: `AVX` is only set from code compiled with AVX2 + FMA.
        return unsafe { avx::reaching(p, rays, t) };
    }
    p.reaching(rays, t)
}

/// [`packet_fat::max_tmax`] with AVX2 when `AVX` (only from code compiled with AVX2 + FMA).
#[inline(always)]
fn max_tmax<const AVX: bool>(p: &Rays, live: u32) -> f32 {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: `AVX` is only set from code compiled with AVX2 + FMA.
        return unsafe { avx::max_tmax(p, live) };
    }
    packet_fat::max_tmax(p, live)
}

impl Spheres {
    /// Visits the leaves the rays of `p` may reach, nearest child first; `leaf(first,
    /// count, live, p)` tests the rays `live` and returns the rays that are done (any hit).
    #[inline(always)]
    fn traverse_packet<const AVX: bool, const CLOSEST: bool>(
        &self,
        p: &mut Rays,
        start: u32,
        mut leaf: impl FnMut(usize, usize, u32, &mut Rays) -> u32,
    ) -> u32 {
        let mut done = 0u32;
        if self.bvh.nodes.is_empty() || start == 0 {
            return done;
        }
        let fm = fat_mode();
        let fat = if fm & (if CLOSEST { 2 } else { 1 }) != 0 {
            Fat::of(p, start)
        } else {
            None
        };
        let mut stack = [const { MaybeUninit::<Entry>::uninit() }; STACK];
        let mut sp = 0usize;
        let mut cur = Entry {
            child: 0,
            count: 0,
            rays: start,
            key: f32::NEG_INFINITY,
        };
        loop {
            let mut live = cur.rays & !done;
            if CLOSEST {
                live = reaching::<AVX>(p, live, cur.key);
            }
            if live != 0 {
                if cur.count > 0 {
                    done |= leaf(cur.child as usize, cur.count as usize, live, p);
                    if !CLOSEST && done == start {
                        return done;
                    }
                } else {
                    let node = &self.bvh.nodes[cur.child as usize];
                    let mut kid = [0u32; WIDTH];
                    let mut tn = [f32::INFINITY; WIDTH];
                    if let Some(f) = &fat {
                        // Closest hit: the bound reaches as far as its farthest live ray.
                        let tmax = if CLOSEST {
                            max_tmax::<AVX>(p, live)
                        } else {
                            f.tmax
                        };
                        packet_fat::kids::<AVX>(node, f, tmax, live, &mut kid, &mut tn);
                    } else {
                        ray_kids::<AVX>(node, p, live, &mut kid, &mut tn);
                    }
                    push_children(&mut stack, &mut sp, node, &kid, &tn);
                }
            }
            if sp == 0 {
                return done;
            }
            sp -= 1;
            // SAFETY: slots below the old `sp` were written before.
            cur = unsafe { stack[sp].assume_init() };
        }
    }

    #[inline(always)]
    fn intersect_rays_impl<const AVX: bool>(&self, p: &mut Rays, hit: &mut [u32; RAYS]) {
        for h in hit.iter_mut().take(p.len) {
            *h = NO_ELEMENT;
        }
        let start = p.all();
        self.traverse_packet::<AVX, true>(p, start, |f, c, mut live, p| {
            while live != 0 {
                let k = live.trailing_zeros() as usize;
                live &= live - 1;
                let (o, d) = (p.rb[k].o, p.d[k]);
                let (t0, t1) = (p.tmin[k], p.tmax[k]);
                let h = if AVX {
                    simd::spheres_nearest_avx2(&self.data, o, d, f, c, t0, t1)
                } else {
                    simd::spheres_nearest_scalar(&self.data, o, d, f, c, t0, t1)
                };
                if let Some((t, i)) = h {
                    p.tmax[k] = t;
                    hit[k] = i as u32;
                }
            }
            0
        });
    }

    #[inline(always)]
    fn occluded_rays_impl<const AVX: bool>(&self, p: &mut Rays) -> u32 {
        // No test of the start sphere's leaf-order neighbours first (the single rays'
        // shortcut): in the benchmark scenes it blocked only 10 % of the shadow and AO rays
        // and cost as many sphere tests as all the leaves; the nearest-first traversal
        // finds those blockers soon anyway (measured 4–6 % faster without it).
        let all = p.all();
        self.traverse_packet::<AVX, false>(p, all, |f, c, mut live, p| {
            let mut out = 0;
            while live != 0 {
                let k = live.trailing_zeros() as usize;
                live &= live - 1;
                let (o, d) = (p.rb[k].o, p.d[k]);
                if simd::spheres_any::<AVX>(&self.data, o, d, f, c, p.tmin[k], p.tmax[k]) {
                    out |= 1 << k;
                }
            }
            out
        })
    }

    avx2_dispatch!(
        /// Closest hits of the rays of `p`: `hit[k]` the sphere (BVH order) or
        /// [`NO_ELEMENT`], `p.tmax[k]` its distance; each the single-ray answer.
        pub fn intersect_rays / intersect_rays_avx2 / intersect_rays_impl
        (&self, p: &mut Rays, hit: &mut [u32; RAYS]) -> ());

    avx2_dispatch!(
        /// The rays of `p` (bits) that a sphere blocks within their intervals.
        pub fn occluded_rays / occluded_rays_avx2 / occluded_rays_impl
        (&self, p: &mut Rays) -> u32);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::LocalRay;
    use crate::vec3::v3;

    /// Packets of camera-like rays (scalar and dispatched) find exactly the single ray's
    /// nearest sphere and distance; packets of rays leaving spheres are blocked exactly
    /// when the single ray is.
    #[test]
    fn ray_packets_agree_with_single_rays() {
        let mut s = 5u64;
        let mut rnd = || {
            s = crate::sample::mix64(s.wrapping_add(0x9e37_79b9_7f4a_7c15));
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let data: Vec<[f32; 4]> = (0..5000)
            .map(|_| [rnd() * 30.0, rnd() * 30.0, rnd() * 30.0, 0.3 + 0.5 * rnd()])
            .collect();
        let sph = Spheres::from_data(data, None);
        let (mut hits, mut blocked, mut open) = (0, 0, 0);
        for round in 0..800 {
            let eye = v3(15.0, 15.0, -40.0) + v3(rnd(), rnd(), rnd()) * 10.0;
            let aim = v3(15.0, 15.0, 15.0) + v3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 20.0;
            let spread = if round % 2 == 0 { 0.02 } else { 0.6 };
            let m = 1 + (rnd() * RAYS as f32) as usize % RAYS;
            let mut p = Rays::default();
            for _ in 0..m {
                let jit = v3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * spread;
                let d = ((aim - eye).normalize() + jit).normalize();
                let o = eye + v3(rnd(), rnd(), rnd()) * 0.5;
                p.push(o, d, rnd() * 5.0, 40.0 + rnd() * 40.0);
            }
            let start = p.clone();
            let mut q = p.clone();
            let (mut h1, mut h2) = ([0u32; RAYS], [0u32; RAYS]);
            sph.intersect_rays_impl::<false>(&mut p, &mut h1);
            sph.intersect_rays(&mut q, &mut h2);
            let mut shadow = Rays::default();
            let l = v3(0.3, 0.8, -0.5).normalize();
            for k in 0..m {
                let ray = LocalRay {
                    o: start.origin(k),
                    d: start.dir(k),
                };
                // Scalar packets against scalar single rays, dispatched against dispatched
                // (the AVX2 kernels fuse multiply-adds: last-bit differences).
                let want = sph.intersect_impl::<false>(&ray, start.tmin[k], start.tmax[k]);
                let want2 = sph.intersect(&ray, start.tmin[k], start.tmax[k]);
                assert_eq!(h1[k], want.map_or(NO_ELEMENT, |h| h.element));
                assert_eq!(h2[k], want2.map_or(NO_ELEMENT, |h| h.element));
                assert_eq!(
                    q.tmax[k].to_bits(),
                    want2.map_or(start.tmax[k], |h| h.t).to_bits()
                );
                if let Some(h) = want {
                    assert_eq!(p.tmax[k].to_bits(), h.t.to_bits());
                    hits += 1;
                    let pos = ray.o + ray.d * h.t;
                    if h.normal.dot(l) > 0.0 {
                        shadow.push(pos + h.normal * 1e-3, l, 0.0, f32::INFINITY);
                    }
                }
            }
            let mut s2 = shadow.clone();
            let b1 = sph.occluded_rays_impl::<false>(&mut shadow);
            let b2 = sph.occluded_rays(&mut s2);
            for k in 0..shadow.len {
                let ray = LocalRay {
                    o: shadow.origin(k),
                    d: shadow.dir(k),
                };
                let want = sph.occluded_impl::<false>(&ray, 0.0, f32::INFINITY, NO_ELEMENT);
                assert_eq!(b1 >> k & 1 == 1, want);
                let want2 = sph.occluded(&ray, 0.0, f32::INFINITY, NO_ELEMENT);
                assert_eq!(b2 >> k & 1 == 1, want2);
                if want {
                    blocked += 1;
                } else {
                    open += 1;
                }
            }
        }
        assert!(
            hits > 2000 && blocked > 300 && open > 300,
            "{hits} {blocked} {open}"
        );
    }

    /// The AVX2 `max_tmax` equals the scalar loop for every live set, with infinite,
    /// NaN and equal `tmax` among the rays.
    #[test]
    fn max_tmax_avx2_equals_scalar() {
        if !simd::has_avx2() {
            return;
        }
        let mut s = 11u64;
        let mut p = Rays::default();
        for round in 0..2000u32 {
            for k in 0..RAYS {
                s = crate::sample::mix64(s.wrapping_add(0x9e37_79b9_7f4a_7c15));
                p.tmax[k] = match s % 9 {
                    0 => f32::INFINITY,
                    1 => f32::NAN,
                    2 => 7.5,
                    _ => (s >> 40) as f32 / 1e4,
                };
            }
            let live = if round == 0 {
                0
            } else {
                (s >> 7) as u32 & 0xffff
            };
            let want = packet_fat::max_tmax(&p, live);
            // SAFETY: the CPU has AVX2.
            let got = unsafe { avx::max_tmax(&p, live) };
            assert_eq!(got.to_bits(), want.to_bits(), "{live:#x} {:?}", p.tmax);
        }
    }
}
