//! The Shrake–Rupley inner loops: each atom's occluders from a cell grid, and how many of the
//! atom's test points they cover.
//!
//! A test point `c + r·u` of an atom (centre `c`, enlarged radius `r`, unit point `u`) lies
//! strictly inside an occluder of centre `c + w` and radius `rj` exactly when
//! `|r·u - w|² < rj²`, i.e. when `u·w > t` with `t = (r² + |w|² - rj²) / 2r`. Each occluder is
//! therefore kept as `(w, t)` and each test is one dot product, done for eight points at once
//! in the AVX2 build. A point's verdict does not depend on the order the occluders are tried
//! in, so the AVX2 and baseline builds count the same points (the same arithmetic per test).

use crate::simd::BLOCK;

/// An occluder as seen from the atom's centre: `[w.x, w.y, w.z, t]` (see the module docs).
pub(super) type Occluder = [f32; 4];

/// Whether unit point `(x, y, z)` of the atom lies inside occluder `o`.
#[inline(always)]
fn covers(o: &Occluder, x: f32, y: f32, z: f32) -> bool {
    x * o[0] + y * o[1] + z * o[2] > o[3]
}

/// The unit test points in columns padded to whole blocks of [`BLOCK`] (padding lanes are
/// never counted).
pub(super) struct Points {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    /// Number of real points.
    n: usize,
}

impl Points {
    /// Columns of the unit points `u`.
    pub fn new(u: &[[f32; 3]]) -> Points {
        let padded = u.len().div_ceil(BLOCK) * BLOCK;
        let col = |c: usize| {
            let mut v: Vec<f32> = u.iter().map(|p| p[c]).collect();
            v.resize(padded, 0.0);
            v
        };
        Points {
            x: col(0),
            y: col(1),
            z: col(2),
            n: u.len(),
        }
    }

    /// Bit mask of the lanes of the block starting at point `b` that hold real points.
    #[inline(always)]
    fn valid(&self, b: usize) -> u32 {
        (1u32 << (self.n - b).min(BLOCK)) - 1
    }
}

/// The atoms (centres, enlarged radii) sorted into cubic cells at least as wide as the
/// largest radius, x fastest, so that the atoms of a row of cells are contiguous.
pub(super) struct Cells {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    r: Vec<f32>,
    /// Each sorted atom's cell (x, y, z).
    cell: Vec<[u32; 3]>,
    /// Input index of each sorted atom.
    pub order: Vec<u32>,
    /// `start[c]..start[c + 1]`: the sorted atoms of cell `c`.
    start: Vec<u32>,
    dims: [usize; 3],
    /// How many cells on each side can hold an occluder.
    reach: usize,
}

impl Cells {
    /// Sorts `pos`/`rad` (finite, radii ≥ 0) into cells.
    pub fn new(pos: &[[f32; 3]], rad: &[f32]) -> Cells {
        let n = pos.len();
        let r_max = rad.iter().copied().fold(0.0f32, f32::max);
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for p in pos {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        // Two spheres intersect below 2·r_max; a little extra width keeps a pair just under
        // that distance from landing three cells apart through rounding.
        let mut size = r_max * 1.001 + 1e-3;
        let dims_for = |size: f32| -> [usize; 3] {
            std::array::from_fn(|k| ((hi[k] - lo[k]) / size) as usize + 1)
        };
        // Sparse structures get coarser cells rather than a huge, mostly empty grid.
        while dims_for(size).iter().map(|&d| d as f64).product::<f64>() > (8 * n + 4096) as f64 {
            size *= 2.0;
        }
        let dims = dims_for(size);
        let reach = (2.0 * r_max / size) as usize + 1;
        let inv = 1.0 / size;
        let cell_of = |p: &[f32; 3]| -> [u32; 3] {
            std::array::from_fn(|k| (((p[k] - lo[k]) * inv) as usize).min(dims[k] - 1) as u32)
        };
        let index = |c: [u32; 3]| c[0] as usize + dims[0] * (c[1] as usize + dims[1] * c[2] as usize);
        let cells: Vec<[u32; 3]> = pos.iter().map(cell_of).collect();
        let mut start = vec![0u32; dims.iter().product::<usize>() + 1];
        for &c in &cells {
            start[index(c) + 1] += 1;
        }
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        let mut at = start.clone();
        let mut order = vec![0u32; n];
        for (a, &c) in cells.iter().enumerate() {
            let slot = &mut at[index(c)];
            order[*slot as usize] = a as u32;
            *slot += 1;
        }
        // Padding after the last atom: whole-block loads past a row's end stay in bounds, and
        // a sphere at infinity of radius 0 is never an occluder.
        let col = |f: &dyn Fn(usize) -> f32, pad: f32| -> Vec<f32> {
            let mut v: Vec<f32> = order.iter().map(|&a| f(a as usize)).collect();
            v.resize(n + BLOCK, pad);
            v
        };
        Cells {
            x: col(&|a| pos[a][0], f32::INFINITY),
            y: col(&|a| pos[a][1], f32::INFINITY),
            z: col(&|a| pos[a][2], f32::INFINITY),
            r: col(&|a| rad[a], 0.0),
            cell: order.iter().map(|&a| cells[a as usize]).collect(),
            order,
            start,
            dims,
            reach,
        }
    }

    /// Exposed area of sorted atom `a`; `occ` is scratch.
    #[inline(always)]
    pub fn area(&self, a: usize, pts: &Points, occ: &mut Vec<Occluder>) -> f32 {
        if pts.n == 0 {
            return 0.0;
        }
        let r = self.r[a];
        occ.clear();
        self.occluders(a, occ);
        #[cfg(target_arch = "x86_64")]
        let buried = if crate::simd::wide_vectors() {
            // SAFETY: AVX2 was detected.
            unsafe { buried_avx2(occ, pts) }
        } else {
            buried_scalar(occ, pts)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let buried = buried_scalar(occ, pts);
        let full = 4.0 * std::f32::consts::PI * r * r;
        full * (pts.n - buried) as f32 / pts.n as f32
    }

    /// Appends sorted atom `a`'s occluders, the other spheres that intersect its own, to `occ`.
    #[inline(always)]
    fn occluders(&self, a: usize, occ: &mut Vec<Occluder>) {
        let [cx, cy, cz] = self.cell[a].map(|v| v as usize);
        let [nx, ny, nz] = self.dims;
        let d = self.reach;
        let (x0, x1) = (cx.saturating_sub(d), (cx + d).min(nx - 1));
        for z in cz.saturating_sub(d)..=(cz + d).min(nz - 1) {
            for y in cy.saturating_sub(d)..=(cy + d).min(ny - 1) {
                let row = (z * ny + y) * nx;
                let (lo, hi) = (self.start[row + x0], self.start[row + x1 + 1]);
                self.scan(a, lo as usize..hi as usize, occ);
            }
        }
    }

    /// Appends the occluders of sorted atom `a` among sorted atoms `range`.
    #[inline(always)]
    fn scan(&self, a: usize, range: std::ops::Range<usize>, occ: &mut Vec<Occluder>) {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::wide_vectors() {
            // SAFETY: AVX2 was detected.
            return unsafe { self.scan_avx2(a, range, occ) };
        }
        let c = [self.x[a], self.y[a], self.z[a]];
        let r = self.r[a];
        let (r2, inv2r) = (r * r, 0.5 / r);
        for j in range {
            let w = [self.x[j] - c[0], self.y[j] - c[1], self.z[j] - c[2]];
            let d2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
            let rj = self.r[j];
            let reach = r + rj;
            if j != a && d2 < reach * reach {
                occ.push([w[0], w[1], w[2], (r2 + d2 - rj * rj) * inv2r]);
            }
        }
    }

    /// [`Cells::scan`] with AVX2, eight candidates at a time in the same arithmetic.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn scan_avx2(&self, a: usize, range: std::ops::Range<usize>, occ: &mut Vec<Occluder>) {
        use std::arch::x86_64::*;
        let n = self.x.len();
        // Loads start below range.end ≤ n - BLOCK (the padding), so every block is in bounds.
        assert!(range.end + BLOCK <= n && self.y.len() == n && self.z.len() == n);
        assert!(self.r.len() == n);
        let c = [self.x[a], self.y[a], self.z[a]];
        let r = self.r[a];
        let (r2, inv2r) = (r * r, 0.5 / r);
        let (vcx, vcy, vcz) = (_mm256_set1_ps(c[0]), _mm256_set1_ps(c[1]), _mm256_set1_ps(c[2]));
        let (vr, vr2, vinv) = (_mm256_set1_ps(r), _mm256_set1_ps(r2), _mm256_set1_ps(inv2r));
        let mut lanes = [[0.0f32; BLOCK]; 4];
        let mut b = range.start;
        while b < range.end {
            // SAFETY: b + 8 ≤ n (asserted above).
            let (wx, wy, wz, rj) = unsafe {
                (
                    _mm256_sub_ps(_mm256_loadu_ps(self.x.as_ptr().add(b)), vcx),
                    _mm256_sub_ps(_mm256_loadu_ps(self.y.as_ptr().add(b)), vcy),
                    _mm256_sub_ps(_mm256_loadu_ps(self.z.as_ptr().add(b)), vcz),
                    _mm256_loadu_ps(self.r.as_ptr().add(b)),
                )
            };
            let d2 = _mm256_add_ps(
                _mm256_add_ps(_mm256_mul_ps(wx, wx), _mm256_mul_ps(wy, wy)),
                _mm256_mul_ps(wz, wz),
            );
            let reach = _mm256_add_ps(vr, rj);
            let near = _mm256_cmp_ps::<_CMP_LT_OQ>(d2, _mm256_mul_ps(reach, reach));
            let mut hit = _mm256_movemask_ps(near) as u32;
            let tail = range.end - b;
            if tail < BLOCK {
                hit &= (1 << tail) - 1;
            }
            if a.wrapping_sub(b) < BLOCK {
                hit &= !(1 << (a - b));
            }
            if hit != 0 {
                let t = _mm256_mul_ps(
                    _mm256_sub_ps(_mm256_add_ps(vr2, d2), _mm256_mul_ps(rj, rj)),
                    vinv,
                );
                // SAFETY: each lane array holds 8 floats.
                unsafe {
                    _mm256_storeu_ps(lanes[0].as_mut_ptr(), wx);
                    _mm256_storeu_ps(lanes[1].as_mut_ptr(), wy);
                    _mm256_storeu_ps(lanes[2].as_mut_ptr(), wz);
                    _mm256_storeu_ps(lanes[3].as_mut_ptr(), t);
                }
                while hit != 0 {
                    let l = hit.trailing_zeros() as usize;
                    occ.push([lanes[0][l], lanes[1][l], lanes[2][l], lanes[3][l]]);
                    hit &= hit - 1;
                }
            }
            b += BLOCK;
        }
    }
}

/// How many of `pts` some occluder covers, one point at a time; each point tries the
/// occluder that covered the previous one first.
fn buried_scalar(occ: &[Occluder], pts: &Points) -> usize {
    let mut last = 0;
    let mut buried = 0;
    for p in 0..pts.n {
        let (x, y, z) = (pts.x[p], pts.y[p], pts.z[p]);
        if occ.get(last).is_some_and(|o| covers(o, x, y, z)) {
            buried += 1;
        } else if let Some(j) = occ.iter().position(|o| covers(o, x, y, z)) {
            last = j;
            buried += 1;
        }
    }
    buried
}

/// [`buried_scalar`] with AVX2: eight points against one occluder at a time, in the same
/// arithmetic. A block stops at the first occluder after which all its points are covered,
/// and the next block starts its round of the occluders there (consecutive blocks are
/// neighbouring latitude bands of the spiral, so they tend to share occluders).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn buried_avx2(occ: &[Occluder], pts: &Points) -> usize {
    use std::arch::x86_64::*;
    let n = occ.len();
    assert!(pts.x.len() >= pts.n.div_ceil(BLOCK) * BLOCK);
    assert!(pts.y.len() == pts.x.len() && pts.z.len() == pts.x.len());
    let mut buried = 0;
    let mut start = 0;
    for b in (0..pts.n).step_by(BLOCK) {
        let valid = pts.valid(b);
        // SAFETY: b + 8 ≤ every column's length (asserted above).
        let (ux, uy, uz) = unsafe {
            (
                _mm256_loadu_ps(pts.x.as_ptr().add(b)),
                _mm256_loadu_ps(pts.y.as_ptr().add(b)),
                _mm256_loadu_ps(pts.z.as_ptr().add(b)),
            )
        };
        let mut acc = _mm256_setzero_ps();
        let mut j = start;
        for _ in 0..n {
            let o = &occ[j];
            let d = _mm256_add_ps(
                _mm256_add_ps(
                    _mm256_mul_ps(ux, _mm256_broadcast_ss(&o[0])),
                    _mm256_mul_ps(uy, _mm256_broadcast_ss(&o[1])),
                ),
                _mm256_mul_ps(uz, _mm256_broadcast_ss(&o[2])),
            );
            acc = _mm256_or_ps(
                acc,
                _mm256_cmp_ps::<_CMP_GT_OQ>(d, _mm256_broadcast_ss(&o[3])),
            );
            if _mm256_movemask_ps(acc) as u32 & valid == valid {
                start = j;
                break;
            }
            j += 1;
            if j == n {
                j = 0;
            }
        }
        buried += (_mm256_movemask_ps(acc) as u32 & valid).count_ones() as usize;
    }
    buried
}
