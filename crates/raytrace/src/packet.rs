//! Occlusion packets: the ambient-occlusion rays of one hit point leave from one origin,
//! so they are traced together. Each node is fetched once for the whole packet, its child
//! boxes are made origin-relative once (`box − origin`, shared by every ray), and every
//! live ray of the packet is tested against the eight children; a child is visited with
//! the subset of rays that hit it, nearest box (from the shared origin) first. Any-hit:
//! a blocked ray leaves the packet. The answer of every ray equals the single-ray
//! [`crate::geom::Spheres::occluded`] (same sphere kernel; the slab products are formed
//! as `(b − o) · 1/d` instead of `b · 1/d − o · 1/d`, a last-bit difference at box faces).

use crate::geom::{Spheres, NO_ELEMENT};
use crate::simd::{self, avx2_dispatch};
use crate::vec3::V3;
use crate::wide::{WideNode, WIDTH};
use std::mem::MaybeUninit;

/// Rays per packet (bits of the ray masks).
pub const PACKET: usize = 16;
/// Fewer rays than this go one by one: measured at 100 k spheres, packets of 1–2 rays were
/// 5–20 % slower than single rays (the shared set-up does not pay), 4 were level, 6 and more
/// faster.
pub const PACKET_MIN: usize = 4;
/// Traversal stack entries (as for single rays: at most 7 pushes per level).
const STACK: usize = 512;
/// Spheres each side of the start sphere tested before the traversal.
const NEAR_WINDOW: usize = 8;

/// Per-ray box-test data of a packet: reciprocal direction and near-plane rows.
#[derive(Clone, Copy, Debug, Default)]
struct PacketRay {
    inv: [f32; 3],
    near: [usize; 3],
}

fn packet_ray(d: V3) -> PacketRay {
    let nz = |x: f32| {
        if x.abs() < 1e-30 {
            if x.is_sign_negative() {
                -1e30
            } else {
                1e30
            }
        } else {
            1.0 / x
        }
    };
    let inv = [nz(d.x), nz(d.y), nz(d.z)];
    let row = |k: usize| if inv[k] >= 0.0 { 2 * k } else { 2 * k + 1 };
    PacketRay {
        inv,
        near: [row(0), row(1), row(2)],
    }
}

/// One pending child on a packet's traversal stack: node or leaf, the rays that hit its box,
/// and the key that orders the visit (smallest first: a squared distance from a shared origin,
/// or the nearest entry distance of the rays).
#[derive(Clone, Copy)]
pub(crate) struct Entry {
    pub(crate) child: u32,
    pub(crate) count: u32,
    pub(crate) rays: u32,
    pub(crate) key: f32,
}

/// Pushes the children of `node` that some ray hits (`kid[i]`: the rays hitting child `i`)
/// onto `stack` above `sp`, ordered so the smallest `key` is on top.
#[inline(always)]
pub(crate) fn push_children(
    stack: &mut [MaybeUninit<Entry>],
    sp: &mut usize,
    node: &WideNode,
    kid: &[u32; WIDTH],
    key: &[f32; WIDTH],
) {
    let base = *sp;
    for i in 0..WIDTH {
        if kid[i] == 0 {
            continue;
        }
        let e = Entry {
            child: node.child[i],
            count: node.count[i],
            rays: kid[i],
            key: key[i],
        };
        let mut j = *sp;
        // SAFETY: slots in base..sp were written in this loop.
        while j > base && unsafe { stack[j - 1].assume_init() }.key < e.key {
            stack[j] = stack[j - 1];
            j -= 1;
        }
        stack[j] = MaybeUninit::new(e);
        *sp += 1;
    }
}

/// Origin-relative child boxes of a node (rows as in [`WideNode::b`]) and each child's
/// squared distance from the origin (the visiting order; the same for every ray).
#[inline(always)]
fn rel_scalar(n: &WideNode, o: V3, rel: &mut [[f32; WIDTH]; 6], d2: &mut [f32; WIDTH]) {
    let oa = [o.x, o.y, o.z];
    for i in 0..WIDTH {
        let mut s = 0.0;
        for k in 0..3 {
            let lo = n.b[2 * k][i] - oa[k];
            let hi = n.b[2 * k + 1][i] - oa[k];
            rel[2 * k][i] = lo;
            rel[2 * k + 1][i] = hi;
            let g = lo.max(-hi).max(0.0);
            s += g * g;
        }
        d2[i] = s;
    }
}

/// Children (bits) whose origin-relative boxes `rel` the ray `r` crosses within `(0, tmax]`.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // lane i of six rows
fn hits_scalar(rel: &[[f32; WIDTH]; 6], r: &PacketRay, tmax: f32) -> u32 {
    let mut mask = 0;
    for i in 0..WIDTH {
        let mut t0 = 0.0f32;
        let mut t1 = tmax;
        for k in 0..3 {
            let a = rel[r.near[k]][i] * r.inv[k];
            let b = rel[r.near[k] ^ 1][i] * r.inv[k];
            t0 = t0.max(a);
            t1 = t1.min(b);
        }
        mask |= u32::from(t0 <= t1) << i;
    }
    mask
}

/// [`hits_scalar`] for every live ray, gathered per child (bit `k` of `kid[i]`: ray `k`
/// hits child `i`).
#[inline(always)]
fn kids_scalar(
    rel: &[[f32; WIDTH]; 6],
    rays: &[PacketRay; PACKET],
    mut live: u32,
    tmax: f32,
    kid: &mut [u32; WIDTH],
) {
    while live != 0 {
        let k = live.trailing_zeros() as usize;
        live &= live - 1;
        let mut h = hits_scalar(rel, &rays[k], tmax);
        while h != 0 {
            let i = h.trailing_zeros() as usize;
            h &= h - 1;
            kid[i] |= 1 << k;
        }
    }
}

/// The rays (bits of `live`) for which `blocked(k)` holds.
#[inline(always)]
fn leaf_scalar(mut live: u32, mut blocked: impl FnMut(usize) -> bool) -> u32 {
    let mut out = 0;
    while live != 0 {
        let k = live.trailing_zeros() as usize;
        live &= live - 1;
        if blocked(k) {
            out |= 1 << k;
        }
    }
    out
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::*;
    use std::arch::x86_64::*;

    /// [`rel_scalar`] with AVX2; only for code compiled with AVX2 + FMA.
    #[inline(always)]
    pub unsafe fn rel(n: &WideNode, o: V3, rel: &mut [[f32; WIDTH]; 6], d2: &mut [f32; WIDTH]) {
        let b = n.b.as_ptr() as *const f32;
        let out = rel.as_mut_ptr() as *mut f32;
        let zero = _mm256_setzero_ps();
        let mut s = zero;
        for (k, oc) in [o.x, o.y, o.z].into_iter().enumerate() {
            let ov = _mm256_set1_ps(oc);
            let lo = _mm256_sub_ps(_mm256_load_ps(b.add(2 * k * WIDTH)), ov);
            let hi = _mm256_sub_ps(_mm256_load_ps(b.add((2 * k + 1) * WIDTH)), ov);
            _mm256_storeu_ps(out.add(2 * k * WIDTH), lo);
            _mm256_storeu_ps(out.add((2 * k + 1) * WIDTH), hi);
            let g = _mm256_max_ps(_mm256_max_ps(lo, _mm256_sub_ps(zero, hi)), zero);
            s = _mm256_fmadd_ps(g, g, s);
        }
        _mm256_storeu_ps(d2.as_mut_ptr(), s);
    }

    /// [`hits_scalar`] for every live ray with AVX2, gathered per child: lane `i` of the
    /// result holds the rays (bits) that hit child `i`. Only for code compiled with AVX2 + FMA.
    #[inline(always)]
    pub unsafe fn kids(
        rel: &[[f32; WIDTH]; 6],
        rays: &[PacketRay; PACKET],
        mut live: u32,
        tmax: f32,
        kid: &mut [u32; WIDTH],
    ) {
        let p = rel.as_ptr() as *const f32;
        let rows: [__m256; 6] = std::array::from_fn(|j| _mm256_loadu_ps(p.add(j * WIDTH)));
        let tm = _mm256_set1_ps(tmax);
        let mut acc = _mm256_setzero_si256();
        while live != 0 {
            let k = live.trailing_zeros() as usize;
            live &= live - 1;
            let r = &rays[k];
            let mut t0 = _mm256_setzero_ps();
            let mut t1 = tm;
            for a in 0..3 {
                let inv = _mm256_set1_ps(r.inv[a]);
                t0 = _mm256_max_ps(t0, _mm256_mul_ps(rows[r.near[a]], inv));
                t1 = _mm256_min_ps(t1, _mm256_mul_ps(rows[r.near[a] ^ 1], inv));
            }
            let hit = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LE_OQ>(t0, t1));
            acc = _mm256_or_si256(acc, _mm256_and_si256(hit, _mm256_set1_epi32(1 << k)));
        }
        _mm256_storeu_si256(kid.as_mut_ptr() as *mut __m256i, acc);
    }

    /// Rays (bits of `live`) blocked by a sphere among `first..first + count` (at most
    /// eight) within `(0, tmax)`: the spheres are loaded once for the packet, then each ray
    /// runs the single-ray any-hit kernel ([`crate::simd::any_lanes_avx2`]). Only for code compiled with AVX2 + FMA.
    #[inline(always)]
    pub unsafe fn leaf(
        s: &crate::simd::SphereLanes,
        o: V3,
        dirs: &[V3],
        mut live: u32,
        first: usize,
        count: usize,
        tmax: f32,
    ) -> u32 {
        // A plain function, not a closure: closures do not inherit AVX2.
        #[inline(always)]
        unsafe fn ld(v: &[f32], first: usize) -> __m256 {
            _mm256_loadu_ps(v.as_ptr().add(first))
        }
        let (cx, cy, cz) = (ld(&s.x, first), ld(&s.y, first), ld(&s.z, first));
        let rad = ld(&s.r, first);
        let lanes = (1u32 << count) - 1;
        let mut blocked = 0;
        while live != 0 {
            let k = live.trailing_zeros() as usize;
            live &= live - 1;
            let ok = crate::simd::any_lanes_avx2([cx, cy, cz, rad], o, dirs[k], 0.0, tmax);
            if _mm256_movemask_ps(ok) as u32 & lanes != 0 {
                blocked |= 1 << k;
            }
        }
        blocked
    }
}

impl Spheres {
    /// Occluded rays (bit `k` for `dirs[k]`) among up to [`PACKET`] unit rays from the
    /// common origin `o` within `(0, tmax)`, leaving sphere `near` (or [`NO_ELEMENT`]).
    #[inline(always)]
    fn occluded_packet_impl<const AVX: bool>(
        &self,
        o: V3,
        dirs: &[V3],
        tmax: f32,
        near: u32,
    ) -> u32 {
        let m = dirs.len().min(PACKET);
        let all = (1u32 << m) - 1;
        let mut blocked = 0u32;
        if near != NO_ELEMENT {
            let n = self.data.len();
            let lo = (near as usize).saturating_sub(NEAR_WINDOW);
            for start in [lo, lo + WIDTH] {
                let count = WIDTH.min(n.saturating_sub(start));
                if count == 0 {
                    continue;
                }
                blocked |= self.leaf_block::<AVX>(o, dirs, all & !blocked, start, count, tmax);
            }
            if blocked == all {
                return all;
            }
        }
        if self.bvh.nodes.is_empty() {
            return blocked;
        }
        let mut rays = [PacketRay::default(); PACKET];
        for (r, &d) in rays.iter_mut().zip(&dirs[..m]) {
            *r = packet_ray(d);
        }
        let mut stack = [const { MaybeUninit::<Entry>::uninit() }; STACK];
        let mut sp = 0usize;
        let mut cur = Entry {
            child: 0,
            count: 0,
            rays: all & !blocked,
            key: 0.0,
        };
        let mut rel = [[0.0f32; WIDTH]; 6];
        let mut d2 = [0.0f32; WIDTH];
        loop {
            let live = cur.rays & !blocked;
            if live != 0 {
                if cur.count > 0 {
                    let (f, c) = (cur.child as usize, cur.count as usize);
                    blocked |= self.leaf_block::<AVX>(o, dirs, live, f, c, tmax);
                    if blocked == all {
                        return all;
                    }
                } else {
                    let node = &self.bvh.nodes[cur.child as usize];
                    #[cfg(target_arch = "x86_64")]
                    if AVX {
                        // SAFETY: `AVX` is only set from code compiled with AVX2 + FMA.
                        unsafe { avx::rel(node, o, &mut rel, &mut d2) };
                    } else {
                        rel_scalar(node, o, &mut rel, &mut d2);
                    }
                    #[cfg(not(target_arch = "x86_64"))]
                    rel_scalar(node, o, &mut rel, &mut d2);
                    let mut kid = [0u32; WIDTH];
                    #[cfg(target_arch = "x86_64")]
                    if AVX {
                        // SAFETY: as above.
                        unsafe { avx::kids(&rel, &rays, live, tmax, &mut kid) };
                    } else {
                        kids_scalar(&rel, &rays, live, tmax, &mut kid);
                    }
                    #[cfg(not(target_arch = "x86_64"))]
                    kids_scalar(&rel, &rays, live, tmax, &mut kid);
                    push_children(&mut stack, &mut sp, node, &kid, &d2);
                }
            }
            if sp == 0 {
                return blocked;
            }
            sp -= 1;
            // SAFETY: slots below the old `sp` were written before.
            cur = unsafe { stack[sp].assume_init() };
        }
    }

    /// The rays (bits of `live`) from `o` along `dirs` that a sphere among
    /// `first..first + count` (at most eight) blocks within `(0, tmax)`.
    #[inline(always)]
    fn leaf_block<const AVX: bool>(
        &self,
        o: V3,
        dirs: &[V3],
        live: u32,
        first: usize,
        count: usize,
        tmax: f32,
    ) -> u32 {
        #[cfg(target_arch = "x86_64")]
        if AVX {
            // SAFETY: `AVX` is only set from code compiled with AVX2 + FMA; the lanes are
            // padded by eight past the last sphere.
            return unsafe { avx::leaf(&self.data, o, dirs, live, first, count, tmax) };
        }
        leaf_scalar(live, |k| {
            simd::spheres_nearest_scalar(&self.data, o, dirs[k], first, count, 0.0, tmax).is_some()
        })
    }

    avx2_dispatch!(
        /// Occluded rays among up to [`PACKET`] unit rays sharing origin `o`, within
        /// `(0, tmax)`, leaving sphere `near` (or [`NO_ELEMENT`]): bit `k` for `dirs[k]`.
        pub fn occluded_packet / occluded_packet_avx2 / occluded_packet_impl
        (&self, o: V3, dirs: &[V3], tmax: f32, near: u32) -> u32);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vec3::v3;

    /// Packets (scalar and dispatched) block exactly the rays the single-ray test blocks,
    /// from random surface points with and without the neighbour window.
    #[test]
    fn packets_agree_with_single_rays() {
        let mut s = 11u64;
        let mut rnd = || {
            s = crate::sample::mix64(s.wrapping_add(0x9e37_79b9_7f4a_7c15));
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let data: Vec<[f32; 4]> = (0..4000)
            .map(|_| [rnd() * 30.0, rnd() * 30.0, rnd() * 30.0, 0.3 + 0.5 * rnd()])
            .collect();
        let sph = Spheres::from_data(data, None);
        let (mut blocked, mut open) = (0, 0);
        for _ in 0..1500 {
            // A point just outside a random sphere, and a packet of random directions.
            let e = (rnd() * sph.data.len() as f32) as usize % sph.data.len();
            let (c, r) = sph.data.get(e);
            let nrm = v3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
            let o = c + nrm * (r * 1.001);
            let m = 1 + (rnd() * PACKET as f32) as usize % PACKET;
            let dirs: Vec<V3> = (0..m)
                .map(|_| {
                    let d = v3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
                    if d.dot(nrm) < 0.0 {
                        -d
                    } else {
                        d
                    }
                })
                .collect();
            let tmax = 1.0 + rnd() * 20.0;
            for near in [e as u32, NO_ELEMENT] {
                let want = dirs.iter().enumerate().fold(0u32, |acc, (k, &d)| {
                    let ray = crate::geom::LocalRay { o, d };
                    acc | (u32::from(sph.occluded(&ray, 0.0, tmax, NO_ELEMENT)) << k)
                });
                assert_eq!(
                    sph.occluded_packet_impl::<false>(o, &dirs, tmax, near),
                    want
                );
                assert_eq!(sph.occluded_packet(o, &dirs, tmax, near), want);
                blocked += want.count_ones();
                open += m as u32 - want.count_ones();
            }
        }
        assert!(blocked > 1000 && open > 1000, "{blocked} {open}");
    }
}
