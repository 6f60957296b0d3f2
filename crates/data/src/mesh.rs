//! Triangle meshes: surfaces, imported models, any representation's geometry for export.

/// An indexed triangle mesh with optional per-vertex normals, group ids and colours.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions in Å.
    pub positions: Vec<[f32; 3]>,
    /// Per-vertex unit normals, if known.
    pub normals: Option<Vec<[f32; 3]>>,
    /// Triangles as vertex index triples, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Per-vertex group id (atom, residue, …) for picking and styling.
    pub groups: Option<Vec<u32>>,
    /// Per-vertex RGBA colour, if the source has one.
    pub colors: Option<Vec<[u8; 4]>>,
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Whether every index points at a vertex and every per-vertex column has one entry per vertex.
    pub fn is_consistent(&self) -> bool {
        let n = self.positions.len();
        self.triangles.iter().flatten().all(|&i| (i as usize) < n)
            && self.normals.as_ref().is_none_or(|v| v.len() == n)
            && self.groups.as_ref().is_none_or(|v| v.len() == n)
            && self.colors.as_ref().is_none_or(|v| v.len() == n)
    }

    /// Area-weighted vertex normals from the triangles (replacing any present).
    pub fn compute_normals(&mut self) {
        let mut acc = vec![[0.0f32; 3]; self.positions.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            // The cross product's length is twice the area: larger triangles weigh more.
            let n = cross(sub(b, a), sub(c, a));
            for &i in t {
                for k in 0..3 {
                    acc[i as usize][k] += n[k];
                }
            }
        }
        for n in &mut acc {
            let len = dot(*n, *n).sqrt();
            if len > 0.0 {
                *n = n.map(|v| v / len);
            }
        }
        self.normals = Some(acc);
    }

    /// Total surface area in Å².
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                let n = cross(sub(b, a), sub(c, a));
                0.5 * (dot(n, n) as f64).sqrt()
            })
            .sum()
    }

    /// Enclosed volume in Å³ (divergence theorem; meaningful for closed, outward-oriented meshes).
    pub fn enclosed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize].map(f64::from));
                let cx = [
                    b[1] * c[2] - b[2] * c[1],
                    b[2] * c[0] - b[0] * c[2],
                    b[0] * c[1] - b[1] * c[0],
                ];
                (a[0] * cx[0] + a[1] * cx[1] + a[2] * cx[2]) / 6.0
            })
            .sum()
    }

    /// Axis-aligned bounds of the vertices.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        crate::structure::bounds_of(&self.positions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube with outward-facing triangles.
    fn cube() -> Mesh {
        let p = |x: f32, y: f32, z: f32| [x, y, z];
        let positions = vec![
            p(0., 0., 0.),
            p(1., 0., 0.),
            p(1., 1., 0.),
            p(0., 1., 0.),
            p(0., 0., 1.),
            p(1., 0., 1.),
            p(1., 1., 1.),
            p(0., 1., 1.),
        ];
        let q = |a, b, c, d| [[a, b, c], [a, c, d]];
        let triangles = [
            q(0, 3, 2, 1),
            q(4, 5, 6, 7),
            q(0, 1, 5, 4),
            q(2, 3, 7, 6),
            q(1, 2, 6, 5),
            q(0, 4, 7, 3),
        ]
        .concat();
        Mesh {
            positions,
            triangles,
            ..Mesh::default()
        }
    }

    #[test]
    fn cube_measures() {
        let mut m = cube();
        assert!(m.is_consistent());
        assert!((m.area() - 6.0).abs() < 1e-9);
        assert!((m.enclosed_volume() - 1.0).abs() < 1e-9);
        m.compute_normals();
        let n = m.normals.as_ref().unwrap()[6];
        // The corner (1,1,1) normal points outward and is unit length (its exact direction
        // depends on how the faces were split into triangles).
        assert!(
            n.iter().all(|v| *v > 0.2),
            "corner normal points outward: {n:?}"
        );
        assert!((dot(n, n) - 1.0).abs() < 1e-5);
    }
}
