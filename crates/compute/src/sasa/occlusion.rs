//! The Shrake–Rupley inner loops: each atom's occluders from a cell grid, and how many of the
//! atom's test points they cover.
//!
//! A test point `c + r·u` of an atom (centre `c`, enlarged radius `r`, unit point `u`) lies
//! strictly inside an occluder of centre `c + w` and radius `rj` exactly when
//! `|r·u - w|² < rj²`, i.e. when `u·w > t` with `t = (r² + |w|² - rj²) / 2r`. Each occluder is
//! therefore kept as `(w, t)` and each test is one dot product, done for eight points at once
//! in the AVX2 build. A point's verdict does not depend on the order the occluders are tried
//! in, and both builds find the same occluders and test them in the same arithmetic, so the
//! AVX2 and baseline builds count the same points.

use crate::simd::BLOCK;

/// Slack added to distance bounds that prune cells, far above their rounding error.
const MARGIN: f32 = 1e-3;

/// One atom's occluders in columns, as seen from the atom's centre: offsets `w` to their
/// centres and thresholds `t` (see the module docs). The columns hold `n` occluders and are
/// kept at least [`BLOCK`] longer, so that whole-block stores past the end stay in bounds.
#[derive(Default)]
pub(crate) struct Occluders {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    t: Vec<f32>,
    /// Sorted index of each occluder's atom.
    id: Vec<u32>,
    n: usize,
}

impl Occluders {
    /// Makes room for `extra` more occluders plus a block of slack.
    #[inline(always)]
    fn reserve(&mut self, extra: usize) {
        let want = self.n + extra + BLOCK;
        if self.x.len() < want {
            let len = want.max(2 * self.x.len());
            for c in [&mut self.x, &mut self.y, &mut self.z, &mut self.t] {
                c.resize(len, 0.0);
            }
            self.id.resize(len, 0);
        }
    }

    /// Number of occluders.
    #[inline]
    pub fn len(&self) -> usize {
        self.n
    }

    /// Occluder `o`: the offset `w` of its centre, its threshold `t` (see the module docs)
    /// and its sorted atom index.
    #[inline]
    pub fn get(&self, o: usize) -> ([f32; 3], f32, u32) {
        ([self.x[o], self.y[o], self.z[o]], self.t[o], self.id[o])
    }

    /// The first occluder (in order) other than slots `skip` that covers unit point `u`.
    #[inline(always)]
    pub fn first_cover(&self, u: [f32; 3], skip: [usize; 2]) -> Option<usize> {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::wide_vectors() {
            // SAFETY: AVX2 was detected.
            return unsafe { self.first_cover_avx2(u, skip) };
        }
        (0..self.n).find(|&o| !skip.contains(&o) && self.covers(o, u[0], u[1], u[2]))
    }

    /// [`Occluders::first_cover`] eight occluders at a time, in the same arithmetic.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn first_cover_avx2(&self, u: [f32; 3], skip: [usize; 2]) -> Option<usize> {
        use std::arch::x86_64::*;
        // The columns hold at least BLOCK slots past the last occluder (`reserve`).
        let n = self.n;
        assert!(self.x.len() >= n + BLOCK && self.y.len() == self.x.len());
        assert!(self.z.len() == self.x.len() && self.t.len() == self.x.len());
        let (ux, uy, uz) = (
            _mm256_set1_ps(u[0]),
            _mm256_set1_ps(u[1]),
            _mm256_set1_ps(u[2]),
        );
        let mut b = 0;
        while b < n {
            // SAFETY: b < n, so b + 8 ≤ every column's length (asserted above).
            let hit = unsafe {
                let d = _mm256_add_ps(
                    _mm256_add_ps(
                        _mm256_mul_ps(ux, _mm256_loadu_ps(self.x.as_ptr().add(b))),
                        _mm256_mul_ps(uy, _mm256_loadu_ps(self.y.as_ptr().add(b))),
                    ),
                    _mm256_mul_ps(uz, _mm256_loadu_ps(self.z.as_ptr().add(b))),
                );
                let t = _mm256_loadu_ps(self.t.as_ptr().add(b));
                _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(d, t)) as u32
            };
            let mut hit = hit & ((1u64 << (n - b).min(BLOCK)) - 1) as u32;
            for s in skip {
                if s.wrapping_sub(b) < BLOCK {
                    hit &= !(1 << (s - b));
                }
            }
            if hit != 0 {
                return Some(b + hit.trailing_zeros() as usize);
            }
            b += BLOCK;
        }
        None
    }

    /// Calls `f(o, m)` in order for each occluder `o` with `m = t_o - u·w_o` below
    /// `bound[o]` (`bound` holds at least [`Occluders::len`] + [`BLOCK`] values). Scalar:
    /// the AVX2 build does this test inside `sampling`'s vectorised circle pass.
    #[inline(always)]
    pub fn each_below(&self, u: [f32; 3], bound: &[f32], mut f: impl FnMut(usize, f32)) {
        assert!(bound.len() >= self.n + BLOCK);
        for (o, &below) in bound[..self.n].iter().enumerate() {
            let m = self.t[o] - (u[0] * self.x[o] + u[1] * self.y[o] + u[2] * self.z[o]);
            if m < below {
                f(o, m);
            }
        }
    }

    /// The columns `x`, `y`, `z` (the offsets `w`) and `t`, each at least [`BLOCK`] longer
    /// than [`Occluders::len`].
    #[inline(always)]
    pub fn columns(&self) -> [&[f32]; 4] {
        [&self.x, &self.y, &self.z, &self.t]
    }

    /// Whether unit point `(x, y, z)` of the atom lies inside occluder `o`.
    #[inline(always)]
    pub fn covers(&self, o: usize, x: f32, y: f32, z: f32) -> bool {
        x * self.x[o] + y * self.y[o] + z * self.z[o] > self.t[o]
    }
}

/// For each 8-bit mask, the lanes of its set bits in order (then zeros): a permutation that
/// packs a block's selected lanes to the front.
#[cfg(target_arch = "x86_64")]
static COMPRESS: [[u32; BLOCK]; 256] = {
    let mut t = [[0u32; BLOCK]; 256];
    let mut m = 0;
    while m < 256 {
        let (mut lane, mut k) = (0, 0);
        while lane < BLOCK {
            if m & (1 << lane) != 0 {
                t[m][k] = lane as u32;
                k += 1;
            }
            lane += 1;
        }
        m += 1;
    }
    t
};

/// The unit test points in columns padded to whole blocks of [`BLOCK`] (padding lanes are
/// never counted).
pub(crate) struct Points {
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

    /// Unit point `k`.
    #[inline]
    pub fn point(&self, k: usize) -> [f32; 3] {
        [self.x[k], self.y[k], self.z[k]]
    }

    /// Bit mask of the lanes of the block starting at point `b` that hold real points.
    #[inline(always)]
    fn valid(&self, b: usize) -> u32 {
        (1u32 << (self.n - b).min(BLOCK)) - 1
    }
}

/// The atoms (centres, enlarged radii) sorted into cubic cells at least as wide as the
/// largest radius, x fastest, so that the atoms of a row of cells are contiguous.
pub(crate) struct Cells {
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
    /// Lower corner of cell (0, 0, 0) and the cells' edge length.
    lo: [f32; 3],
    size: f32,
    /// Largest radius.
    r_max: f32,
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
        let index =
            |c: [u32; 3]| c[0] as usize + dims[0] * (c[1] as usize + dims[1] * c[2] as usize);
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
            lo,
            size,
            r_max,
            reach,
        }
    }

    /// Exposed area of sorted atom `a`; `occ` is scratch.
    #[inline(always)]
    pub fn area(&self, a: usize, pts: &Points, occ: &mut Occluders) -> f32 {
        if pts.n == 0 {
            return 0.0;
        }
        let r = self.r[a];
        occ.n = 0;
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

    /// Centre and enlarged radius of sorted atom `a`.
    #[inline]
    pub fn sphere(&self, a: usize) -> ([f32; 3], f32) {
        ([self.x[a], self.y[a], self.z[a]], self.r[a])
    }

    /// Calls `f(occ, k)` for each point `k` of `pts` on sorted atom `a`'s sphere that no other
    /// sphere covers (the exposed test points, in order), `occ` holding the atom's occluders.
    #[inline(always)]
    pub fn exposed(
        &self,
        a: usize,
        pts: &Points,
        occ: &mut Occluders,
        f: impl FnMut(&Occluders, usize),
    ) {
        if pts.n == 0 {
            return;
        }
        occ.n = 0;
        self.occluders(a, occ);
        #[cfg(target_arch = "x86_64")]
        if crate::simd::wide_vectors() {
            // SAFETY: AVX2 was detected.
            return unsafe { exposed_avx2(occ, pts, f) };
        }
        exposed_scalar(occ, pts, f)
    }

    /// Appends sorted atom `a`'s occluders, the other spheres that intersect its own, to `occ`.
    /// Rows of cells, and cells at a row's ends, farther than `r + r_max` are skipped.
    #[inline(always)]
    fn occluders(&self, a: usize, occ: &mut Occluders) {
        let c = [self.x[a], self.y[a], self.z[a]];
        let [cx, cy, cz] = self.cell[a].map(|v| v as usize);
        let [nx, ny, nz] = self.dims;
        let d = self.reach;
        let far = self.r[a] + self.r_max + MARGIN;
        let far2 = far * far;
        // Distance along axis k from the atom to cell `i`'s slab (0 inside it).
        let gap = |k: usize, i: usize| -> f32 {
            let lo = self.lo[k] + i as f32 * self.size;
            (lo - c[k]).max(c[k] - (lo + self.size)).max(0.0)
        };
        let inv = 1.0 / self.size;
        let (x0, x1) = (cx.saturating_sub(d), (cx + d).min(nx - 1));
        for z in cz.saturating_sub(d)..=(cz + d).min(nz - 1) {
            let gz = gap(2, z);
            for y in cy.saturating_sub(d)..=(cy + d).min(ny - 1) {
                let gy = gap(1, y);
                let rest = far2 - (gz * gz + gy * gy);
                if rest < 0.0 {
                    continue;
                }
                // The cells of this row within `far` along x (clamped to the stencil).
                let half = rest.sqrt() + MARGIN;
                let cell_x = |x: f32| ((x - self.lo[0]) * inv).max(0.0) as usize;
                let xa = cell_x(c[0] - half).clamp(x0, x1);
                let xb = cell_x(c[0] + half).clamp(x0, x1);
                let row = (z * ny + y) * nx;
                let (lo, hi) = (self.start[row + xa], self.start[row + xb + 1]);
                self.scan(a, lo as usize..hi as usize, occ);
            }
        }
    }

    /// Appends the occluders of sorted atom `a` among sorted atoms `range`.
    #[inline(always)]
    fn scan(&self, a: usize, range: std::ops::Range<usize>, occ: &mut Occluders) {
        occ.reserve(range.len());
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
                let o = occ.n;
                occ.x[o] = w[0];
                occ.y[o] = w[1];
                occ.z[o] = w[2];
                occ.t[o] = (r2 + d2 - rj * rj) * inv2r;
                occ.id[o] = j as u32;
                occ.n += 1;
            }
        }
    }

    /// [`Cells::scan`] with AVX2, eight candidates at a time in the same arithmetic; the
    /// selected lanes are packed with a permutation and stored as whole blocks.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn scan_avx2(&self, a: usize, range: std::ops::Range<usize>, occ: &mut Occluders) {
        use std::arch::x86_64::*;
        let n = self.x.len();
        // Loads start below range.end ≤ n - BLOCK (the padding), so every block is in bounds.
        assert!(range.end + BLOCK <= n && self.y.len() == n && self.z.len() == n);
        assert!(self.r.len() == n);
        // Stores start at occ.n + (selected so far) ≤ occ.n + range.len().
        let room = occ.n + range.len() + BLOCK;
        assert!(occ.x.len() >= room && occ.y.len() >= room);
        assert!(occ.z.len() >= room && occ.t.len() >= room && occ.id.len() >= room);
        let c = [self.x[a], self.y[a], self.z[a]];
        let r = self.r[a];
        let (r2, inv2r) = (r * r, 0.5 / r);
        let (vcx, vcy, vcz) = (
            _mm256_set1_ps(c[0]),
            _mm256_set1_ps(c[1]),
            _mm256_set1_ps(c[2]),
        );
        let (vr, vr2, vinv) = (_mm256_set1_ps(r), _mm256_set1_ps(r2), _mm256_set1_ps(inv2r));
        let mut out = occ.n;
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
            let t = _mm256_mul_ps(
                _mm256_sub_ps(_mm256_add_ps(vr2, d2), _mm256_mul_ps(rj, rj)),
                vinv,
            );
            // SAFETY: the table row holds 8 lanes; out + 8 ≤ room ≤ every column's length.
            unsafe {
                let perm = _mm256_loadu_si256(COMPRESS[hit as usize].as_ptr().cast());
                let pack = |v: __m256| _mm256_permutevar8x32_ps(v, perm);
                _mm256_storeu_ps(occ.x.as_mut_ptr().add(out), pack(wx));
                _mm256_storeu_ps(occ.y.as_mut_ptr().add(out), pack(wy));
                _mm256_storeu_ps(occ.z.as_mut_ptr().add(out), pack(wz));
                _mm256_storeu_ps(occ.t.as_mut_ptr().add(out), pack(t));
                let idx = _mm256_add_epi32(
                    _mm256_set1_epi32(b as i32),
                    _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
                );
                _mm256_storeu_si256(
                    occ.id.as_mut_ptr().add(out).cast(),
                    _mm256_permutevar8x32_epi32(idx, perm),
                );
            }
            out += hit.count_ones() as usize;
            b += BLOCK;
        }
        occ.n = out;
    }
}

/// How many of `pts` some occluder covers, one point at a time; each point tries the
/// occluder that covered the previous one first.
fn buried_scalar(occ: &Occluders, pts: &Points) -> usize {
    let mut last = 0;
    let mut buried = 0;
    for p in 0..pts.n {
        let (x, y, z) = (pts.x[p], pts.y[p], pts.z[p]);
        if last < occ.n && occ.covers(last, x, y, z) {
            buried += 1;
        } else if let Some(j) = (0..occ.n).find(|&o| occ.covers(o, x, y, z)) {
            last = j;
            buried += 1;
        }
    }
    buried
}

/// [`buried_scalar`] with AVX2: eight points (or two blocks of eight) against one occluder at
/// a time, in the same arithmetic. Blocks stop at the first occluder after which all their
/// points are covered, and the next blocks start their round of the occluders there
/// (consecutive blocks are neighbouring latitude bands of the spiral, so they tend to share
/// occluders).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn buried_avx2(occ: &Occluders, pts: &Points) -> usize {
    use std::arch::x86_64::*;
    let n = occ.n;
    assert!(pts.x.len() >= pts.n.div_ceil(BLOCK) * BLOCK);
    assert!(pts.y.len() == pts.x.len() && pts.z.len() == pts.x.len());
    assert!(occ.x.len() >= n && occ.y.len() >= n && occ.z.len() >= n && occ.t.len() >= n);
    let (ox, oy, oz, ot) = (
        occ.x.as_ptr(),
        occ.y.as_ptr(),
        occ.z.as_ptr(),
        occ.t.as_ptr(),
    );
    // SAFETY (both closures): callers pass j < n and b + 8 ≤ the point columns' length.
    let load = |b: usize| unsafe {
        (
            _mm256_loadu_ps(pts.x.as_ptr().add(b)),
            _mm256_loadu_ps(pts.y.as_ptr().add(b)),
            _mm256_loadu_ps(pts.z.as_ptr().add(b)),
        )
    };
    let occluder = |j: usize| unsafe {
        (
            _mm256_broadcast_ss(&*ox.add(j)),
            _mm256_broadcast_ss(&*oy.add(j)),
            _mm256_broadcast_ss(&*oz.add(j)),
            _mm256_broadcast_ss(&*ot.add(j)),
        )
    };
    let inside = |(ux, uy, uz): (__m256, __m256, __m256), (wx, wy, wz, t)| {
        let d = _mm256_add_ps(
            _mm256_add_ps(_mm256_mul_ps(ux, wx), _mm256_mul_ps(uy, wy)),
            _mm256_mul_ps(uz, wz),
        );
        _mm256_cmp_ps::<_CMP_GT_OQ>(d, t)
    };
    let mut buried = 0;
    let mut start = 0;
    let mut b = 0;
    while b < pts.n {
        let pair = b + BLOCK < pts.n;
        let va = pts.valid(b);
        let ua = load(b);
        let mut acc_a = _mm256_setzero_ps();
        let mut j = start;
        if pair {
            let ub = load(b + BLOCK);
            let vb = pts.valid(b + BLOCK);
            // Lanes past the last point start covered, so "all covered" is one test.
            let pad: [i32; BLOCK] = std::array::from_fn(|l| -(((vb >> l) & 1 == 0) as i32));
            // SAFETY: `pad` holds 8 lanes.
            let mut acc_b = unsafe { _mm256_loadu_ps(pad.as_ptr().cast()) };
            for _ in 0..n {
                let o = occluder(j);
                acc_a = _mm256_or_ps(acc_a, inside(ua, o));
                acc_b = _mm256_or_ps(acc_b, inside(ub, o));
                if _mm256_movemask_ps(_mm256_and_ps(acc_a, acc_b)) == 0xff {
                    start = j;
                    break;
                }
                j += 1;
                if j == n {
                    j = 0;
                }
            }
            buried += (_mm256_movemask_ps(acc_b) as u32 & vb).count_ones() as usize;
        } else {
            for _ in 0..n {
                acc_a = _mm256_or_ps(acc_a, inside(ua, occluder(j)));
                if _mm256_movemask_ps(acc_a) as u32 | !va == u32::MAX {
                    start = j;
                    break;
                }
                j += 1;
                if j == n {
                    j = 0;
                }
            }
        }
        buried += (_mm256_movemask_ps(acc_a) as u32 & va).count_ones() as usize;
        b += if pair { 2 * BLOCK } else { BLOCK };
    }
    buried
}

/// [`Cells::exposed`]'s test one point at a time; each point tries the occluder that covered
/// the previous one first (a verdict does not depend on the order).
fn exposed_scalar(occ: &Occluders, pts: &Points, mut f: impl FnMut(&Occluders, usize)) {
    let mut last = 0;
    for p in 0..pts.n {
        let (x, y, z) = (pts.x[p], pts.y[p], pts.z[p]);
        if last < occ.n && occ.covers(last, x, y, z) {
            continue;
        }
        match (0..occ.n).find(|&o| occ.covers(o, x, y, z)) {
            Some(j) => last = j,
            None => f(occ, p),
        }
    }
}

/// [`exposed_scalar`] with AVX2: a block of eight points against one occluder at a time, in
/// the same arithmetic, stopping at the first occluder after which the whole block is covered
/// (the next block starts its round there, as in [`buried_avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn exposed_avx2(occ: &Occluders, pts: &Points, mut f: impl FnMut(&Occluders, usize)) {
    use std::arch::x86_64::*;
    let n = occ.n;
    assert!(pts.x.len() >= pts.n.div_ceil(BLOCK) * BLOCK);
    assert!(pts.y.len() == pts.x.len() && pts.z.len() == pts.x.len());
    assert!(occ.x.len() >= n && occ.y.len() >= n && occ.z.len() >= n && occ.t.len() >= n);
    let mut start = 0;
    let mut b = 0;
    while b < pts.n {
        let valid = pts.valid(b);
        // SAFETY: b + 8 ≤ the point columns' length (asserted above).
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
            // SAFETY: j < n ≤ every occluder column's length.
            let (wx, wy, wz, t) = unsafe {
                (
                    _mm256_broadcast_ss(occ.x.get_unchecked(j)),
                    _mm256_broadcast_ss(occ.y.get_unchecked(j)),
                    _mm256_broadcast_ss(occ.z.get_unchecked(j)),
                    _mm256_broadcast_ss(occ.t.get_unchecked(j)),
                )
            };
            let d = _mm256_add_ps(
                _mm256_add_ps(_mm256_mul_ps(ux, wx), _mm256_mul_ps(uy, wy)),
                _mm256_mul_ps(uz, wz),
            );
            acc = _mm256_or_ps(acc, _mm256_cmp_ps::<_CMP_GT_OQ>(d, t));
            if _mm256_movemask_ps(acc) as u32 | !valid == u32::MAX {
                start = j;
                break;
            }
            j += 1;
            if j == n {
                j = 0;
            }
        }
        let mut open = !(_mm256_movemask_ps(acc) as u32) & valid;
        while open != 0 {
            f(occ, b + open.trailing_zeros() as usize);
            open &= open - 1;
        }
        b += BLOCK;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exposed test points of each atom, by the direct test of every point against every
    /// other sphere.
    fn direct(pos: &[[f32; 3]], rad: &[f32], u: &[[f32; 3]]) -> Vec<usize> {
        (0..pos.len())
            .map(|i| {
                let (c, r) = (pos[i], rad[i]);
                u.iter()
                    .filter(|u| {
                        let p = [c[0] + r * u[0], c[1] + r * u[1], c[2] + r * u[2]];
                        !(0..pos.len()).any(|j| {
                            let d: [f32; 3] = std::array::from_fn(|k| p[k] - pos[j][k]);
                            j != i && d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < rad[j] * rad[j]
                        })
                    })
                    .count()
            })
            .collect()
    }

    /// `n` pseudo-random atoms in clusters of 100 whose corners lie `spread` Å apart.
    fn atoms(n: usize, spread: f32) -> (Vec<[f32; 3]>, Vec<f32>) {
        let mut state = 0x2545_f491u32;
        let mut next = move || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1u32 << 24) as f32
        };
        let mut pos = Vec::new();
        let mut rad = Vec::new();
        for i in 0..n {
            let corner = (i / 100) as f32 * spread;
            pos.push([corner + 12.0 * next(), 12.0 * next(), 12.0 * next()]);
            rad.push(2.8 + 0.6 * next());
        }
        (pos, rad)
    }

    #[test]
    fn cell_search_matches_direct_test() {
        let u = crate::sasa::golden_spiral(100);
        let pts = Points::new(&u);
        // Dense, then sparse enough that the cells are coarsened.
        for (n, spread) in [(600, 0.0), (400, 2000.0)] {
            let (pos, rad) = atoms(n, spread);
            let want = direct(&pos, &rad, &u);
            let cells = Cells::new(&pos, &rad);
            let mut occ = Occluders::default();
            let mut off = 0;
            for (s, &a) in cells.order.iter().enumerate() {
                let r = rad[a as usize];
                let area = crate::simd::dispatch(|| cells.area(s, &pts, &mut occ));
                let exposed = (area / (4.0 * std::f32::consts::PI * r * r) * 100.0).round();
                // Only a point within rounding of a sphere may change its verdict.
                let diff = (exposed as i64 - want[a as usize] as i64).abs();
                assert!(diff <= 1, "atom {a}: {exposed} vs {}", want[a as usize]);
                off += diff;
            }
            assert!(off <= 2, "{off} points differ");
        }
    }
}
