//! Gaussian molecular density on a grid, with Mol*'s parameters and formula.
//!
//! Each atom `a` of radius `r = vdW + radius_offset` contributes
//! `exp(-α · d² / r²)` with `α = smoothness` to every grid point within `d ≤ 2r` of its centre
//! (Mol*'s `GaussianDensityCPU`). The grid spacing is `resolution`; the grid covers the atom
//! bounds padded by `2 · r_max + resolution` on every side, with `ceil(extent / resolution)`
//! points per axis, point `i` at `min + i · resolution`. Mol*'s surface is the isosurface at
//! `exp(-α)`, which for a lone atom is exactly its sphere of radius `r`.
//!
//! The grid is filled in parallel z-slabs: each task owns a slab of planes and adds the atoms
//! overlapping it, so no two tasks write the same voxel. The Gaussian is separable, so each
//! atom's contribution is a product of three precomputed 1-D factors and the inner loop runs
//! along x (the memory order) without evaluating `exp`. A plane is summed in per-thread plane
//! buffers that stay in cache (sum, largest contribution, its atom) and written out once, so
//! the grid is neither zeroed nor read back.

use ferromol_data::{Structure, Volume, VolumeStats};
use rayon::prelude::*;
use std::mem::MaybeUninit;

use super::density_rows::{add_row, slab_stats, LANES};

/// Parameters of the Gaussian density and surface (Mol*'s defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianParams {
    /// Grid spacing in Å.
    pub resolution: f32,
    /// Added to every atom's van der Waals radius, in Å.
    pub radius_offset: f32,
    /// The Gaussian's sharpness α; larger is tighter (Mol*: "lower is smoother").
    pub smoothness: f32,
}

impl Default for GaussianParams {
    fn default() -> Self {
        GaussianParams {
            resolution: 1.0,
            radius_offset: 0.0,
            smoothness: 1.5,
        }
    }
}

impl GaussianParams {
    /// The iso level of the surface, `exp(-smoothness)` (≈ 0.2231 at the default).
    pub fn iso_level(&self) -> f32 {
        (-self.smoothness).exp()
    }

    /// Mol*'s automatic resolution for a structure of `atoms` atoms (its "auto" quality).
    pub fn auto_resolution(atoms: usize) -> f32 {
        match atoms {
            0..=2_000 => 0.3,
            2_001..=20_000 => 0.5,
            20_001..=100_000 => 0.8,
            100_001..=500_000 => 1.3,
            500_001..=1_000_000 => 3.0,
            _ => 8.0,
        }
    }
}

/// `floor` without a libm call (the default x86-64 target lacks a rounding instruction).
#[inline]
pub(crate) fn floor(x: f32) -> f32 {
    let t = x as i64 as f32;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// `ceil` without a libm call.
#[inline]
pub(crate) fn ceil(x: f32) -> f32 {
    -floor(-x)
}

/// Largest grid [`gaussian_density`] builds (about 1.6 GB with ids and scratch); a finer
/// requested resolution is coarsened to fit.
pub const MAX_VOXELS: usize = 1 << 27;

/// Id stored for voxels no atom reaches.
pub const NO_ATOM: u32 = u32::MAX;

/// Atom index range of a structure's first model (all atoms when it lists no models).
pub fn first_model_atoms(s: &Structure) -> std::ops::Range<usize> {
    let all = 0..s.atom_count();
    let Some(chains) = s.models.chains.first() else {
        return all;
    };
    let (c0, c1) = (chains.start as usize, chains.end as usize);
    if c0 >= c1 || c1 > s.chains.residues.len() {
        return all;
    }
    let (r0, r1) = (
        s.chains.residues[c0].start as usize,
        s.chains.residues[c1 - 1].end as usize,
    );
    if r0 >= r1 || r1 > s.residues.atoms.len() {
        return all;
    }
    let (a0, a1) = (
        s.residues.atoms[r0].start as usize,
        s.residues.atoms[r1 - 1].end as usize,
    );
    if a0 < a1 && a1 <= s.atom_count() {
        a0..a1
    } else {
        all
    }
}

/// Gaussian density of a structure's first model (vdW radii, as Mol* shows one model); ids
/// are atom indices into the structure. See [`gaussian_density`].
pub fn structure_density(s: &Structure, p: &GaussianParams) -> (Volume, Vec<u32>) {
    let atoms = first_model_atoms(s);
    let radii: Vec<f32> = s.atoms.element[atoms.clone()]
        .iter()
        .map(|e| e.vdw_radius())
        .collect();
    let (v, mut ids) = gaussian_density(&s.atoms.position[atoms.clone()], &radii, p);
    if atoms.start > 0 {
        let off = atoms.start as u32;
        ids.par_iter_mut()
            .filter(|i| **i != NO_ATOM)
            .for_each(|i| *i += off);
    }
    (v, ids)
}

/// Per-atom grid footprint, precomputed once.
#[derive(Clone, Copy)]
struct Footprint {
    atom: u32,
    /// First grid index touched along x, y, z (inclusive).
    lo: [usize; 3],
    /// One past the last grid index touched.
    hi: [usize; 3],
}

/// Every atom's 1-D factors, computed once and read by each chunk of planes the atom reaches:
/// per footprint, `exp(k·d²)` along x, `d²` along x, then `exp(k·d²)` along y and z.
struct Tables {
    /// `start[i]..start[i + 1]`: footprint `i`'s values in `values`.
    start: Vec<usize>,
    values: Vec<f32>,
}

impl Tables {
    fn new(
        fp: &[Footprint],
        positions: &[[f32; 3]],
        rad: &[f32],
        min: [f32; 3],
        res: f32,
        alpha: f32,
    ) -> Tables {
        let mut start = Vec::with_capacity(fp.len() + 1);
        start.push(0);
        for f in fp {
            let w = |k: usize| f.hi[k] - f.lo[k];
            start.push(start[start.len() - 1] + 2 * w(0) + w(1) + w(2));
        }
        // The previous call's buffer, if any: every value is overwritten below, and a fresh
        // buffer of this size (~800 KB for adk at 0.5 Å) cost a page fault per 4 KiB.
        let mut values = TABLE_VALUES.take();
        values.truncate(start[fp.len()]);
        values.resize(start[fp.len()], 0.0);
        // Disjoint pieces of a few hundred footprints, filled in parallel.
        const PIECE: usize = 256;
        let mut pieces = Vec::with_capacity(fp.len().div_ceil(PIECE));
        let mut rest = values.as_mut_slice();
        for p0 in (0..fp.len()).step_by(PIECE) {
            let p1 = (p0 + PIECE).min(fp.len());
            let (piece, tail) = std::mem::take(&mut rest).split_at_mut(start[p1] - start[p0]);
            pieces.push((p0, p1, piece));
            rest = tail;
        }
        pieces.into_par_iter().for_each(|(p0, p1, piece)| {
            let mut rest = piece;
            for f in &fp[p0..p1] {
                let c = positions[f.atom as usize];
                let r = rad[f.atom as usize];
                let k = -alpha / (r * r);
                let d = |ax: usize, i: usize| min[ax] + i as f32 * res - c[ax];
                let w = |ax: usize| f.hi[ax] - f.lo[ax];
                let (seg, tail) = std::mem::take(&mut rest).split_at_mut(2 * w(0) + w(1) + w(2));
                rest = tail;
                let (ex, seg) = seg.split_at_mut(w(0));
                let (dx2, eyz) = seg.split_at_mut(w(0));
                for ((e, q), i) in ex.iter_mut().zip(dx2.iter_mut()).zip(f.lo[0]..f.hi[0]) {
                    (*e, *q) = (k * d(0, i) * d(0, i), d(0, i) * d(0, i));
                }
                let (ey, ez) = eyz.split_at_mut(w(1));
                for (e, i) in ey.iter_mut().zip(f.lo[1]..f.hi[1]) {
                    *e = k * d(1, i) * d(1, i);
                }
                for (e, i) in ez.iter_mut().zip(f.lo[2]..f.hi[2]) {
                    *e = k * d(2, i) * d(2, i);
                }
                // The exponents in place, in loops that vectorise (libm's `expf` per value
                // was 4 % of the whole surface).
                exp_all(ex);
                exp_all(eyz);
            }
        });
        Tables { start, values }
    }
}

/// [`exp_neg`] of every value, compiled for AVX2 + FMA when the CPU has them.
fn exp_all(v: &mut [f32]) {
    #[inline(always)]
    fn all(v: &mut [f32]) {
        for e in v {
            *e = exp_neg(*e);
        }
    }
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn all_avx2(v: &mut [f32]) {
        all(v)
    }
    #[cfg(target_arch = "x86_64")]
    if crate::simd::wide_vectors() {
        // SAFETY: AVX2 and FMA were detected (`wide_vectors`).
        return unsafe { all_avx2(v) };
    }
    all(v)
}

/// `e^x`, within 2 ulp of the exact value for `-87 ≤ x ≤ 0` (the table arguments `-α d² / r²`),
/// a tiny positive value below, and branch-free so that loops over it vectorise: `x = n ln 2 + f`
/// with `|f| ≤ ln 2 / 2` (ln 2 in two parts, so `n ln 2` is exact), then Cephes' minimax
/// polynomial for `e^f` and `2^n` from the exponent bits.
#[inline(always)]
fn exp_neg(x: f32) -> f32 {
    let x = x.max(-87.0);
    // Round to nearest by the 1.5 · 2^23 trick (|x log2 e| < 2^22), no libm `round`.
    const MAGIC: f32 = 12_582_912.0;
    let n = (x * std::f32::consts::LOG2_E + MAGIC) - MAGIC;
    let f = (x - n * 0.693_359_4) + n * 2.121_944_4e-4;
    let p = 1.987_569_1e-4;
    let p = p * f + 1.398_199_9e-3;
    let p = p * f + 8.333_452e-3;
    let p = p * f + 4.166_579_6e-2;
    let p = p * f + 0.166_666_65;
    let p = p * f + 0.5;
    let e = p * (f * f) + f + 1.0;
    e * f32::from_bits(((n as i32 + 127) as u32) << 23)
}

thread_local! {
    /// The last [`Tables`] buffer dropped on this thread, for the next one.
    static TABLE_VALUES: std::cell::Cell<Vec<f32>> = const { std::cell::Cell::new(Vec::new()) };
}

impl Drop for Tables {
    fn drop(&mut self) {
        // Kept up to 16 MB; larger grids are rare and their faults a smaller share.
        if self.values.capacity() <= 4 << 20 {
            TABLE_VALUES.set(std::mem::take(&mut self.values));
        }
    }
}

/// Gaussian density of spheres `(positions[i], radii[i] + radius_offset)`, and per voxel the
/// index of the atom contributing most (or [`NO_ATOM`]). The grid spacing is the requested
/// resolution unless the grid would exceed [`MAX_VOXELS`] (see `Volume::axes` for the one used).
///
/// Panics when `positions` and `radii` differ in length.
pub fn gaussian_density(
    positions: &[[f32; 3]],
    radii: &[f32],
    p: &GaussianParams,
) -> (Volume, Vec<u32>) {
    density_within(positions, radii, p, MAX_VOXELS)
}

/// What every plane of one density reads: the grid, the atoms' footprints sorted by first
/// plane and their 1-D factors. Built once; [`DensityPlan::plane`] then makes any plane alone,
/// so a caller may keep the whole grid ([`gaussian_density`]) or only a few planes at a time
/// (the fused surface, `super::fused`).
pub(super) struct DensityPlan<'a> {
    positions: &'a [[f32; 3]],
    rad: Vec<f32>,
    fp: Vec<Footprint>,
    tables: Tables,
    geo: PlaneGeo,
    /// Grid points per axis.
    pub dims: [usize; 3],
}

impl<'a> DensityPlan<'a> {
    /// The plan of [`gaussian_density`] with the grid limited to `max_voxels`; `None` without
    /// atoms. Panics when `positions` and `radii` differ in length.
    pub fn new(
        positions: &'a [[f32; 3]],
        radii: &[f32],
        p: &GaussianParams,
        max_voxels: usize,
    ) -> Option<DensityPlan<'a>> {
        assert_eq!(positions.len(), radii.len(), "one radius per position");
        let (lo, hi) = ferromol_data::structure::bounds_of(positions)?;
        let rad: Vec<f32> = radii
            .iter()
            .map(|r| (r + p.radius_offset).clamp(1e-3, 1e3))
            .collect();
        let rmax = rad.iter().copied().fold(0.0f32, f32::max);
        let extent = |res: f32| std::array::from_fn(|k| hi[k] - lo[k] + 2.0 * (2.0 * rmax + res));
        // Like Mol*'s `ensureReasonableResolution`: coarsen the grid rather than fail to
        // allocate it when the atoms are spread far apart.
        let mut res = p.resolution.max(1e-3);
        let cells = |e: [f32; 3], res: f32| {
            e.iter()
                .map(|v| (*v as f64 / res as f64).ceil().max(1.0))
                .product::<f64>()
        };
        while cells(extent(res), res) > max_voxels as f64 {
            res *= 1.25;
        }
        let pad = 2.0 * rmax + res;
        let min = lo.map(|v| v - pad);
        let ext: [f32; 3] = extent(res);
        let dims: [usize; 3] = std::array::from_fn(|k| (ceil(ext[k] / res) as usize).max(1));
        let inv = 1.0 / res;

        // Footprints, sorted by first z plane so each plane finds its atoms by binary search.
        let mut fp: Vec<Footprint> = positions
            .iter()
            .zip(&rad)
            .enumerate()
            .map(|(a, (x, &r))| {
                let reach = 2.0 * r;
                let lo = std::array::from_fn(|k| {
                    (ceil((x[k] - reach - min[k]) * inv).max(0.0) as usize).min(dims[k])
                });
                let mut hi: [usize; 3] = std::array::from_fn(|k| {
                    ((floor((x[k] + reach - min[k]) * inv) + 1.0).max(0.0) as usize).min(dims[k])
                });
                let mut lo: [usize; 3] = lo;
                // Rows widened to whole vectors of LANES points (within the grid): the cutoff
                // mask gives the extra points nothing, and the row loop then has no scalar
                // remainder.
                if hi[0] > lo[0] && dims[0] >= LANES {
                    let w = ((hi[0] - lo[0]).div_ceil(LANES) * LANES).min(dims[0]);
                    hi[0] = (lo[0] + w).min(dims[0]);
                    lo[0] = hi[0] - w;
                }
                Footprint {
                    atom: a as u32,
                    lo,
                    hi,
                }
            })
            .collect();
        fp.sort_unstable_by_key(|f| (f.lo[2], f.lo[1]));
        let max_depth = fp.iter().map(|f| f.hi[2] - f.lo[2]).max().unwrap_or(0);
        let tables = Tables::new(&fp, positions, &rad, min, res, p.smoothness);
        let geo = PlaneGeo {
            nx: dims[0],
            ny: dims[1],
            min,
            res,
            max_depth,
        };
        Some(DensityPlan {
            positions,
            rad,
            fp,
            tables,
            geo,
            dims,
        })
    }

    /// Position of grid point (0, 0, 0).
    pub fn origin(&self) -> [f32; 3] {
        self.geo.min
    }

    /// The grid spacing used (coarser than asked when the grid had to fit).
    pub fn resolution(&self) -> f32 {
        self.geo.res
    }

    /// A rough estimate of the surface's vertex count, for reserving the mesh: 0.3 per grid
    /// cell of the atoms' summed sphere areas (1.5 vertices per cell of surface, a protein's
    /// surface being ~1/9 of those areas: ~1.7× adk's count; small molecules may exceed it
    /// and grow), at most 3 per voxel.
    pub fn vertex_estimate(&self) -> usize {
        let area: f64 = self
            .rad
            .iter()
            .map(|&r| 4.0 * std::f64::consts::PI * (r * r) as f64)
            .sum();
        let res = self.geo.res as f64;
        let voxels: usize = self.dims.iter().product();
        ((0.3 * area / (res * res)) as usize).clamp(1024, 3 * voxels)
    }

    /// Estimated work of each z plane, for splitting planes evenly between threads: the
    /// vectors of atom rows added into it plus one pass over the plane.
    pub fn plane_costs(&self) -> Vec<u64> {
        let [nx, ny, nz] = self.dims;
        // Row work added where a footprint starts and removed past its end, then summed.
        let mut step = vec![0i64; nz + 1];
        for f in &self.fp {
            let w = ((f.hi[0] - f.lo[0]).div_ceil(LANES) * (f.hi[1] - f.lo[1])) as i64;
            step[f.lo[2]] += w;
            step[f.hi[2]] -= w;
        }
        let mut run = 0i64;
        let pass = (nx * ny).div_ceil(LANES) as i64;
        step[..nz]
            .iter()
            .map(|s| {
                run += s;
                (run + pass) as u64
            })
            .collect()
    }

    /// Writes every voxel of plane `z` into `dp` (densities) and `ip` (ids), both `nx · ny`
    /// long, with the scratch buffers `sc`; returns the plane's (min, max, sum, sum of
    /// squares) when `STATS`, zeros otherwise.
    #[inline]
    pub fn plane<const STATS: bool>(
        &self,
        sc: &mut PlaneScratch,
        z: usize,
        dp: &mut [MaybeUninit<f32>],
        ip: &mut [MaybeUninit<u32>],
    ) -> (f32, f32, f64, f64) {
        sc.ready(self.geo.nx * self.geo.ny);
        sc.plane_dispatch::<STATS>(self, z, dp, ip)
    }
}

/// [`gaussian_density`] with the grid limited to `max_voxels`.
fn density_within(
    positions: &[[f32; 3]],
    radii: &[f32],
    p: &GaussianParams,
    max_voxels: usize,
) -> (Volume, Vec<u32>) {
    let Some(plan) = DensityPlan::new(positions, radii, p, max_voxels) else {
        return (Volume::default(), Vec::new());
    };
    let dims = plan.dims;
    let [nx, ny, nz] = dims;
    let (min, res) = (plan.origin(), plan.resolution());
    let plane = nx * ny;
    // Not zeroed: each plane is summed in the thread's plane buffers and then written once, in
    // full (a zeroed allocation cost a 12 MB `memset` whenever the allocator reused memory).
    let mut data: Vec<f32> = Vec::with_capacity(plane * nz);
    let mut ids: Vec<u32> = Vec::with_capacity(plane * nz);
    crate::pages::advise_huge(&data);
    crate::pages::advise_huge(&ids);
    // A few slabs per thread for balance.
    let threads = rayon::current_num_threads().max(1);
    let slab = nz.div_ceil(threads * 4).max(2).min(nz.max(1));
    let stats: Vec<(f32, f32, f64, f64)> = data.spare_capacity_mut()[..plane * nz]
        .par_chunks_mut(slab * plane)
        .zip(ids.spare_capacity_mut()[..plane * nz].par_chunks_mut(slab * plane))
        .enumerate()
        .map(|(s, (dslab, islab))| {
            PLANE_SCRATCH.with(|sc| {
                let mut sc = sc.borrow_mut();
                let mut stats = (f32::INFINITY, f32::NEG_INFINITY, 0.0f64, 0.0f64);
                let planes = dslab.chunks_mut(plane).zip(islab.chunks_mut(plane));
                for (dz, (dp, ip)) in planes.enumerate() {
                    let (l, h, sm, sq) = plan.plane::<true>(&mut sc, s * slab + dz, dp, ip);
                    stats = (stats.0.min(l), stats.1.max(h), stats.2 + sm, stats.3 + sq);
                }
                stats
            })
        })
        .collect();
    // SAFETY: every plane of both buffers was written in full (`PlaneScratch::plane` writes
    // every voxel of its plane), and `plane * nz` is within their capacity.
    unsafe {
        data.set_len(plane * nz);
        ids.set_len(plane * nz);
    }
    let n = (plane * nz) as f64;
    let (mut lo, mut hi, mut sum, mut sq) = (f32::INFINITY, f32::NEG_INFINITY, 0.0, 0.0);
    for (a, b, c, d) in stats {
        lo = lo.min(a);
        hi = hi.max(b);
        sum += c;
        sq += d;
    }
    let mean = sum / n;
    let vol = Volume {
        dims,
        data,
        origin: min,
        axes: [[res, 0.0, 0.0], [0.0, res, 0.0], [0.0, 0.0, res]],
        cell: None,
        stats: VolumeStats {
            min: lo,
            max: hi,
            mean: mean as f32,
            rms: (sq / n - mean * mean).max(0.0).sqrt() as f32,
        },
    };
    (vol, ids)
}

/// Grid shape and footprint extents shared by every plane of one density.
struct PlaneGeo {
    nx: usize,
    ny: usize,
    min: [f32; 3],
    res: f32,
    /// Largest footprint depth (z), to find the atoms reaching a plane.
    max_depth: usize,
}

/// A worker's plane buffers, reused across calls: per voxel of the current plane the sum,
/// the largest single contribution and its atom (meaningful where that contribution is > 0).
/// `sum` and `best` are all 0 between planes.
#[derive(Default)]
pub(super) struct PlaneScratch {
    sum: Vec<f32>,
    best: Vec<f32>,
    who: Vec<u32>,
    /// Set while a plane is being filled: a panic there leaves the buffers to be re-zeroed.
    dirty: bool,
}

thread_local! {
    /// Per thread, so repeated surfaces neither allocate nor zero the plane buffers (fresh
    /// buffers of this size per call also upset glibc's heap trimming, costing page faults
    /// on the grids). They keep the largest plane seen, 12 bytes per voxel.
    static PLANE_SCRATCH: std::cell::RefCell<PlaneScratch> = Default::default();
}

impl PlaneScratch {
    /// Buffers of at least `plane` voxels, zero where the plane loop expects it.
    fn ready(&mut self, plane: usize) {
        if self.dirty {
            self.sum.fill(0.0);
            self.best.fill(0.0);
            self.dirty = false;
        }
        if self.sum.len() < plane {
            self.sum.resize(plane, 0.0);
            self.best.resize(plane, 0.0);
            self.who.resize(plane, 0);
        }
    }

    /// [`PlaneScratch::plane`] and, with `STATS`, the plane's statistics, compiled for AVX2 +
    /// FMA when the CPU has them (a `target_feature` function, so that the whole plane loop
    /// inlines into it).
    fn plane_dispatch<const STATS: bool>(
        &mut self,
        d: &DensityPlan,
        z: usize,
        dp: &mut [MaybeUninit<f32>],
        ip: &mut [MaybeUninit<u32>],
    ) -> (f32, f32, f64, f64) {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::wide_vectors() {
            // SAFETY: AVX2 and FMA were detected (`wide_vectors`).
            return unsafe { self.plane_avx2::<STATS>(d, z, dp, ip) };
        }
        let v = self.plane::<false>(d, z, dp, ip);
        if STATS {
            slab_stats(v)
        } else {
            (0.0, 0.0, 0.0, 0.0)
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn plane_avx2<const STATS: bool>(
        &mut self,
        d: &DensityPlan,
        z: usize,
        dp: &mut [MaybeUninit<f32>],
        ip: &mut [MaybeUninit<u32>],
    ) -> (f32, f32, f64, f64) {
        let v = self.plane::<true>(d, z, dp, ip);
        if STATS {
            slab_stats(v)
        } else {
            (0.0, 0.0, 0.0, 0.0)
        }
    }

    /// Writes every voxel of plane `z` (`dp`: its densities, `ip`: its ids) and returns the
    /// densities: the plane's atoms add their rows into the plane buffers (141 KB for adk at
    /// 0.5 Å, so they stay in L2), which are then copied out and cleared in one pass. `WIDE`:
    /// called from the AVX2 build, so the rows use the AVX2 kernel without asking per row.
    #[inline(always)]
    fn plane<'p, const WIDE: bool>(
        &mut self,
        plan: &DensityPlan,
        z: usize,
        dp: &'p mut [MaybeUninit<f32>],
        ip: &mut [MaybeUninit<u32>],
    ) -> &'p [f32] {
        let (fp, tables, positions, rad, g) =
            (&plan.fp, &plan.tables, plan.positions, &plan.rad, &plan.geo);
        let (nx, ny, min, res) = (g.nx, g.ny, g.min, g.res);
        let plane = nx * ny;
        assert!(dp.len() == plane && ip.len() == plane, "one plane");
        self.dirty = true;
        let (sum, best, who) = (
            &mut self.sum[..plane],
            &mut self.best[..plane],
            &mut self.who[..plane],
        );
        let v = &tables.values;
        let first = fp.partition_point(|f| f.lo[2] + g.max_depth <= z);
        for (fi, f) in fp.iter().enumerate().skip(first) {
            if f.lo[2] > z {
                break;
            }
            if f.hi[2] <= z {
                continue;
            }
            let a = f.atom as usize;
            let c = positions[a];
            let r = rad[a];
            let dz = min[2] + z as f32 * res - c[2];
            let (dz2, cut) = (dz * dz, 4.0 * r * r);
            if cut - dz2 < 0.0 {
                continue;
            }
            let t = tables.start[fi];
            let (wx, wy) = (f.hi[0] - f.lo[0], f.hi[1] - f.lo[1]);
            let ez = v[t + 2 * wx + wy + z - f.lo[2]];
            let (fx, gx) = (&v[t..t + wx], &v[t + wx..t + 2 * wx]);
            let fy = &v[t + 2 * wx..t + 2 * wx + wy];
            let x0 = f.lo[0];
            for (y, &ey) in (f.lo[1]..f.hi[1]).zip(fy) {
                let dy = min[1] + y as f32 * res - c[1];
                let rest = cut - dz2 - dy * dy;
                if rest < 0.0 {
                    continue;
                }
                let eyz = ez * ey;
                let dyz2 = dz2 + dy * dy;
                let o = y * nx + x0;
                let (s, b, i) = (
                    &mut sum[o..o + wx],
                    &mut best[o..o + wx],
                    &mut who[o..o + wx],
                );
                add_row::<WIDE>(s, b, i, fx, gx, dyz2, cut, eyz, f.atom);
            }
        }
        // The whole plane copied out and the buffers cleared in one pass. A voxel got an id
        // exactly when some contribution beat the initial 0.
        let out = dp.iter_mut().zip(ip.iter_mut());
        let buf = sum.iter_mut().zip(best.iter_mut());
        for (((d, id), (s, b)), &w) in out.zip(buf).zip(who.iter()) {
            d.write(*s);
            id.write(if *b > 0.0 { w } else { NO_ATOM });
            *s = 0.0;
            *b = 0.0;
        }
        self.dirty = false;
        // SAFETY: the copy-out loop wrote all `nx · ny` voxels, i.e. all of `dp`.
        unsafe { std::slice::from_raw_parts(dp.as_ptr().cast::<f32>(), dp.len()) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_neg_is_within_two_ulp() {
        let mut x = 0.0f32;
        while x > -87.0 {
            let (got, want) = (exp_neg(x), (x as f64).exp());
            let ulp = (want as f32).to_bits().abs_diff(got.to_bits());
            assert!(ulp <= 2, "exp({x}) = {got}, want {want}");
            x -= 0.000_37;
        }
        assert!(exp_neg(-1e9) >= 0.0 && exp_neg(-1e9) < 1e-37);
    }

    #[test]
    fn far_apart_atoms_coarsen_the_grid() {
        let p = GaussianParams {
            resolution: 0.1,
            ..Default::default()
        };
        let far = [[-5000.0, 0.0, 0.0], [5000.0, 0.0, 0.0]];
        let (v, ids) = density_within(&far, &[1.7, 1.7], &p, 1 << 20);
        assert!(v.len() <= 1 << 20 && v.len() == ids.len());
        assert!(v.axes[0][0] > 0.1);
        let (e, _) = gaussian_density(&[], &[], &p);
        assert!(e.is_empty());
    }

    #[test]
    fn matches_the_direct_formula() {
        let pos = [[0.0, 0.0, 0.0], [1.3, 0.4, -0.2], [2.9, 1.1, 0.7]];
        let radii = [1.7, 1.52, 1.8];
        let p = GaussianParams {
            resolution: 0.37,
            ..Default::default()
        };
        let (v, ids) = gaussian_density(&pos, &radii, &p);
        assert_eq!(v.origin[0], -(2.0 * 1.8 + 0.37));
        for (n, &val) in v.data.iter().enumerate() {
            let (i, j, k) = (
                n % v.dims[0],
                n / v.dims[0] % v.dims[1],
                n / (v.dims[0] * v.dims[1]),
            );
            let q = v.voxel_to_cartesian(i as f32, j as f32, k as f32);
            let (mut want, mut best, mut who) = (0.0f32, 0.0f32, NO_ATOM);
            for (a, (c, r)) in pos.iter().zip(radii).enumerate() {
                let d2: f32 = (0..3).map(|t| (q[t] - c[t]).powi(2)).sum();
                if d2 <= 4.0 * r * r {
                    let e = (-1.5 * d2 / (r * r)).exp();
                    want += e;
                    if e > best {
                        best = e;
                        who = a as u32;
                    }
                }
            }
            assert!((val - want).abs() < 1e-4, "voxel {n}: {val} vs {want}");
            if best > 0.01 {
                assert_eq!(ids[n], who, "voxel {n}");
            }
        }
        let direct = VolumeStats::of(&v.data);
        assert!((direct.mean - v.stats.mean).abs() < 1e-5);
        assert!((direct.rms - v.stats.rms).abs() < 1e-4);
        assert_eq!(direct.max, v.stats.max);
    }
}
