//! Principal axes of a point cloud, for orienting the camera the way Mol* does on load.

/// The centroid and the unit principal axes of `points`, sorted by decreasing variance
/// (`axes[0]` along the largest extent). `None` for fewer than one point.
pub fn principal_axes(points: &[[f32; 3]]) -> Option<([f32; 3], [[f32; 3]; 3])> {
    if points.is_empty() {
        return None;
    }
    let n = points.len() as f64;
    let mut c = [0.0f64; 3];
    for p in points {
        for k in 0..3 {
            c[k] += p[k] as f64;
        }
    }
    c = c.map(|v| v / n);
    let mut m = [[0.0f64; 3]; 3];
    for p in points {
        let d = [p[0] as f64 - c[0], p[1] as f64 - c[1], p[2] as f64 - c[2]];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += d[i] * d[j];
            }
        }
    }
    let (values, vectors) = jacobi_eigen(m);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let axis = |k: usize| {
        [
            vectors[0][k] as f32,
            vectors[1][k] as f32,
            vectors[2][k] as f32,
        ]
    };
    let mut axes = [axis(order[0]), axis(order[1]), axis(order[2])];
    // A right-handed frame, so the view is never mirrored.
    let c2 = [
        axes[0][1] * axes[1][2] - axes[0][2] * axes[1][1],
        axes[0][2] * axes[1][0] - axes[0][0] * axes[1][2],
        axes[0][0] * axes[1][1] - axes[0][1] * axes[1][0],
    ];
    axes[2] = c2;
    Some((c.map(|v| v as f32), axes))
}

/// Eigenvalues and eigenvectors (as columns) of a symmetric 3×3 matrix, by cyclic Jacobi.
fn jacobi_eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off < 1e-12 * (a[0][0].abs() + a[1][1].abs() + a[2][2].abs() + 1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let cs = 1.0 / (t * t + 1.0).sqrt();
            let sn = t * cs;
            // Rotate columns p and q, then rows p and q (A' = Jᵀ A J).
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = cs * akp - sn * akq;
                row[q] = sn * akp + cs * akq;
            }
            let (row_p, row_q) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = cs * row_p[k] - sn * row_q[k];
                a[q][k] = sn * row_p[k] + cs * row_q[k];
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = cs * vp - sn * vq;
                row[q] = sn * vp + cs * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_of_an_elongated_cloud() {
        // A cigar along (1,1,0)/√2, flatter along z.
        let mut pts = Vec::new();
        for i in -20..=20 {
            for j in -3..=3 {
                for k in -1..=1 {
                    let (a, b, c) = (i as f32, j as f32, k as f32 * 0.5);
                    pts.push([(a - b) / 2f32.sqrt() + 5.0, (a + b) / 2f32.sqrt(), c - 2.0]);
                }
            }
        }
        let (c, axes) = principal_axes(&pts).unwrap();
        assert!((c[0] - 5.0).abs() < 1e-3 && (c[2] + 2.0).abs() < 1e-3);
        let s = 1.0 / 2f32.sqrt();
        assert!((axes[0][0].abs() - s).abs() < 1e-3 && (axes[0][1].abs() - s).abs() < 1e-3);
        assert!(
            axes[2][2].abs() > 0.999,
            "smallest extent along z: {axes:?}"
        );
        let cross_z = axes[0][0] * axes[1][1] - axes[0][1] * axes[1][0];
        assert!((cross_z - axes[2][2]).abs() < 1e-3, "right-handed");
    }
}
