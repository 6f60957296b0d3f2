//! Uniform cell-list neighbour grid: fixed-radius queries, k nearest neighbours and all pairs.
//!
//! Points are counting-sorted by cell (x fastest), so that one row of cells is one contiguous run
//! of the sorted arrays: a query walks a few contiguous slices instead of chasing per-cell lists.

use rayon::prelude::*;

/// Above this many points the all-pairs search runs in parallel.
const PARALLEL_MIN_POINTS: usize = 4096;

/// A cell-list spatial index over a fixed set of points.
///
/// ```
/// use ferromol_compute::NeighbourGrid;
/// let pts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [5.0, 0.0, 0.0]];
/// let grid = NeighbourGrid::new(&pts, 2.0);
/// assert_eq!(grid.within([0.2, 0.0, 0.0], 1.5), vec![0, 1]);
/// assert_eq!(grid.k_nearest([4.0, 0.0, 0.0], 1)[0].0, 2);
/// assert_eq!(grid.pairs_within_map(1.5, |i, j, _| Some((i, j))), vec![(0, 1)]);
/// ```
#[derive(Debug, Clone)]
pub struct NeighbourGrid {
    origin: [f32; 3],
    cell: f32,
    inv_cell: f32,
    dims: [usize; 3],
    /// `starts[c]..starts[c + 1]` is the run of sorted points in cell `c`.
    starts: Vec<u32>,
    /// Point coordinates in cell order.
    sorted: Vec<[f32; 3]>,
    /// Original index of each sorted point.
    indices: Vec<u32>,
    /// Bounds of the finite points (`lo`, `hi`).
    bounds: ([f32; 3], [f32; 3]),
}

impl NeighbourGrid {
    /// Builds the grid in O(n) with cubic cells of edge `cell` Å (enlarged when it would make
    /// absurdly many cells); queries are cheapest when `cell` is at least the query radius.
    pub fn new(points: &[[f32; 3]], cell: f32) -> NeighbourGrid {
        let n = points.len();
        assert!(
            n < u32::MAX as usize,
            "NeighbourGrid holds at most 2^32 - 1 points"
        );
        let bounds = finite_bounds(points);
        let (lo, hi) = bounds;
        let extent = [
            (hi[0] - lo[0]) as f64,
            (hi[1] - lo[1]) as f64,
            (hi[2] - lo[2]) as f64,
        ];
        let mut edge = if cell.is_finite() && cell > 0.0 {
            cell as f64
        } else {
            extent.iter().cloned().fold(1.0, f64::max)
        };
        // Cap the cell count near the point count so memory stays O(n) whatever `cell` says.
        let max_cells = (4 * n).max(64) as f64;
        loop {
            let count: f64 = extent.iter().map(|e| (e / edge).floor() + 1.0).product();
            if count <= max_cells {
                break;
            }
            edge *= (count / max_cells).cbrt().max(1.01);
        }
        let dims = [
            ((extent[0] / edge).floor() as usize) + 1,
            ((extent[1] / edge).floor() as usize) + 1,
            ((extent[2] / edge).floor() as usize) + 1,
        ];
        let cell = edge as f32;
        let mut grid = NeighbourGrid {
            origin: lo,
            cell,
            inv_cell: 1.0 / cell,
            dims,
            starts: Vec::new(),
            sorted: Vec::new(),
            indices: Vec::new(),
            bounds,
        };
        let ncells = dims[0] * dims[1] * dims[2];
        let cell_of: Vec<u32> = points
            .iter()
            .map(|p| grid.linear(grid.cell_coords(*p)) as u32)
            .collect();
        let mut starts = vec![0u32; ncells + 1];
        for &c in &cell_of {
            starts[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            starts[c + 1] += starts[c];
        }
        let mut fill = starts.clone();
        let mut sorted = vec![[0.0f32; 3]; n];
        let mut indices = vec![0u32; n];
        for (i, &c) in cell_of.iter().enumerate() {
            let slot = fill[c as usize] as usize;
            fill[c as usize] += 1;
            sorted[slot] = points[i];
            indices[slot] = i as u32;
        }
        grid.starts = starts;
        grid.sorted = sorted;
        grid.indices = indices;
        grid
    }

    /// Number of indexed points.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether the grid indexes no points.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Cell edge actually used, in Å (may exceed the requested one).
    pub fn cell_size(&self) -> f32 {
        self.cell
    }

    /// Cell counts along x, y and z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Integer cell coordinates of a position, clamped into the grid (NaN lands in cell 0).
    fn cell_coords(&self, p: [f32; 3]) -> [usize; 3] {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let f = ((p[k] - self.origin[k]) * self.inv_cell).floor();
            // `as` saturates (NaN → 0), the clamp keeps far-away positions on the border cells.
            c[k] = (f as i64).clamp(0, self.dims[k] as i64 - 1) as usize;
        }
        c
    }

    fn linear(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Calls `f(index, squared distance)` for every point within `radius` of `point` (inclusive).
    pub fn for_each_within<F: FnMut(u32, f32)>(&self, point: [f32; 3], radius: f32, mut f: F) {
        if self.is_empty() || radius.is_nan() || radius < 0.0 {
            return;
        }
        let r2 = radius * radius;
        let lo = self.cell_coords([point[0] - radius, point[1] - radius, point[2] - radius]);
        let hi = self.cell_coords([point[0] + radius, point[1] + radius, point[2] + radius]);
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let start = self.starts[row + lo[0]] as usize;
                let end = self.starts[row + hi[0] + 1] as usize;
                for s in start..end {
                    let d2 = dist2(self.sorted[s], point);
                    if d2 <= r2 {
                        f(self.indices[s], d2);
                    }
                }
            }
        }
    }

    /// Indices of all points within `radius` of `point`, in ascending index order.
    pub fn within(&self, point: [f32; 3], radius: f32) -> Vec<u32> {
        let mut out = Vec::new();
        self.for_each_within(point, radius, |i, _| out.push(i));
        out.sort_unstable();
        out
    }

    /// Whether any point lies within `radius` of `point` (stops at the first one found).
    pub fn any_within(&self, point: [f32; 3], radius: f32) -> bool {
        if self.is_empty() || radius.is_nan() || radius < 0.0 {
            return false;
        }
        let r2 = radius * radius;
        let lo = self.cell_coords([point[0] - radius, point[1] - radius, point[2] - radius]);
        let hi = self.cell_coords([point[0] + radius, point[1] + radius, point[2] + radius]);
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let start = self.starts[row + lo[0]] as usize;
                let end = self.starts[row + hi[0] + 1] as usize;
                if self.sorted[start..end]
                    .iter()
                    .any(|q| dist2(*q, point) <= r2)
                {
                    return true;
                }
            }
        }
        false
    }

    /// The `k` points nearest to `point` as `(index, squared distance)`, nearest first (ties by
    /// index); fewer when the grid holds fewer finite points.
    pub fn k_nearest(&self, point: [f32; 3], k: usize) -> Vec<(u32, f32)> {
        if k == 0 || self.is_empty() || !point.iter().all(|v| v.is_finite()) {
            return Vec::new();
        }
        let (lo, hi) = self.bounds;
        // Distance to the farthest bounding-box corner: a radius that covers every point.
        let cover = (0..3)
            .map(|a| {
                let d = (point[a] - lo[a]).abs().max((point[a] - hi[a]).abs());
                d * d
            })
            .sum::<f32>()
            .sqrt();
        let mut radius = self.cell;
        let mut found: Vec<(u32, f32)> = Vec::new();
        loop {
            found.clear();
            self.for_each_within(point, radius, |i, d2| found.push((i, d2)));
            if found.len() >= k || radius >= cover {
                break;
            }
            radius *= 2.0;
        }
        // Every point closer than `radius` is in `found`, so its k smallest are the answer.
        found.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        found.truncate(k);
        found
    }

    /// Calls `f(i, j, squared distance)` with `i < j` for every pair of points closer than or at
    /// `cutoff`, from several threads at once for large grids (each pair exactly once).
    pub fn pairs_within<F>(&self, cutoff: f32, f: F)
    where
        F: Fn(u32, u32, f32) + Sync + Send,
    {
        let visit = |c: usize| self.pairs_in_cell(c, cutoff, &mut |i, j, d2| f(i, j, d2));
        let ncells = self.starts.len().saturating_sub(1);
        if self.len() >= PARALLEL_MIN_POINTS {
            (0..ncells).into_par_iter().with_min_len(64).for_each(visit);
        } else {
            (0..ncells).for_each(visit);
        }
    }

    /// Collects `f(i, j, squared distance)` over all pairs within `cutoff` (as in
    /// [`pairs_within`](Self::pairs_within)), keeping the `Some` results in a deterministic order.
    pub fn pairs_within_map<T, F>(&self, cutoff: f32, f: F) -> Vec<T>
    where
        T: Send,
        F: Fn(u32, u32, f32) -> Option<T> + Sync + Send,
    {
        let ncells = self.starts.len().saturating_sub(1);
        let visit = |mut acc: Vec<T>, c: usize| {
            self.pairs_in_cell(c, cutoff, &mut |i, j, d2| {
                if let Some(t) = f(i, j, d2) {
                    acc.push(t);
                }
            });
            acc
        };
        if self.len() >= PARALLEL_MIN_POINTS {
            (0..ncells)
                .into_par_iter()
                .with_min_len(64)
                .fold(Vec::new, visit)
                .reduce(Vec::new, |mut a, mut b| {
                    a.append(&mut b);
                    a
                })
        } else {
            (0..ncells).fold(Vec::new(), visit)
        }
    }

    /// Visits the pairs whose lower-cell member lies in cell `c` (half stencil, so each pair once).
    fn pairs_in_cell(&self, c: usize, cutoff: f32, f: &mut dyn FnMut(u32, u32, f32)) {
        if cutoff.is_nan() || cutoff < 0.0 {
            return;
        }
        let (a0, a1) = (self.starts[c] as usize, self.starts[c + 1] as usize);
        if a0 == a1 {
            return;
        }
        let r2 = cutoff * cutoff;
        let reach = ((cutoff * self.inv_cell).ceil() as i64).max(1);
        let [dx, dy, dz] = self.dims;
        let cx = c % dx;
        let cy = (c / dx) % dy;
        let cz = c / (dx * dy);
        let emit = |s: usize, t: usize, f: &mut dyn FnMut(u32, u32, f32)| {
            let d2 = dist2(self.sorted[s], self.sorted[t]);
            if d2 <= r2 {
                let (i, j) = (self.indices[s], self.indices[t]);
                if i < j {
                    f(i, j, d2)
                } else {
                    f(j, i, d2)
                }
            }
        };
        // Same cell: each unordered pair once.
        for s in a0..a1 {
            for t in s + 1..a1 {
                emit(s, t, f);
            }
        }
        let z_hi = (cz as i64 + reach).min(dz as i64 - 1) as usize;
        let y_lo = (cy as i64 - reach).max(0) as usize;
        let y_hi = (cy as i64 + reach).min(dy as i64 - 1) as usize;
        let x_lo = (cx as i64 - reach).max(0) as usize;
        let x_hi = (cx as i64 + reach).min(dx as i64 - 1) as usize;
        for z in cz..=z_hi {
            for y in y_lo..=y_hi {
                // Rows before this cell's row belong to cells with a smaller linear index.
                if z == cz && y < cy {
                    continue;
                }
                let row = (z * dy + y) * dx;
                let first_x = if z == cz && y == cy { cx + 1 } else { x_lo };
                if first_x > x_hi {
                    continue;
                }
                let t0 = self.starts[row + first_x] as usize;
                let t1 = self.starts[row + x_hi + 1] as usize;
                for s in a0..a1 {
                    for t in t0..t1 {
                        emit(s, t, f);
                    }
                }
            }
        }
    }
}

/// Squared Euclidean distance.
#[inline]
fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}

/// Bounds of the finite points, or a unit box at the origin when there are none.
fn finite_bounds(points: &[[f32; 3]]) -> ([f32; 3], [f32; 3]) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in points.iter().filter(|p| p.iter().all(|v| v.is_finite())) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if lo[0] > hi[0] {
        ([0.0; 3], [0.0; 3])
    } else {
        (lo, hi)
    }
}
