//! One box test for a whole coherent packet: when every ray of a [`Rays`] packet points
//! into the same octant, the packet is bounded by its origins' box and its reciprocal
//! directions' ranges, and one conservative slab test of that bound against a node's eight
//! children replaces the per-ray tests (interval arithmetic: a child that any ray of the
//! packet crosses within its interval passes). Coherent packets (one pixel's samples, a
//! 4 × 4 pixel block, one light's shadow rays) then cost about one ray per node instead of
//! one per ray; the leaves still run every ray's own sphere kernel, so the answers are the
//! per-ray ones (the traversal may only visit more leaves, which for the nearest root or
//! any hit changes nothing but exact ties; the slabs are formed as `(b − o) · 1/d`, a
//! last-bit difference at box faces as in [`crate::packet`]).

use crate::packet_hit::{Rays, RAYS};
use crate::wide::{WideNode, WIDTH};

/// A packet's bound for the shared box test.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fat {
    /// Per axis, the origin coordinate the near planes are measured from (the packet's
    /// largest for a positive direction, smallest for a negative one)…
    o_near: [f32; 3],
    /// … and the one the far planes are measured from (the other end).
    o_far: [f32; 3],
    /// Per axis, the two ends of the reciprocal directions' range (same sign).
    i_lo: [f32; 3],
    i_hi: [f32; 3],
    /// Near-plane rows, shared by every ray.
    near: [usize; 3],
    /// Smallest `tmin` of the packet.
    tmin: f32,
    /// Largest `tmax` of the packet when it was built.
    pub(crate) tmax: f32,
}

/// Packets of fewer rays keep the per-ray test (nothing to share).
const FAT_MIN: u32 = 3;

impl Fat {
    /// The bound of the rays `rays` of `p`, or `None` when they point into different
    /// octants (or are too few to share a test).
    #[inline(always)]
    pub(crate) fn of(p: &Rays, rays: u32) -> Option<Fat> {
        if rays.count_ones() < FAT_MIN {
            return None;
        }
        let k0 = rays.trailing_zeros() as usize;
        let rb0 = p.ray_box(k0);
        let near = rb0.near;
        let (mut omin, mut omax) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        let (mut imin, mut imax) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        let (mut tmin, mut tmax) = (f32::INFINITY, f32::NEG_INFINITY);
        let mut m = rays;
        while m != 0 {
            let k = m.trailing_zeros() as usize;
            m &= m - 1;
            let rb = p.ray_box(k);
            if rb.near != near {
                return None;
            }
            let (o, inv) = (rb.o.arr(), rb.inv.arr());
            for a in 0..3 {
                omin[a] = omin[a].min(o[a]);
                omax[a] = omax[a].max(o[a]);
                imin[a] = imin[a].min(inv[a]);
                imax[a] = imax[a].max(inv[a]);
            }
            tmin = tmin.min(p.tmin[k]);
            tmax = tmax.max(p.tmax[k]);
        }
        let pos = |a: usize| near[a] == 2 * a;
        Some(Fat {
            o_near: std::array::from_fn(|a| if pos(a) { omax[a] } else { omin[a] }),
            o_far: std::array::from_fn(|a| if pos(a) { omin[a] } else { omax[a] }),
            i_lo: imin,
            i_hi: imax,
            near,
            tmin,
            tmax,
        })
    }
}

/// The largest `tmax` among the rays `live` of `p` (closest-hit traces shrink them).
#[inline(always)]
pub(crate) fn max_tmax(p: &Rays, mut live: u32) -> f32 {
    let mut t = f32::NEG_INFINITY;
    while live != 0 {
        let k = live.trailing_zeros() as usize;
        live &= live - 1;
        t = t.max(p.tmax[k]);
    }
    t
}

/// The children of `n` the bound `f` may cross within `(f.tmin, tmax)`: `kid[i]` = `live`
/// for those (empty otherwise), `tn[i]` its conservative entry distance.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // lane i of six rows
fn kids_scalar(
    n: &WideNode,
    f: &Fat,
    tmax: f32,
    live: u32,
    kid: &mut [u32; WIDTH],
    tn: &mut [f32; WIDTH],
) {
    for i in 0..WIDTH {
        let mut t0 = f.tmin;
        let mut t1 = tmax;
        for a in 0..3 {
            let near = n.b[f.near[a]][i] - f.o_near[a];
            let far = n.b[f.near[a] ^ 1][i] - f.o_far[a];
            t0 = t0.max((near * f.i_lo[a]).min(near * f.i_hi[a]));
            t1 = t1.min((far * f.i_lo[a]).max(far * f.i_hi[a]));
        }
        if t0 <= t1 {
            kid[i] = live;
            tn[i] = t0;
        }
    }
}

/// [`kids_scalar`] with AVX2 (the same operations, so the same results); only for code
/// compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn kids_avx2(
    n: &WideNode,
    f: &Fat,
    tmax: f32,
    live: u32,
    kid: &mut [u32; WIDTH],
    tn: &mut [f32; WIDTH],
) {
    use std::arch::x86_64::*;
    let b = n.b.as_ptr() as *const f32;
    let mut t0 = _mm256_set1_ps(f.tmin);
    let mut t1 = _mm256_set1_ps(tmax);
    for a in 0..3 {
        let near = _mm256_sub_ps(
            _mm256_load_ps(b.add(f.near[a] * WIDTH)),
            _mm256_set1_ps(f.o_near[a]),
        );
        let far = _mm256_sub_ps(
            _mm256_load_ps(b.add((f.near[a] ^ 1) * WIDTH)),
            _mm256_set1_ps(f.o_far[a]),
        );
        let (lo, hi) = (_mm256_set1_ps(f.i_lo[a]), _mm256_set1_ps(f.i_hi[a]));
        t0 = _mm256_max_ps(
            t0,
            _mm256_min_ps(_mm256_mul_ps(near, lo), _mm256_mul_ps(near, hi)),
        );
        t1 = _mm256_min_ps(
            t1,
            _mm256_max_ps(_mm256_mul_ps(far, lo), _mm256_mul_ps(far, hi)),
        );
    }
    let hit = _mm256_cmp_ps::<_CMP_LE_OQ>(t0, t1);
    let rays = _mm256_and_si256(_mm256_castps_si256(hit), _mm256_set1_epi32(live as i32));
    _mm256_storeu_si256(kid.as_mut_ptr() as *mut __m256i, rays);
    _mm256_storeu_ps(
        tn.as_mut_ptr(),
        _mm256_blendv_ps(_mm256_set1_ps(f32::INFINITY), t0, hit),
    );
}

/// [`kids_scalar`], with AVX2 when `AVX` (only from code compiled with AVX2).
#[inline(always)]
pub(crate) fn kids<const AVX: bool>(
    n: &WideNode,
    f: &Fat,
    tmax: f32,
    live: u32,
    kid: &mut [u32; WIDTH],
    tn: &mut [f32; WIDTH],
) {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: `AVX` is only set from code compiled with AVX2.
        unsafe { kids_avx2(n, f, tmax, live, kid, tn) };
        return;
    }
    kids_scalar(n, f, tmax, live, kid, tn);
}

const _: () = assert!(RAYS <= 32, "ray masks are u32");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vec3::v3;

    /// The shared test passes every child that some ray of the packet passes alone (scalar
    /// and AVX2 alike), and mixed octants fall back to the per-ray tests.
    #[test]
    fn shared_box_test_is_conservative() {
        let mut s = 17u64;
        let mut rnd = || {
            s = crate::sample::mix64(s.wrapping_add(0x9e37_79b9_7f4a_7c15));
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let (mut passed, mut tried) = (0, 0);
        for round in 0..400 {
            let mut node = WideNode {
                b: [[0.0; WIDTH]; 6],
                child: [0; WIDTH],
                count: [0; WIDTH],
            };
            for i in 0..WIDTH {
                for a in 0..3 {
                    let (c, h) = (rnd() * 20.0, 0.2 + rnd() * 3.0);
                    node.b[2 * a][i] = c - h;
                    node.b[2 * a + 1][i] = c + h;
                }
            }
            let mut p = Rays::default();
            let eye = v3(rnd(), rnd(), rnd()) * 20.0 - v3(0.0, 0.0, 30.0);
            let aim = (v3(10.0, 10.0, 10.0) - eye).normalize();
            let spread = if round % 2 == 0 { 0.05 } else { 0.5 };
            for _ in 0..3 + round % 13 {
                let jit = v3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * spread;
                let o = eye + v3(rnd(), rnd(), rnd()) * spread;
                p.push(o, (aim + jit).normalize(), rnd(), 30.0 + rnd() * 30.0);
            }
            let all = ((1u64 << p.len) - 1) as u32;
            let Some(f) = Fat::of(&p, all) else {
                continue;
            };
            let (mut kid, mut tn) = ([0u32; WIDTH], [f32::INFINITY; WIDTH]);
            kids_scalar(&node, &f, f.tmax, all, &mut kid, &mut tn);
            if crate::simd::has_avx2() {
                let (mut k2, mut t2) = ([0u32; WIDTH], [f32::INFINITY; WIDTH]);
                // SAFETY: the CPU has AVX2.
                unsafe { kids_avx2(&node, &f, f.tmax, all, &mut k2, &mut t2) };
                assert_eq!(kid, k2);
                assert_eq!(tn.map(f32::to_bits), t2.map(f32::to_bits));
            }
            let mut dist = [0.0f32; WIDTH];
            for k in 0..p.len {
                let alone = crate::simd::node_hits_scalar(
                    &node,
                    p.ray_box(k),
                    p.tmin[k],
                    p.tmax[k],
                    &mut dist,
                );
                for i in 0..WIDTH {
                    if alone >> i & 1 == 1 {
                        assert_eq!(kid[i], all, "round {round} ray {k} child {i}");
                        assert!(tn[i] <= dist[i] + 1e-4 * dist[i].abs().max(1.0));
                        passed += 1;
                    }
                }
                tried += 1;
            }
        }
        assert!(passed > 300 && tried > 1000, "{passed} {tried}");
        let mut mixed = Rays::default();
        for d in [v3(1.0, 0.0, 0.0), v3(-1.0, 0.2, 0.0), v3(0.5, 0.5, 0.7)] {
            mixed.push(v3(0.0, 0.0, 0.0), d.normalize(), 0.0, 10.0);
        }
        assert!(Fat::of(&mixed, 0b111).is_none());
    }
}
