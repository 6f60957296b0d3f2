//! Points on the solvent-accessible surface `∂F` (the exposed part of the enlarged spheres)
//! for the SES field: Shrake–Rupley test points, plus points on the creases where two
//! spheres meet.
//!
//! Test points alone leave the creases unsampled: the nearest test point to a crease lies up
//! to a spacing away from it on either sphere, and a grid point whose nearest point of `∂F` is
//! on the crease (the re-entrant part of the SES) would see a distance too large by a fraction
//! of that spacing, a first-order error that fills the grooves between atoms. So every exposed
//! test point within a spacing of another sphere is also projected onto the circle where the
//! two spheres meet, and that point is kept when no third sphere contains it: the creases are
//! then sampled as densely as the spheres, and the error is second order, as for Mol*'s probe
//! positions on those circles.

use rayon::prelude::*;

use super::density::floor;
use crate::sasa::golden_spiral;
use crate::sasa::occlusion::{Cells, Occluders, Points};
use crate::simd::BLOCK;

/// A point of `∂F` and the atoms whose grid points it gives an id: `atom`, or `other` for the
/// grid points past the plane where `atom`'s and `other`'s spheres meet (normal to `axis`;
/// `axis` is zero and `other == atom` for a test point far from every other sphere).
#[derive(Clone, Copy)]
pub(super) struct Sample {
    pub p: [f32; 3],
    pub atom: u32,
    pub other: u32,
    /// Unit vector from `atom`'s centre to `other`'s.
    pub axis: [f32; 3],
    /// Signed distance along `axis` from `p` to the plane dividing the two atoms' grid points
    /// (0 at a crease point, which lies on it).
    pub plane: f32,
}

/// Atoms per parallel task.
const CHUNK: usize = 64;

/// The points of `∂F` for spheres `(centres[i], radii[i])`: per sphere a golden spiral of
/// about one point per `spacing² · √3 / 2` of area (a hexagonal lattice's cell), the exposed
/// ones kept, and their crease projections; in an order that does not depend on the thread
/// count.
pub(super) fn surface_points(centres: &[[f32; 3]], radii: &[f32], spacing: f32) -> Vec<Sample> {
    let cells = Cells::new(centres, radii);
    let cell_area = spacing * spacing * 3f32.sqrt() / 2.0;
    // One point set per distinct radius (a structure has a handful of elements).
    let mut sets: Vec<(f32, Points)> = Vec::new();
    let set_of: Vec<u32> = cells
        .order
        .iter()
        .map(|&a| {
            let r = radii[a as usize];
            let k = sets.iter().position(|(q, _)| *q == r).unwrap_or_else(|| {
                let n = (4.0 * std::f32::consts::PI * r * r / cell_area).ceil() as usize;
                let u = in_patches(golden_spiral(n.max(12)), PATCH_ROWS * spacing / r);
                sets.push((r, Points::new(&u)));
                sets.len() - 1
            });
            k as u32
        })
        .collect();
    // Crease points from test points up to 1.5 spacings away: from one only, the creases
    // bordering small patches (narrower than a spacing) went unsampled, and the grooves
    // they bound filled in.
    let near = 1.5 * spacing;
    let n = cells.order.len();
    let chunks: Vec<Vec<Sample>> = (0..n)
        .into_par_iter()
        .step_by(CHUNK)
        .map_init(
            || (Occluders::default(), CreaseScratch::default()),
            |(occ, scratch), first| {
                let mut out = Vec::new();
                for a in first..(first + CHUNK).min(n) {
                    let pts = &sets[set_of[a] as usize].1;
                    let (c, r) = cells.sphere(a);
                    let atom = cells.order[a];
                    scratch.circles.clear();
                    scratch.seen.clear();
                    crate::simd::dispatch(|| {
                        cells.exposed(a, pts, occ, |occ, k| {
                            let u = pts.point(k);
                            let nearest = crease_points(occ, r, u, near, scratch, |q, j, axis| {
                                out.push(Sample {
                                    p: std::array::from_fn(|i| c[i] + q[i]),
                                    atom,
                                    other: cells.order[occ.get(j).2 as usize],
                                    axis,
                                    plane: 0.0,
                                });
                            });
                            // Near a crease, the grid points past the two spheres' common
                            // plane take the other atom, as from the crease points.
                            let (other, axis, plane) = match nearest {
                                Some(j) => {
                                    let circle = &scratch.circles[j];
                                    let ax = circle.axis;
                                    let along = r * dot(u, ax);
                                    let id = cells.order[occ.get(j).2 as usize];
                                    (id, ax, circle.h - along)
                                }
                                None => (atom, [0.0; 3], 0.0),
                            };
                            out.push(Sample {
                                p: std::array::from_fn(|i| c[i] + r * u[i]),
                                atom,
                                other,
                                axis,
                                plane,
                            });
                        })
                    });
                }
                out
            },
        )
        .collect();
    chunks.into_iter().flatten().collect()
}

/// [`CreaseScratch::cover`] of a circle none of whose projections was covered yet.
const NO_COVER: u32 = u32::MAX;

/// Rows of test points per band of [`in_patches`].
const PATCH_ROWS: f32 = 3.0;

/// Unit points `u` (a golden spiral, ordered by height) reordered in bands of height `band`
/// along z, each band by longitude: eight consecutive points then form a compact patch rather
/// than a ring around the sphere, so the exposure test (eight points against one occluder at a
/// time, stopping once all are covered) usually stops at the first few occluders, and
/// consecutive exposed points project onto the same crease cells (predictable look-ups).
fn in_patches(u: Vec<[f32; 3]>, band: f32) -> Vec<[f32; 3]> {
    let band = band.max(1e-3);
    let mut keyed: Vec<(i32, f32, [f32; 3])> = u
        .into_iter()
        .map(|p| (((1.0 - p[2]) / band) as i32, p[1].atan2(p[0]), p))
        .collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    keyed.into_iter().map(|k| k.2).collect()
}

/// Dot product.
#[inline(always)]
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The crease points for exposed unit point `u` of a sphere of radius `r` with occluders
/// `occ`, offsets from the sphere's centre, passed to `out` with the other sphere's occluder
/// slot. When the sphere `j` nearest to `r · u` has its surface within `near`: the point of
/// the circle where the two spheres meet nearest to it, if no third sphere contains it; else,
/// once per pair (`seen`), the exposed points where `j` and a sphere `o` containing it
/// meet the sphere (the corners of `∂F`, where three spheres meet).
fn crease_points(
    occ: &Occluders,
    r: f32,
    u: [f32; 3],
    near: f32,
    scratch: &mut CreaseScratch,
    mut out: impl FnMut([f32; 3], usize, [f32; 3]),
) -> Option<usize> {
    // `t - u·w` is `(|p - c_o|² - R_o²) / 2r`: below `bound_o = near (2 R_o + near) / 2r`
    // exactly when sphere o's surface lies within `near` of the point.
    if scratch.circles.is_empty() {
        scratch.bounds.clear();
        scratch.circles.extend((0..occ.len()).map(|o| {
            let (w, t, _) = occ.get(o);
            let d2 = dot(w, w);
            let ro = (r * r + d2 - 2.0 * r * t).max(0.0).sqrt();
            let d = d2.sqrt();
            let h = r * t / d;
            Circle {
                bound: near * (2.0 * ro + near) / (2.0 * r),
                axis: w.map(|v| v / d),
                h,
                rho: (r * r - h * h).max(0.0).sqrt(),
            }
        }));
        // A circle of radius 0 (spheres that only touch, or nest) has no crease points.
        let bounds = scratch.circles.iter().map(|c| {
            if c.rho > 0.0 {
                c.bound
            } else {
                f32::NEG_INFINITY
            }
        });
        scratch.bounds.extend(bounds);
        scratch.bounds.resize(occ.len() + BLOCK, f32::NEG_INFINITY);
        let [ax, ay, az, h, rho] = &mut scratch.columns;
        for col in [&mut *ax, &mut *ay, &mut *az, &mut *h, &mut *rho] {
            col.clear();
        }
        for c in &scratch.circles {
            ax.push(c.axis[0]);
            ay.push(c.axis[1]);
            az.push(c.axis[2]);
            h.push(c.h);
            rho.push(c.rho);
        }
        for col in [ax, ay, az, h, rho] {
            col.resize(occ.len() + BLOCK, 0.0);
        }
        scratch.cover.clear();
        scratch.cover.resize(occ.len(), NO_COVER);
    }
    // First every nearby circle's projection and key (independent of one another, so their
    // square roots and divisions overlap), then the look-ups, whose outcome no branch
    // predictor can guess, in the same order.
    scratch.found.clear();
    let nearest = near_circles(occ, scratch, r, u, near);
    let CreaseScratch {
        circles,
        found,
        seen,
        cover,
        ..
    } = scratch;
    for &(q, key, j) in found.iter() {
        crease_with(
            occ,
            &circles[j as usize],
            r,
            q,
            key,
            j as usize,
            seen,
            cover,
            &mut out,
        );
    }
    nearest
}

/// The occluders `j` whose surfaces lie within `near` of `r · u` and whose circle has a
/// radius, in order: each one's projection and key ([`project`]) appended to `s.found`; and the
/// nearest of them.
#[inline(always)]
fn near_circles(
    occ: &Occluders,
    s: &mut CreaseScratch,
    r: f32,
    u: [f32; 3],
    near: f32,
) -> Option<usize> {
    #[cfg(target_arch = "x86_64")]
    if crate::simd::wide_vectors() {
        // SAFETY: AVX2 was detected.
        return unsafe { near_circles_avx2(occ, s, r, u, near) };
    }
    let mut nearest = None;
    let mut best = f32::INFINITY;
    let CreaseScratch {
        circles,
        bounds,
        found,
        ..
    } = s;
    occ.each_below(u, bounds, |j, m| {
        if let Some((q, key)) = project(&circles[j], r, u, j, near) {
            found.push((q, key, j as u32));
        }
        if m < best {
            (best, nearest) = (m, Some(j));
        }
    });
    nearest
}

/// [`near_circles`] eight occluders at a time: the bound test of
/// [`Occluders::each_below`] and the projections of a block's circles in vector lanes, in the
/// same arithmetic (so the same points and keys as the baseline build); only the hits are
/// then visited one by one.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn near_circles_avx2(
    occ: &Occluders,
    s: &mut CreaseScratch,
    r: f32,
    u: [f32; 3],
    near: f32,
) -> Option<usize> {
    use std::arch::x86_64::*;
    let n = occ.len();
    let [x, y, z, t] = occ.columns();
    let [ax, ay, az, h, rho] = &s.columns;
    let padded = n + BLOCK;
    assert!(x.len() >= padded && y.len() >= padded && z.len() >= padded && t.len() >= padded);
    assert!(s.bounds.len() >= padded && ax.len() >= padded && ay.len() >= padded);
    assert!(az.len() >= padded && h.len() >= padded && rho.len() >= padded);
    let set = _mm256_set1_ps;
    let (ux, uy, uz) = (set(u[0]), set(u[1]), set(u[2]));
    // `project`'s `p = r · u` and cell size.
    let (px, py, pz) = (set(u[0] * r), set(u[1] * r), set(u[2] * r));
    let inv = set(1.0 / (1.5 * near));
    let mut nearest = None;
    let mut best = f32::INFINITY;
    // `floor(v) as i64 + 2048` clamped to 0..=4095, for |v| < 2³¹ (projections lie within
    // the sphere's radius of its centre, a few cells).
    let cell = |v: __m256| {
        let i = _mm256_cvttps_epi32(v);
        let above = _mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_cvtepi32_ps(i), v);
        let f = _mm256_add_epi32(i, _mm256_castps_si256(above));
        let c = _mm256_add_epi32(f, _mm256_set1_epi32(2048));
        _mm256_min_epi32(
            _mm256_max_epi32(c, _mm256_setzero_si256()),
            _mm256_set1_epi32(4095),
        )
    };
    let mut b = 0;
    while b < n {
        let load = |c: &[f32]| _mm256_loadu_ps(c.as_ptr().add(b));
        // SAFETY (the loads): b < n, so b + 8 ≤ every column's length (asserted above).
        let d = _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(ux, load(x)), _mm256_mul_ps(uy, load(y))),
            _mm256_mul_ps(uz, load(z)),
        );
        let m = _mm256_sub_ps(load(t), d);
        let below = _mm256_cmp_ps::<_CMP_LT_OQ>(m, load(&s.bounds));
        let mut hit = _mm256_movemask_ps(below) as u32 & ((1u64 << (n - b).min(BLOCK)) - 1) as u32;
        if hit != 0 {
            let (cx, cy, cz) = (load(ax), load(ay), load(az));
            let along = _mm256_add_ps(
                _mm256_add_ps(_mm256_mul_ps(px, cx), _mm256_mul_ps(py, cy)),
                _mm256_mul_ps(pz, cz),
            );
            let ex = _mm256_sub_ps(px, _mm256_mul_ps(along, cx));
            let ey = _mm256_sub_ps(py, _mm256_mul_ps(along, cy));
            let ez = _mm256_sub_ps(pz, _mm256_mul_ps(along, cz));
            let l = _mm256_sqrt_ps(_mm256_add_ps(
                _mm256_add_ps(_mm256_mul_ps(ex, ex), _mm256_mul_ps(ey, ey)),
                _mm256_mul_ps(ez, ez),
            ));
            let k = _mm256_div_ps(load(rho), l);
            let hh = load(h);
            let q = [(cx, ex), (cy, ey), (cz, ez)]
                .map(|(c, e)| _mm256_add_ps(_mm256_mul_ps(hh, c), _mm256_mul_ps(k, e)));
            let (mut qs, mut ls, mut ms) = ([[0.0f32; BLOCK]; 3], [0.0f32; BLOCK], [0.0f32; BLOCK]);
            let mut cs = [[0u32; BLOCK]; 3];
            for i in 0..3 {
                _mm256_storeu_ps(qs[i].as_mut_ptr(), q[i]);
                let c = cell(_mm256_mul_ps(q[i], inv));
                _mm256_storeu_si256(cs[i].as_mut_ptr().cast(), c);
            }
            _mm256_storeu_ps(ls.as_mut_ptr(), l);
            _mm256_storeu_ps(ms.as_mut_ptr(), m);
            while hit != 0 {
                let lane = hit.trailing_zeros() as usize;
                hit &= hit - 1;
                let j = b + lane;
                // As `project`: none when the point lies on the axis.
                if ls[lane] > 0.0 || ls[lane].is_nan() {
                    let key = (j as u64) << 36
                        | (cs[0][lane] as u64) << 24
                        | (cs[1][lane] as u64) << 12
                        | cs[2][lane] as u64;
                    let q = [qs[0][lane], qs[1][lane], qs[2][lane]];
                    s.found.push((q, key, j as u32));
                }
                if ms[lane] < best {
                    (best, nearest) = (ms[lane], Some(j));
                }
            }
        }
        b += BLOCK;
    }
    nearest
}

/// The circle where a sphere meets occluder `o`, in the sphere's frame: its plane `h` from
/// the centre along the unit `axis` towards the occluder, its radius `rho` (0: none), and the
/// bound of `t - u·w` within which a test point lies `near` the occluder's surface.
struct Circle {
    bound: f32,
    axis: [f32; 3],
    h: f32,
    rho: f32,
}

/// Per-atom state of [`crease_points`]: each occluder's circle, and the keys of the crease
/// cells and corners already sampled.
#[derive(Default)]
struct CreaseScratch {
    circles: Vec<Circle>,
    /// Each circle's `bound`, or -∞ for a circle of radius 0, padded by a block of -∞.
    bounds: Vec<f32>,
    /// The circles' `axis` components, `h` and `rho` in columns (padded like `bounds`).
    columns: [Vec<f32>; 5],
    /// Per circle, the occluder slot that last covered one of its projections (or
    /// [`NO_COVER`]): tried first, as consecutive test points are neighbours.
    cover: Vec<u32>,
    /// The current test point's projections: point, key, occluder slot.
    found: Vec<([f32; 3], u64, u32)>,
    seen: KeySet,
}

/// A set of `u64` keys, emptied in O(1) (open addressing; a slot counts only when stamped with
/// the current generation).
#[derive(Default)]
struct KeySet {
    slots: Vec<(u64, u32)>,
    generation: u32,
    len: usize,
}

impl KeySet {
    /// Empties the set.
    fn clear(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.slots.iter_mut().for_each(|s| s.1 = 0);
            self.generation = 1;
        }
        self.len = 0;
    }

    /// Adds `key`; false when it was already there.
    fn insert(&mut self, key: u64) -> bool {
        if 2 * (self.len + 1) > self.slots.len() {
            let old = std::mem::take(&mut self.slots);
            let live: Vec<u64> = old
                .iter()
                .filter(|s| s.1 == self.generation)
                .map(|s| s.0)
                .collect();
            self.slots = vec![(0, 0); (2 * old.len()).max(256)];
            self.generation = 1;
            self.len = 0;
            for k in live {
                self.insert(k);
            }
        }
        let mask = self.slots.len() - 1;
        let mut i = (key.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 40) as usize & mask;
        loop {
            let slot = &mut self.slots[i];
            if slot.1 != self.generation {
                *slot = (key, self.generation);
                self.len += 1;
                return true;
            }
            if slot.0 == key {
                return false;
            }
            i = (i + 1) & mask;
        }
    }
}

/// The point of circle `c` (the sphere's with occluder slot `j`) nearest to `r · u`, and its
/// key: the pair and cell of `1.5 · near` it falls in (none when `r · u` lies on the axis).
#[inline(always)]
fn project(c: &Circle, r: f32, u: [f32; 3], j: usize, near: f32) -> Option<([f32; 3], u64)> {
    let (axis, h) = (c.axis, c.h);
    let p = u.map(|v| v * r);
    let along = dot(p, axis);
    let perp = [
        p[0] - along * axis[0],
        p[1] - along * axis[1],
        p[2] - along * axis[2],
    ];
    let l = dot(perp, perp).sqrt();
    if l <= 0.0 {
        return None;
    }
    let k = c.rho / l;
    let q: [f32; 3] = std::array::from_fn(|i| h * axis[i] + k * perp[i]);
    // One crease point per pair and cell of `1.5 · near` (test points near one another
    // project to nearly the same point, and a crease point serves the grid points within the
    // probe radius of it, so a sparser crease sampling than the spheres' costs little).
    let inv = 1.0 / (1.5 * near);
    let cell = q.map(|v| (floor(v * inv) as i64 + 2048).clamp(0, 4095) as u64);
    Some((
        q,
        (j as u64) << 36 | cell[0] << 24 | cell[1] << 12 | cell[2],
    ))
}

/// [`crease_points`] for the sphere of occluder slot `j`, from the projection `q` of the test
/// point onto its circle `c` and the projection's `key` ([`project`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn crease_with(
    occ: &Occluders,
    c: &Circle,
    r: f32,
    q: [f32; 3],
    key: u64,
    j: usize,
    seen: &mut KeySet,
    cover: &mut [u32],
    out: &mut impl FnMut([f32; 3], usize, [f32; 3]),
) {
    if !seen.insert(key) {
        return;
    }
    let (w, t, _) = occ.get(j);
    let d2 = dot(w, w);
    let axis = c.axis;
    let covering = |q: [f32; 3], skip: [usize; 2]| occ.first_cover(q.map(|v| v / r), skip);
    // Any covering sphere rules `q` out; the one that covered this circle's last covered
    // projection usually covers this one too, for one dot product instead of a scan.
    let last = cover[j] as usize;
    let uq = q.map(|v| v / r);
    let o = if last < occ.len() && occ.covers(last, uq[0], uq[1], uq[2]) {
        last
    } else {
        match occ.first_cover(uq, [j, j]) {
            Some(o) => o,
            None => return out(q, j, axis),
        }
    };
    cover[j] = o as u32;
    let key = 1 << 63 | (j as u64) << 31 | o as u64;
    if !seen.insert(key) {
        return;
    }
    // The corners: `x · w_j = r t_j`, `x · w_o = r t_o` and `|x| = r`.
    let (wo, to, _) = occ.get(o);
    let (a, b, c) = (d2, dot(w, wo), dot(wo, wo));
    let det = a * c - b * b;
    let n = [
        w[1] * wo[2] - w[2] * wo[1],
        w[2] * wo[0] - w[0] * wo[2],
        w[0] * wo[1] - w[1] * wo[0],
    ];
    let n2 = dot(n, n);
    if !(det > 1e-6 * a * c && n2 > 0.0) {
        return;
    }
    let (al, be) = (r * (t * c - to * b) / det, r * (to * a - t * b) / det);
    let x0: [f32; 3] = std::array::from_fn(|i| al * w[i] + be * wo[i]);
    let g2 = (r * r - dot(x0, x0)) / n2;
    if g2 < 0.0 {
        return;
    }
    let g = g2.sqrt();
    for sign in [1.0f32, -1.0] {
        let x: [f32; 3] = std::array::from_fn(|i| x0[i] + sign * g * n[i]);
        if covering(x, [j, o]).is_none() {
            out(x, j, axis);
        }
    }
}
