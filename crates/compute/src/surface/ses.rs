//! Solvent-excluded surface (SES) as a distance field on a grid, then marching cubes at the
//! probe radius (Mol*'s convention: inside above the iso level).
//!
//! Every atom is enlarged to `R = vdW + probe`. The union of the enlarged spheres is the
//! solvent-accessible volume; its complement `F` is where probe centres can be, and a point
//! `x` is inside the SES exactly when `dist(x, F) > probe`. For `x` inside the union,
//! `dist(x, F)` is the distance to the union's boundary `∂F` (the SAS: the exposed caps of the
//! enlarged spheres). So the field is:
//!
//! 1. 0 at grid points no enlarged sphere contains (they lie in `F`), decided on a coarser
//!    grid ([`mark_inside`]);
//! 2. at the points inside the union, the distance to the nearest of a dense set of points on
//!    `∂F` ([`super::sampling`]: the exposed Shrake–Rupley test points of every sphere, and
//!    points on the creases and corners where two or three spheres meet), clamped to
//!    `reach = probe + resolution` (points deeper than that are inside the SES and no crossing
//!    edge of marching cubes touches them).
//!
//! Each sampled point lowers the squared values of the grid points within `reach` of it (a
//! fixed stencil of grid rows, eight points at a time, [`Splat`]); a last pass over each slab,
//! while it is in cache, takes the square roots. Sampling only overestimates the distance: by `a² / 2d` for a grid point `d`
//! from `∂F` whose nearest point of it lies `a` from the nearest sample, about 0.01 Å at the
//! default 1 Å spacing on convex caps; the crease and corner points keep the re-entrant parts
//! (Mol*'s tori, which it samples with 30 probe positions per circle) to the same order.
//! Against Mol*'s exact projections plus sampled probes this is one pass over the atoms, one
//! over the sampled points and no per-grid-point visibility test.
//!
//! Per point the id is the atom of the nearest sampled point, or, past the plane where that
//! atom's sphere meets its nearest neighbour's (near a crease), the neighbour. Both passes run
//! over z-slabs in parallel (see `slabs`), and each voxel sees its updates in the same order on
//! any number of threads, so the field does not depend on the thread count.

use std::mem::MaybeUninit;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::density::NO_ATOM;
use super::sampling::{self, Sample};
use super::slabs::{fill, Grid, Slab, SlabOp};
use ferromol_data::Volume;

/// Parameters of the SES and SAS (Mol*'s molecular-surface defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MolecularSurfaceParams {
    /// Grid spacing in Å.
    pub resolution: f32,
    /// Solvent probe radius in Å.
    pub probe_radius: f32,
}

impl Default for MolecularSurfaceParams {
    fn default() -> Self {
        MolecularSurfaceParams {
            resolution: 0.5,
            probe_radius: 1.4,
        }
    }
}

/// Value of grid points no enlarged sphere reaches: their distance to `F`. (Mol*'s field has
/// `-1001` there; any value below the probe radius gives the same surface.)
const OUTSIDE: f32 = 0.0;

/// How far past the probe radius, in grid spacings, the sampled distance is kept: a grid point
/// on an edge the isosurface crosses lies within one spacing of it. (A point whose sampled
/// distance exceeds `reach` keeps `reach`, still inside the SES.)
const REACH_CELLS: f32 = 1.0;

/// Spacing in Å of the test points on the enlarged spheres for grid spacing `res`: two grid
/// spacings, at most 1 Å (the area and volume then stay within 1.4 % of Mol*'s on the
/// reference structures at 0.5 and 1 Å) and at least 0.25 Å.
pub fn sample_spacing(res: f32) -> f32 {
    (2.0 * res).clamp(0.25, 1.0)
}

/// SES distance field of atoms `positions` with van der Waals radii `vdw`, and per grid point
/// the atom whose sampled surface point is nearest (or [`NO_ATOM`]). Its isosurface at
/// `probe_radius` (inside above) is the SES. The grid is Mol*'s: the atom bounds padded by
/// `max(vdW) + resolution` (the SES never reaches past the vdW spheres' bounds, so the border
/// lies outside it) and one more point at the top of each axis (Mol*'s `ceil` can leave less
/// there), coarsened like the Gaussian density's when it would exceed its voxel limit.
///
/// Panics when `positions` and `vdw` differ in length.
pub fn ses_field(
    positions: &[[f32; 3]],
    vdw: &[f32],
    p: &MolecularSurfaceParams,
) -> (Volume, Vec<u32>) {
    assert_eq!(positions.len(), vdw.len(), "one radius per position");
    let Some((lo, hi)) = ferromol_data::structure::bounds_of(positions) else {
        return (Volume::default(), Vec::new());
    };
    let probe = p.probe_radius.max(0.0);
    let radii: Vec<f32> = vdw.iter().map(|r| r.clamp(1e-3, 1e3) + probe).collect();
    let vdw_max = radii.iter().copied().fold(0.0f32, f32::max) - probe;
    let grid = Grid::around(lo, hi, p.resolution, |res| vdw_max + res).with_top_layer();
    let reach = probe + REACH_CELLS * grid.res;
    let n = grid.len();
    // Not zeroed: `mark_inside` writes every voxel of both (in parallel, where a zeroed or
    // filled allocation would be one serial `memset` whenever the allocator reuses memory).
    let mut data: Vec<f32> = Vec::with_capacity(n);
    let mut ids: Vec<u32> = Vec::with_capacity(n);
    crate::pages::advise_huge(&data);
    crate::pages::advise_huge(&ids);
    mark_inside(
        &grid,
        positions,
        &radii,
        probe,
        reach * reach,
        &mut data.spare_capacity_mut()[..n],
        &mut ids.spare_capacity_mut()[..n],
    );
    // SAFETY: `mark_inside` wrote all `n` voxels of both, within their capacity.
    unsafe {
        data.set_len(n);
        ids.set_len(n);
    }
    let samples = sampling::surface_points(positions, &radii, sample_spacing(grid.res));
    let splat = Splat::new(&grid, reach);
    let stats = fill(
        &grid,
        &samples,
        |s| {
            let (z0, z1) = grid.span(2, s.p[2], reach);
            (z0, z1, grid.span(1, s.p[1], 0.0).0)
        },
        &mut data,
        &mut ids,
        &splat,
    );
    (grid.into_volume(data, stats), ids)
}

/// Writes every grid point: `value` inside the union of the enlarged spheres
/// `(centres[i], radii[i])`, [`OUTSIDE`] elsewhere; and [`NO_ATOM`] to every id.
///
/// Membership is decided on a grid `f` times coarser (`f` odd, its points on every `f`-th
/// point of `grid`), each point of `grid` taking that of the nearest coarse point, at most
/// `D = √3 · (f - 1) / 2` spacings away. Only points within `D` of the union's boundary can be
/// misjudged, and those are at most `D` from `F` either way: judged outside they get 0, judged
/// inside the distance to the nearest sample (about their own distance to `∂F`), both below
/// the probe radius while `D` stays under it. So no point changes side of the SES, and no
/// crossing edge has a misjudged end that moves its vertex by more than a sliver.
fn mark_inside(
    grid: &Grid,
    centres: &[[f32; 3]],
    radii: &[f32],
    probe: f32,
    value: f32,
    data: &mut [MaybeUninit<f32>],
    ids: &mut [MaybeUninit<u32>],
) {
    let f = [7usize, 5, 3, 1]
        .into_iter()
        .find(|&f| 3f32.sqrt() * (f - 1) as f32 / 2.0 * grid.res <= 0.75 * probe)
        .unwrap_or(1);
    let half = (f - 1) / 2;
    let [nx, ny, nz] = grid.dims;
    let coarse = Grid {
        min: grid.min,
        res: grid.res * f as f32,
        dims: grid.dims.map(|n| (n - 1 + half) / f + 1),
    };
    let [cx, cy, _] = coarse.dims;
    // Atoms in parallel: every write stores `true`, so the marks are the same union whatever
    // the order (relaxed atomic stores, plain byte stores on x86).
    let inside: Vec<AtomicBool> = (0..coarse.len()).map(|_| AtomicBool::new(false)).collect();
    centres
        .par_chunks(256)
        .zip(radii.par_chunks(256))
        .for_each(|(cs, rs)| {
            for (c, &r) in cs.iter().zip(rs) {
                let r2 = r * r;
                let (zb, ze) = coarse.span(2, c[2], r);
                for z in zb..ze {
                    let dz = coarse.coord(2, z) - c[2];
                    let rz2 = r2 - dz * dz;
                    if rz2 <= 0.0 {
                        continue;
                    }
                    let (yb, ye) = coarse.span(1, c[1], rz2.sqrt());
                    for y in yb..ye {
                        let dy = coarse.coord(1, y) - c[1];
                        let rest = rz2 - dy * dy;
                        if rest <= 0.0 {
                            continue;
                        }
                        let (xb, xe) = coarse.span(0, c[0], rest.sqrt());
                        let row = (z * cy + y) * cx;
                        for v in &inside[row + xb.min(xe)..row + xe] {
                            v.store(true, Ordering::Relaxed);
                        }
                    }
                }
            }
        });
    let near = |i: usize| (i + half) / f;
    data.par_chunks_mut(nx * ny)
        .zip(ids.par_chunks_mut(nx * ny))
        .enumerate()
        .for_each(|(z, (plane, id_plane))| {
            debug_assert!(z < nz);
            id_plane.fill(MaybeUninit::new(NO_ATOM));
            for y in 0..ny {
                if y > 0 && near(y) == near(y - 1) {
                    // The same coarse row as the row before: copy it.
                    plane.copy_within((y - 1) * nx..y * nx, y * nx);
                    continue;
                }
                let src = &inside[(near(z) * cy + near(y)) * cx..][..cx];
                for (x, v) in plane[y * nx..(y + 1) * nx].iter_mut().enumerate() {
                    let on = src[near(x)].load(Ordering::Relaxed);
                    v.write(if on { value } else { OUTSIDE });
                }
            }
        });
}

/// Points per window of the splat's rows.
const LANES: usize = 8;

/// One sampled point lowering the inside (squared) values within `reach` to its squared
/// distance.
///
/// The update is `v = min(v, d²)`: inside values never exceed `reach²` and outside ones are 0,
/// so it only changes inside points within `reach` of the sample, and any point may be offered
/// it. Each sample
/// therefore visits a fixed stencil of grid rows around its cell, each as whole windows of
/// eight points (shifted to stay inside the grid), with no per-row bounds to compute.
struct Splat<'a> {
    grid: &'a Grid,
    /// Row offsets `(dy, dz)` from the sample's cell that can hold a point within `reach`,
    /// sorted by `dz`.
    rows: Vec<(i32, i32)>,
    /// `plane[dz + m]..plane[dz + m + 1]`: the rows of plane offset `dz` (`m = -x_lo`).
    plane: Vec<usize>,
    /// `spans[dz + m]`: the row offsets `dy_lo..dy_hi` of plane offset `dz` (the stencil's
    /// rows of a plane are contiguous).
    spans: Vec<(i32, i32)>,
    /// Offset from the sample's cell of the first point of a row that can be within `reach`.
    x_lo: i32,
    /// Windows per row.
    windows: usize,
    /// `1 / grid.res`, once rather than a division per sample and slab.
    inv_res: f32,
}

impl<'a> Splat<'a> {
    /// The stencil of samples reaching `reach` on `grid`.
    fn new(grid: &'a Grid, reach: f32) -> Splat<'a> {
        // A point `j` cells from the sample's cell (the sample at fraction `f ∈ [0, 1)` of it)
        // lies at least `j - 1` cells away for j ≥ 1 and `-j` for j ≤ 0.
        let m = (reach / grid.res).floor() as i32;
        let near = |j: i32| (if j >= 1 { j - 1 } else { -j }) as f32 * grid.res;
        let mut rows = Vec::new();
        let mut plane = vec![0];
        let mut spans = Vec::new();
        for dz in -m..=m + 1 {
            for dy in -m..=m + 1 {
                if near(dy).powi(2) + near(dz).powi(2) < reach * reach {
                    rows.push((dy, dz));
                }
            }
            let of_plane = &rows[*plane.last().unwrap_or(&0)..];
            spans.push(match (of_plane.first(), of_plane.last()) {
                (Some(a), Some(b)) => (a.0, b.0 + 1),
                _ => (0, 0),
            });
            debug_assert_eq!(of_plane.len() as i32, spans.last().map_or(0, |s| s.1 - s.0));
            plane.push(rows.len());
        }
        let width = (2 * m + 2) as usize;
        Splat {
            grid,
            rows,
            plane,
            spans,
            x_lo: -m,
            windows: width.div_ceil(LANES),
            inv_res: 1.0 / grid.res,
        }
    }
}

impl SlabOp<Sample> for Splat<'_> {
    #[inline(always)]
    fn apply(&self, s: &Sample, slab: &mut Slab) {
        let grid = self.grid;
        let [nx, ny, nz] = grid.dims;
        let p = s.p;
        let inv = self.inv_res;
        let cell = |k: usize| super::density::floor((p[k] - grid.min[k]) * inv) as i32;
        let (ix, iy, iz) = (cell(0), cell(1), cell(2));
        // The stencil's planes within the slab.
        let m = -self.x_lo;
        let lo = (slab.z0 as i32 - iz).clamp(-m, m + 2);
        let hi = (slab.z1.min(nz) as i32 - iz).clamp(-m, m + 2);
        if lo >= hi {
            return;
        }
        let rows = &self.rows[self.plane[(lo + m) as usize]..self.plane[(hi + m) as usize]];
        #[cfg(target_arch = "x86_64")]
        if nx >= LANES && self.windows <= MAX_WINDOWS && crate::simd::wide_vectors() {
            let cell = [ix, iy, iz];
            if iy >= m && iy + m + 1 < ny as i32 {
                // Every row of the stencil is inside the grid (most samples).
                // SAFETY: AVX2 was detected (`wide_vectors`).
                unsafe {
                    match self.windows {
                        1 => self.inner_avx2::<1>(s, slab, cell, lo, hi),
                        2 => self.inner_avx2::<2>(s, slab, cell, lo, hi),
                        3 => self.inner_avx2::<3>(s, slab, cell, lo, hi),
                        _ => self.inner_avx2::<4>(s, slab, cell, lo, hi),
                    }
                }
                return;
            }
            // SAFETY: AVX2 was detected (`wide_vectors`).
            return unsafe { self.rows_avx2(s, slab, rows, cell) };
        }
        for &(dy, dz) in rows {
            let (y, z) = (iy + dy, iz + dz);
            if y < 0 || y >= ny as i32 {
                continue;
            }
            let (y, z) = (y as usize, z as usize);
            let ey = p[1] - grid.coord(1, y);
            let ez = p[2] - grid.coord(2, z);
            let dyz2 = ey * ey + ez * ez;
            let dyz_axis = (ey * s.axis[1] + ez * s.axis[2]) + s.plane;
            let row = ((z - slab.z0) * ny + y) * nx;
            if nx < LANES {
                for x in 0..nx {
                    let (v, id) = (&mut slab.data[row + x], &mut slab.ids[row + x]);
                    splat_point(grid, s, x, dyz2, dyz_axis, v, id);
                }
                continue;
            }
            for w in 0..self.windows {
                let base = self.window_base(ix, w);
                for x in base..base + LANES {
                    let (v, id) = (&mut slab.data[row + x], &mut slab.ids[row + x]);
                    splat_point(grid, s, x, dyz2, dyz_axis, v, id);
                }
            }
        }
    }

    /// Squared distances to distances, while the slab is in cache (every value is finite and
    /// non-negative; `sqrt` is exactly rounded, so both builds give the same bits).
    #[inline(always)]
    fn finish(&self, slab: &mut Slab) {
        slab.data.iter_mut().for_each(|v| *v = v.sqrt());
    }
}

/// Most windows per row the AVX2 splat keeps in registers (rows of up to 32 points).
const MAX_WINDOWS: usize = 4;

impl Splat<'_> {
    /// First point of window `w` of a row for a sample in cell `ix` (`nx ≥ LANES`), shifted
    /// to stay inside the grid.
    #[inline(always)]
    fn window_base(&self, ix: i32, w: usize) -> usize {
        let first = ix + self.x_lo + (w * LANES) as i32;
        (first.max(0) as usize).min(self.grid.dims[0] - LANES)
    }

    /// `dx²` and `dx · axis` of window `w`'s eight points for a sample at `p` (as
    /// [`splat_point`] computes them).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    fn window_terms(
        &self,
        p: [f32; 3],
        axis: f32,
        base: usize,
    ) -> (std::arch::x86_64::__m256, std::arch::x86_64::__m256) {
        use std::arch::x86_64::*;
        let grid = self.grid;
        let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        let idx = _mm256_add_epi32(_mm256_set1_epi32(base as i32), lane);
        // `grid.coord`: min + i · res.
        let gx = _mm256_add_ps(
            _mm256_set1_ps(grid.min[0]),
            _mm256_mul_ps(_mm256_cvtepi32_ps(idx), _mm256_set1_ps(grid.res)),
        );
        let dx = _mm256_sub_ps(_mm256_set1_ps(p[0]), gx);
        (
            _mm256_mul_ps(dx, dx),
            _mm256_mul_ps(dx, _mm256_set1_ps(axis)),
        )
    }

    /// The splat of a sample whose whole stencil lies inside the grid's rows, planes `lo..hi`
    /// (offsets from its cell) of the slab, `W` windows per row: the rows' terms
    /// (`ey²`, `ey · axis_y` per row offset, `ez²`, `ez · axis_z` per plane offset) are
    /// computed once per sample, and each plane's rows are consecutive, so a row costs two
    /// additions and its windows. Same values as [`splat_point`]: `d² = dx² + (ey² + ez²)`,
    /// side `dx · ax + ((ey · ay + ez · az) + plane)`.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn inner_avx2<const W: usize>(
        &self,
        s: &Sample,
        slab: &mut Slab,
        cell: [i32; 3],
        lo: i32,
        hi: i32,
    ) {
        use std::arch::x86_64::*;
        const SPAN: usize = LANES * MAX_WINDOWS;
        let grid = self.grid;
        let [nx, ny, _] = grid.dims;
        let p = s.p;
        let m = -self.x_lo;
        let span = (2 * m + 2) as usize;
        assert!(W * LANES >= span && span <= SPAN && cell[1] >= m);
        assert!(cell[1] + m + 1 < ny as i32 && self.spans.len() == span);
        let coord = |k: usize, i: i32| grid.min[k] + i as f32 * grid.res;
        let (mut ey2, mut eya) = ([0.0f32; SPAN], [0.0f32; SPAN]);
        let (mut ez2, mut eza) = ([0.0f32; SPAN], [0.0f32; SPAN]);
        for j in 0..span {
            let ey = p[1] - coord(1, cell[1] - m + j as i32);
            let ez = p[2] - coord(2, cell[2] - m + j as i32);
            (ey2[j], eya[j]) = (ey * ey, ey * s.axis[1]);
            (ez2[j], eza[j]) = (ez * ez, ez * s.axis[2]);
        }
        let mut base = [0usize; W];
        let mut dx2 = [_mm256_setzero_ps(); W];
        let mut dxa = [_mm256_setzero_ps(); W];
        for w in 0..W {
            base[w] = self.window_base(cell[0], w);
            (dx2[w], dxa[w]) = self.window_terms(p, s.axis[0], base[w]);
        }
        let atom = _mm256_castsi256_ps(_mm256_set1_epi32(s.atom as i32));
        let other = _mm256_castsi256_ps(_mm256_set1_epi32(s.other as i32));
        let len = slab.data.len();
        assert!(slab.ids.len() == len);
        let (vp0, ip0) = (slab.data.as_mut_ptr(), slab.ids.as_mut_ptr().cast::<f32>());
        for dz in lo..hi {
            let k = (dz + m) as usize;
            let (ylo, yhi) = self.spans[k];
            if ylo >= yhi {
                continue;
            }
            // Planes lo..hi lie in the slab (`apply` clipped them), rows ylo..yhi in the grid.
            let z = (cell[2] + dz) as usize - slab.z0;
            let first = (z * ny + (cell[1] + ylo) as usize) * nx;
            let last = (z * ny + (cell[1] + yhi - 1) as usize) * nx;
            assert!(last + base[W - 1] + LANES <= len);
            let (ez2, eza) = (ez2[k], eza[k]);
            let j = (ylo + m) as usize..(yhi + m) as usize;
            let mut row = first;
            for (&y2, &ya) in ey2[j.clone()].iter().zip(&eya[j]) {
                let dyz2 = _mm256_set1_ps(y2 + ez2);
                let dyz_axis = _mm256_set1_ps((ya + eza) + s.plane);
                for w in 0..W {
                    // SAFETY: row + base[w] + 8 ≤ last + base[W - 1] + 8 ≤ the slab's length
                    // (asserted; windows' bases grow with w), for both columns.
                    unsafe {
                        let at = row + base[w];
                        let d2 = _mm256_add_ps(dx2[w], dyz2);
                        let side = _mm256_add_ps(dxa[w], dyz_axis);
                        splat_window(vp0.add(at), ip0.add(at), d2, side, atom, other);
                    }
                }
                row += nx;
            }
        }
    }

    /// The splat's `rows` with AVX2, in [`splat_point`]'s operations and order (so the values
    /// are bit-identical to the baseline build). Every row of a sample shares its windows'
    /// x offsets, so `dx²` and `dx · axis` are computed once per window, not per row.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn rows_avx2(&self, s: &Sample, slab: &mut Slab, rows: &[(i32, i32)], cell: [i32; 3]) {
        use std::arch::x86_64::*;
        let grid = self.grid;
        let [nx, ny, _] = grid.dims;
        let p = s.p;
        let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        let mut base = [0usize; MAX_WINDOWS];
        let mut dx2 = [_mm256_setzero_ps(); MAX_WINDOWS];
        let mut dxa = [_mm256_setzero_ps(); MAX_WINDOWS];
        for w in 0..self.windows {
            base[w] = self.window_base(cell[0], w);
            let idx = _mm256_add_epi32(_mm256_set1_epi32(base[w] as i32), lane);
            // `grid.coord`: min + i · res.
            let gx = _mm256_add_ps(
                _mm256_set1_ps(grid.min[0]),
                _mm256_mul_ps(_mm256_cvtepi32_ps(idx), _mm256_set1_ps(grid.res)),
            );
            let dx = _mm256_sub_ps(_mm256_set1_ps(p[0]), gx);
            dx2[w] = _mm256_mul_ps(dx, dx);
            dxa[w] = _mm256_mul_ps(dx, _mm256_set1_ps(s.axis[0]));
        }
        let atom = _mm256_castsi256_ps(_mm256_set1_epi32(s.atom as i32));
        let other = _mm256_castsi256_ps(_mm256_set1_epi32(s.other as i32));
        let len = slab.data.len();
        assert!(slab.ids.len() == len);
        for &(dy, dz) in rows {
            let (y, z) = (cell[1] + dy, cell[2] + dz);
            if y < 0 || y >= ny as i32 {
                continue;
            }
            let (y, z) = (y as usize, z as usize);
            let ey = p[1] - grid.coord(1, y);
            let ez = p[2] - grid.coord(2, z);
            let dyz2 = _mm256_set1_ps(ey * ey + ez * ez);
            let dyz_axis = _mm256_set1_ps((ey * s.axis[1] + ez * s.axis[2]) + s.plane);
            let row = ((z - slab.z0) * ny + y) * nx;
            for w in 0..self.windows {
                let at = row + base[w];
                assert!(at + LANES <= len);
                // SAFETY: at + 8 ≤ the slab's length (asserted), for both columns.
                unsafe {
                    let vp = slab.data.as_mut_ptr().add(at);
                    let ip = slab.ids.as_mut_ptr().add(at).cast::<f32>();
                    let d2 = _mm256_add_ps(dx2[w], dyz2);
                    let side = _mm256_add_ps(dxa[w], dyz_axis);
                    splat_window(vp, ip, d2, side, atom, other);
                }
            }
        }
    }
}

/// One window of the AVX2 splat: the eight squared distances `d2` lower the values at `vp`
/// where smaller, and there the ids at `ip` take `atom`, or `other` past the crease plane
/// (`side < 0`); [`splat_point`]'s operations, lane by lane.
///
/// # Safety
/// AVX2 must be available, and `vp` and `ip` valid for reading and writing eight values.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn splat_window(
    vp: *mut f32,
    ip: *mut f32,
    d2: std::arch::x86_64::__m256,
    side: std::arch::x86_64::__m256,
    atom: std::arch::x86_64::__m256,
    other: std::arch::x86_64::__m256,
) {
    use std::arch::x86_64::*;
    // SAFETY: the caller guarantees eight readable and writable values at both pointers.
    unsafe {
        let cur = _mm256_loadu_ps(vp);
        let ids = _mm256_loadu_ps(ip);
        let take = _mm256_cmp_ps::<_CMP_LT_OQ>(d2, cur);
        let near = _mm256_blendv_ps(
            atom,
            other,
            _mm256_cmp_ps::<_CMP_LT_OQ>(side, _mm256_setzero_ps()),
        );
        let mut id = _mm256_blendv_ps(ids, near, take);
        // Opaque to LLVM, so that it keeps a whole store: it would turn the blend of a
        // loaded vector into a masked store (`vmaskmovps`), many times slower on AMD cores.
        std::arch::asm!("/* {0} */", inout(ymm_reg) id, options(pure, nomem, nostack));
        _mm256_storeu_ps(vp, _mm256_min_ps(d2, cur));
        _mm256_storeu_ps(ip, id);
    }
}

/// The splat at grid point `x` of a row (`dyz2`: the squared distance across the row, `dyz_axis`
/// the row's part of `(p - g) · axis`): the field holds squared distances here, and the
/// sample's lowers it where it is smaller. Points outside every enlarged sphere hold 0, which
/// no distance lowers, so the update needs no test of its own and vectorises as a minimum.
/// The id is the sample's atom, or its other atom for a grid point past the crease plane.
#[inline(always)]
fn splat_point(
    grid: &Grid,
    s: &Sample,
    x: usize,
    dyz2: f32,
    dyz_axis: f32,
    v: &mut f32,
    id: &mut u32,
) {
    let dx = s.p[0] - grid.coord(0, x);
    let d2 = dx * dx + dyz2;
    let cur = *v;
    let take = d2 < cur;
    let near = if dx * s.axis[0] + dyz_axis < 0.0 {
        s.other
    } else {
        s.atom
    };
    *v = if take { d2 } else { cur };
    *id = if take { near } else { *id };
}
