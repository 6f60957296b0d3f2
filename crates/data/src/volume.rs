//! Volumetric data on a regular (possibly skewed) grid: densities, potentials, orbitals.

use crate::structure::UnitCell;

/// Summary statistics of a volume's values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VolumeStats {
    /// Smallest value.
    pub min: f32,
    /// Largest value.
    pub max: f32,
    /// Arithmetic mean.
    pub mean: f32,
    /// Root-mean-square deviation from the mean (the "sigma" of density maps).
    pub rms: f32,
}

impl VolumeStats {
    /// Computes statistics of a value list (all zero when empty); accumulates in f64 for accuracy.
    pub fn of(values: &[f32]) -> VolumeStats {
        if values.is_empty() {
            return VolumeStats::default();
        }
        let mut min = f32::INFINITY;
        let mut max = f32::NEG_INFINITY;
        let mut sum = 0.0f64;
        for &v in values {
            min = min.min(v);
            max = max.max(v);
            sum += v as f64;
        }
        let n = values.len() as f64;
        let mean = sum / n;
        let mut sq = 0.0f64;
        for &v in values {
            let d = v as f64 - mean;
            sq += d * d;
        }
        VolumeStats {
            min,
            max,
            mean: mean as f32,
            rms: (sq / n).sqrt() as f32,
        }
    }
}

/// A scalar field sampled on a grid, with x the fastest-varying index.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Volume {
    /// Number of samples along the three grid axes.
    pub dims: [usize; 3],
    /// Values, `data[i + dims[0] * (j + dims[1] * k)]`.
    pub data: Vec<f32>,
    /// Cartesian position in Å of sample (0, 0, 0).
    pub origin: [f32; 3],
    /// Cartesian step in Å for one voxel along each grid axis (rows: i, j, k), so skewed cells work.
    pub axes: [[f32; 3]; 3],
    /// Crystallographic unit cell, if the file gives one.
    pub cell: Option<UnitCell>,
    /// Statistics of `data`.
    pub stats: VolumeStats,
}

impl Volume {
    /// Number of samples (`dims` product).
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Whether the volume holds no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Recomputes `stats` from `data`.
    pub fn compute_stats(&mut self) {
        self.stats = VolumeStats::of(&self.data);
    }

    /// Linear index of a voxel, or `None` when outside the grid.
    pub fn index(&self, i: usize, j: usize, k: usize) -> Option<usize> {
        (i < self.dims[0] && j < self.dims[1] && k < self.dims[2])
            .then(|| i + self.dims[0] * (j + self.dims[1] * k))
    }

    /// Value at a voxel, or `None` when outside the grid.
    pub fn get(&self, i: usize, j: usize, k: usize) -> Option<f32> {
        self.index(i, j, k).and_then(|n| self.data.get(n).copied())
    }

    /// Cartesian position in Å of voxel (i, j, k) (fractional indices allowed).
    pub fn voxel_to_cartesian(&self, i: f32, j: f32, k: f32) -> [f32; 3] {
        let mut p = self.origin;
        for (c, p) in p.iter_mut().enumerate() {
            *p += i * self.axes[0][c] + j * self.axes[1][c] + k * self.axes[2][c];
        }
        p
    }

    /// Whether the grid axes are parallel to x, y and z.
    pub fn is_orthogonal(&self) -> bool {
        let a = &self.axes;
        let tol = 1e-6 * (a[0][0].abs() + a[1][1].abs() + a[2][2].abs()).max(1e-30);
        [a[0][1], a[0][2], a[1][0], a[1][2], a[2][0], a[2][1]]
            .iter()
            .all(|v| v.abs() <= tol)
    }
}

/// Cartesian cell vectors (rows a, b, c) from lengths and angles in degrees, a along x, b in the xy plane.
pub fn cell_vectors(lengths: [f32; 3], angles_deg: [f32; 3]) -> [[f32; 3]; 3] {
    let [a, b, c] = lengths.map(|v| v as f64);
    let [al, be, ga] = angles_deg.map(|v| (v as f64).to_radians());
    // Exact 90° must give exact zeros, otherwise orthogonal maps look skewed by 1e-17.
    let cos = |x: f64, deg: f32| if deg == 90.0 { 0.0 } else { x.cos() };
    let (ca, cb, cg) = (
        cos(al, angles_deg[0]),
        cos(be, angles_deg[1]),
        cos(ga, angles_deg[2]),
    );
    let sg = if angles_deg[2] == 90.0 { 1.0 } else { ga.sin() };
    let cx = c * cb;
    let cy = if sg.abs() > 1e-12 {
        c * (ca - cb * cg) / sg
    } else {
        0.0
    };
    let cz = (c * c - cx * cx - cy * cy).max(0.0).sqrt();
    [
        [a as f32, 0.0, 0.0],
        [(b * cg) as f32, (b * sg) as f32, 0.0],
        [cx as f32, cy as f32, cz as f32],
    ]
}

/// Lengths and angles of a cell given by its vectors.
pub fn cell_from_vectors(m: &[[f32; 3]; 3]) -> UnitCell {
    let len = |v: &[f32; 3]| (v[0] as f64).hypot(v[1] as f64).hypot(v[2] as f64);
    let dot = |a: &[f32; 3], b: &[f32; 3]| {
        a[0] as f64 * b[0] as f64 + a[1] as f64 * b[1] as f64 + a[2] as f64 * b[2] as f64
    };
    let l = [len(&m[0]), len(&m[1]), len(&m[2])];
    let ang = |i: usize, j: usize| {
        if l[i] == 0.0 || l[j] == 0.0 {
            90.0
        } else {
            (dot(&m[i], &m[j]) / (l[i] * l[j]))
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees()
        }
    };
    UnitCell {
        lengths: l.map(|v| v as f32),
        angles: [ang(1, 2) as f32, ang(0, 2) as f32, ang(0, 1) as f32],
        space_group: String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_and_mapping() {
        let mut v = Volume {
            dims: [2, 2, 1],
            data: vec![1.0, 2.0, 3.0, 4.0],
            origin: [1.0, 0.0, 0.0],
            axes: [[0.5, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]],
            ..Default::default()
        };
        v.compute_stats();
        assert_eq!(v.stats.min, 1.0);
        assert_eq!(v.stats.max, 4.0);
        assert_eq!(v.stats.mean, 2.5);
        assert!((v.stats.rms - 1.118034).abs() < 1e-5);
        assert_eq!(v.voxel_to_cartesian(1.0, 1.0, 0.0), [1.5, 2.0, 0.0]);
        assert_eq!(v.get(1, 1, 0), Some(4.0));
        assert_eq!(v.get(2, 0, 0), None);
        assert!(v.is_orthogonal());
    }

    #[test]
    fn hexagonal_cell() {
        let m = cell_vectors([2.0, 2.0, 3.0], [90.0, 90.0, 120.0]);
        assert!((m[1][0] + 1.0).abs() < 1e-6);
        assert!((m[1][1] - 3f32.sqrt()).abs() < 1e-6);
        assert_eq!(m[2], [0.0, 0.0, 3.0]);
        let c = cell_from_vectors(&m);
        assert!((c.angles[2] - 120.0).abs() < 1e-4 && (c.lengths[2] - 3.0).abs() < 1e-6);
    }
}
