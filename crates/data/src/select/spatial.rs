//! A small uniform cell grid answering "is any point within r?" for `within` selections.
//!
//! `ferromol-data` cannot use `ferromol-compute`'s full neighbour grid (that crate depends on
//! this one), and `within` only needs this one query.

/// Points counting-sorted into cubic cells.
pub(crate) struct PointGrid {
    origin: [f32; 3],
    inv_cell: f32,
    dims: [usize; 3],
    starts: Vec<u32>,
    sorted: Vec<[f32; 3]>,
}

impl PointGrid {
    /// Indexes the finite points with cells of at least `cell` Å (grown to keep O(n) cells).
    pub fn new(points: impl Iterator<Item = [f32; 3]>, cell: f32) -> PointGrid {
        let pts: Vec<[f32; 3]> = points.filter(|p| p.iter().all(|v| v.is_finite())).collect();
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for p in &pts {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if pts.is_empty() {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        let extent: Vec<f64> = (0..3).map(|k| (hi[k] - lo[k]) as f64).collect();
        let mut edge = (cell as f64).max(0.5);
        let max_cells = (4 * pts.len()).max(64) as f64;
        while extent
            .iter()
            .map(|e| (e / edge).floor() + 1.0)
            .product::<f64>()
            > max_cells
        {
            edge *= 1.25;
        }
        let dims = [0, 1, 2].map(|k| (extent[k] / edge).floor() as usize + 1);
        let mut grid = PointGrid {
            origin: lo,
            inv_cell: (1.0 / edge) as f32,
            dims,
            starts: vec![0; dims[0] * dims[1] * dims[2] + 1],
            sorted: vec![[0.0; 3]; pts.len()],
        };
        let cells: Vec<usize> = pts.iter().map(|p| grid.linear(grid.coords(*p))).collect();
        for &c in &cells {
            grid.starts[c + 1] += 1;
        }
        for c in 1..grid.starts.len() {
            grid.starts[c] += grid.starts[c - 1];
        }
        let mut fill = grid.starts.clone();
        for (p, &c) in pts.iter().zip(&cells) {
            grid.sorted[fill[c] as usize] = *p;
            fill[c] += 1;
        }
        grid
    }

    fn coords(&self, p: [f32; 3]) -> [usize; 3] {
        [0, 1, 2].map(|k| {
            let f = ((p[k] - self.origin[k]) * self.inv_cell).floor() as i64;
            f.clamp(0, self.dims[k] as i64 - 1) as usize
        })
    }

    fn linear(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Whether any indexed point lies within `r` of `p` (inclusive).
    pub fn any_within(&self, p: [f32; 3], r: f32) -> bool {
        if self.sorted.is_empty() || !p.iter().all(|v| v.is_finite()) {
            return false;
        }
        let r2 = r * r;
        let lo = self.coords([p[0] - r, p[1] - r, p[2] - r]);
        let hi = self.coords([p[0] + r, p[1] + r, p[2] + r]);
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let run = self.starts[row + lo[0]] as usize..self.starts[row + hi[0] + 1] as usize;
                let hit = self.sorted[run].iter().any(|q| {
                    let d = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
                    d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= r2
                });
                if hit {
                    return true;
                }
            }
        }
        false
    }
}
