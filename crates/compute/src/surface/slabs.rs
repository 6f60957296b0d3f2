//! The grid shared by the distance-field surfaces (SES, SAS) and the parallel slab driver that
//! fills it.
//!
//! Work items (atoms, probe positions) each touch a box of grid points. Items are sorted by
//! their first z plane (then by a caller's key within the plane); the grid is cut into
//! z-slabs of fixed thickness and each slab, on its own thread, applies the items overlapping
//! it in that sorted order. No two threads write the
//! same voxel and every voxel sees its items in the same order whatever the thread count, so
//! the field is identical on any number of threads.

use ferromol_data::{Volume, VolumeStats};
use std::mem::MaybeUninit;

use rayon::prelude::*;

use super::density::{ceil, floor, MAX_VOXELS};
use super::density_rows::slab_stats;

/// A regular grid: point `i` along axis `k` lies at `min[k] + i · res`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    pub min: [f32; 3],
    pub res: f32,
    pub dims: [usize; 3],
}

impl Grid {
    /// Mol*'s grid: the atom bounds padded by `pad(res)` on each side, `ceil(extent / res)`
    /// points per axis; the spacing grows by 25 % steps until the grid fits `MAX_VOXELS`.
    pub fn around(lo: [f32; 3], hi: [f32; 3], res: f32, pad: impl Fn(f32) -> f32) -> Grid {
        let mut res = res.max(1e-3);
        let dims_at = |res: f32| -> [f64; 3] {
            let p = pad(res) as f64;
            std::array::from_fn(|k| {
                (((hi[k] - lo[k]) as f64 + 2.0 * p) / res as f64)
                    .ceil()
                    .max(1.0)
            })
        };
        while dims_at(res).iter().product::<f64>() > MAX_VOXELS as f64 {
            res *= 1.25;
        }
        let p = pad(res);
        let d = dims_at(res);
        Grid {
            min: lo.map(|v| v - p),
            res,
            dims: d.map(|v| v as usize),
        }
    }

    /// The same grid with one more point along each axis at the top end: `ceil` may leave the
    /// top border less than a full spacing beyond `hi + pad`, and one more layer keeps a
    /// surface that reaches the padding closed without moving any existing point.
    pub fn with_top_layer(mut self) -> Grid {
        self.dims = self.dims.map(|d| d + 1);
        self
    }

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Coordinate of grid index `i` along axis `k`.
    #[inline]
    pub fn coord(&self, k: usize, i: usize) -> f32 {
        self.min[k] + i as f32 * self.res
    }

    /// Grid indices `lo..hi` along axis `k` whose points lie within `[c - r, c + r]`.
    #[inline]
    pub fn span(&self, k: usize, c: f32, r: f32) -> (usize, usize) {
        let inv = 1.0 / self.res;
        // The cast-based roundings: `f32::floor` is a libm call on the baseline x86-64 target,
        // and this runs once per grid row of every atom and probe.
        let lo = ceil((c - r - self.min[k]) * inv).max(0.0) as usize;
        let hi = floor((c + r - self.min[k]) * inv) + 1.0;
        (
            lo.min(self.dims[k]),
            (hi.max(0.0) as usize).min(self.dims[k]),
        )
    }

    /// The filled grid as a volume with the statistics [`fill`] gathered.
    pub fn into_volume(self, data: Vec<f32>, stats: SlabStats) -> Volume {
        let n = data.len() as f64;
        let mean = if n > 0.0 { stats.2 / n } else { 0.0 };
        let stats = if data.is_empty() {
            VolumeStats::default()
        } else {
            VolumeStats {
                min: stats.0,
                max: stats.1,
                mean: mean as f32,
                rms: (stats.3 / n - mean * mean).max(0.0).sqrt() as f32,
            }
        };
        Volume {
            dims: self.dims,
            data,
            origin: self.min,
            axes: [
                [self.res, 0.0, 0.0],
                [0.0, self.res, 0.0],
                [0.0, 0.0, self.res],
            ],
            cell: None,
            stats,
        }
    }
}

/// One slab of the grid handed to an item: planes `z0..z1`, with the field and ids of those
/// planes only (index `x + nx · (y + ny · (z - z0))`).
pub(crate) struct Slab<'a> {
    pub z0: usize,
    pub z1: usize,
    pub data: &'a mut [f32],
    pub ids: &'a mut [u32],
}

/// (min, max, sum, sum of squares) of a field's values.
pub(crate) type SlabStats = (f32, f32, f64, f64);

/// The work one item does on one slab. A trait with an `#[inline(always)]` method instead of
/// a closure: a closure's body, called from both the baseline and the AVX2 copy of the slab
/// loop, was too large for LLVM to inline into the `target_feature` function, so it ran as
/// baseline code.
pub(crate) trait SlabOp<T>: Sync {
    /// Applies `item` to the planes of `slab`.
    fn apply(&self, item: &T, slab: &mut Slab);

    /// Last pass over the slab's values once every item was applied (while they are still in
    /// cache), before their statistics are taken.
    #[inline(always)]
    fn finish(&self, _slab: &mut Slab) {}
}

/// Applies `op` for every item whose z range (half-open) overlaps the slab, slabs in
/// parallel, then `op.finish`. `z_range(item)` gives the range and a grid row `y` (`< ny`):
/// items are visited by first plane, then row, then in the order given (an order that does
/// not depend on the thread count; by row so that consecutive items of a slab touch
/// neighbouring rows, which stay in L1). Returns the
/// statistics of the finished values (gathered per slab of fixed thickness and combined in
/// order, so they too do not depend on the thread count).
pub(crate) fn fill<T: Sync + Send + Copy>(
    grid: &Grid,
    items: &[T],
    z_range: impl Fn(&T) -> (usize, usize, usize) + Sync,
    data: &mut [f32],
    ids: &mut [u32],
    op: &impl SlabOp<T>,
) -> SlabStats {
    let [nx, ny, nz] = grid.dims;
    let plane = nx * ny;
    // Bucketed by first plane and row (a counting sort: stable, so ties keep the given order,
    // which fixes each voxel's update order) so that a slab finds its items by binary
    // search; the items are copied in that order, so that a slab reads them in sequence (in
    // the caller's order, the SES's 1.2 MB of samples were read at random on every visit).
    let mut count = vec![0u32; nz * ny + 1];
    let ranges: Vec<(u32, u32, usize)> = items
        .iter()
        .map(|t| {
            let (a, b, y) = z_range(t);
            let (a, b) = (a.min(nz), b.min(nz));
            let bucket = a * ny + y.min(ny - 1);
            if a < b {
                count[bucket] += 1;
            }
            (a as u32, b as u32, bucket)
        })
        .collect();
    let mut at = 0u32;
    for c in count.iter_mut() {
        (*c, at) = (at, at + *c);
    }
    let mut order: Vec<MaybeUninit<(u32, u32, T)>> = Vec::with_capacity(at as usize);
    order.resize_with(at as usize, MaybeUninit::uninit);
    for (item, &(a, b, bucket)) in items.iter().zip(&ranges) {
        if a < b {
            let slot = &mut count[bucket];
            order[*slot as usize].write((a, b, *item));
            *slot += 1;
        }
    }
    // SAFETY: every slot of `0..at` was written exactly once above: bucket `k`'s slots start
    // at the number of counted items in buckets below `k`, and each counted item takes the
    // next slot of its own bucket, `at` items in all.
    let order: Vec<(u32, u32, T)> = order
        .into_iter()
        .map(|o| unsafe { o.assume_init() })
        .collect();
    let depth = order.iter().map(|o| o.1 - o.0).max().unwrap_or(0) as usize;
    // Fixed thickness (not per thread count) keeps results independent of the pool size.
    let slab = 4usize.max(nz.div_ceil(64)).min(nz.max(1));
    let stats: Vec<SlabStats> = data
        .par_chunks_mut(slab * plane)
        .zip(ids.par_chunks_mut(slab * plane))
        .enumerate()
        .map(|(s, (d, i))| {
            let z0 = s * slab;
            let z1 = (z0 + slab).min(nz);
            let first = order.partition_point(|o| o.0 as usize + depth <= z0);
            let mut view = Slab {
                z0,
                z1,
                data: d,
                ids: i,
            };
            let order = &order[first..];
            #[cfg(target_arch = "x86_64")]
            if crate::simd::wide_vectors() {
                // SAFETY: AVX2 and FMA were detected (`wide_vectors`).
                return unsafe { run_avx2(order, &mut view, op) };
            }
            run(order, &mut view, op)
        })
        .collect();
    stats
        .into_iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY, 0.0, 0.0), |s, t| {
            (s.0.min(t.0), s.1.max(t.1), s.2 + t.2, s.3 + t.3)
        })
}

/// One slab's items in order (`order`: first plane, end plane, item), its finishing pass and
/// its statistics.
#[inline(always)]
fn run<T>(order: &[(u32, u32, T)], view: &mut Slab, op: &impl SlabOp<T>) -> SlabStats {
    for (a, b, item) in order {
        let (a, b) = (*a, *b);
        if a as usize >= view.z1 {
            break;
        }
        if (b as usize) <= view.z0 {
            continue;
        }
        op.apply(item, view);
    }
    op.finish(view);
    slab_stats(view.data)
}

/// [`run`] compiled for AVX2 + FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2<T>(order: &[(u32, u32, T)], view: &mut Slab, op: &impl SlabOp<T>) -> SlabStats {
    run(order, view, op)
}
