//! Signed distance of a point to flattened glyph contours: the exact distance to the nearest
//! edge, positive inside by the nonzero winding rule (TrueType's fill rule).

use super::outline::Contours;

fn segment_distance_sq(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (px, py) = (p[0] - a[0], p[1] - a[1]);
    let len = dx * dx + dy * dy;
    let t = if len > 0.0 {
        ((px * dx + py * dy) / len).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (px - t * dx, py - t * dy);
    ex * ex + ey * ey
}

/// Signed distance (em units) from `p` to the outline; positive inside.
pub fn signed_distance(contours: &Contours, p: [f32; 2]) -> f32 {
    let mut best = f32::INFINITY;
    let mut winding = 0i32;
    for c in contours {
        for (i, &a) in c.iter().enumerate() {
            let b = c[(i + 1) % c.len()];
            best = best.min(segment_distance_sq(p, a, b));
            // Crossings of the ray towards +x, counted with the edge's direction.
            if (a[1] <= p[1]) != (b[1] <= p[1]) {
                let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if x > p[0] {
                    winding += if b[1] > a[1] { 1 } else { -1 };
                }
            }
        }
    }
    let d = best.sqrt();
    if winding != 0 {
        d
    } else {
        -d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_distances() {
        let sq: Contours = vec![vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]];
        assert!((signed_distance(&sq, [0.5, 0.5]) - 0.5).abs() < 1e-6);
        assert!((signed_distance(&sq, [2.0, 0.5]) + 1.0).abs() < 1e-6);
        assert!((signed_distance(&sq, [0.5, 0.9]) - 0.1).abs() < 1e-6);
    }
}
