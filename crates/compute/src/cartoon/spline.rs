//! The backbone curve: a cardinal (Catmull–Rom) spline through per-residue control points and
//! the ribbon frame (tangent, width direction from the carbonyls, thickness direction).

pub(crate) type V3 = [f32; 3];

pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn scale(a: V3, s: f32) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub(crate) fn dot(a: V3, b: V3) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn length(a: V3) -> f32 {
    dot(a, a).sqrt()
}

/// `a / |a|`, or `None` for a (nearly) zero vector.
pub(crate) fn normalize(a: V3) -> Option<V3> {
    let l = length(a);
    (l > 1e-6 && l.is_finite()).then(|| scale(a, 1.0 / l))
}

/// `a + (b - a) t`.
pub(crate) fn lerp(a: V3, b: V3, t: f32) -> V3 {
    add(a, scale(sub(b, a), t))
}

/// Some unit vector perpendicular to the unit vector `t`.
pub(crate) fn any_perpendicular(t: V3) -> V3 {
    let helper = if t[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    normalize(cross(t, helper)).unwrap_or([0.0, 0.0, 1.0])
}

/// A cardinal spline through control points, parameter `u` in `[0, n - 1]` (`u = i` at point i).
pub(crate) struct Curve<'a> {
    /// Control points (at least two).
    pub points: &'a [V3],
    /// Tangent scale: 0.5 is Catmull–Rom.
    pub tension: f32,
}

impl Curve<'_> {
    /// Point `i`, mirrored past the ends so the curve leaves its end points straight.
    fn point(&self, i: isize) -> V3 {
        let n = self.points.len() as isize;
        if i < 0 {
            sub(scale(self.points[0], 2.0), self.points[1])
        } else if i >= n {
            let (a, b) = (self.points[n as usize - 1], self.points[n as usize - 2]);
            sub(scale(a, 2.0), b)
        } else {
            self.points[i as usize]
        }
    }

    /// Position and (unnormalised) derivative at `u`.
    pub fn eval(&self, u: f32) -> (V3, V3) {
        let last = self.points.len() - 2;
        let k = (u.max(0.0).floor() as usize).min(last);
        let f = (u - k as f32).clamp(0.0, 1.0);
        let k = k as isize;
        let (p0, p1, p2, p3) = (
            self.point(k - 1),
            self.point(k),
            self.point(k + 1),
            self.point(k + 2),
        );
        let m1 = scale(sub(p2, p0), self.tension);
        let m2 = scale(sub(p3, p1), self.tension);
        let (f2, f3) = (f * f, f * f * f);
        let h00 = 2.0 * f3 - 3.0 * f2 + 1.0;
        let h10 = f3 - 2.0 * f2 + f;
        let h01 = -2.0 * f3 + 3.0 * f2;
        let h11 = f3 - f2;
        let d00 = 6.0 * f2 - 6.0 * f;
        let d10 = 3.0 * f2 - 4.0 * f + 1.0;
        let d01 = -6.0 * f2 + 6.0 * f;
        let d11 = 3.0 * f2 - 2.0 * f;
        let mut p = [0.0; 3];
        let mut d = [0.0; 3];
        for c in 0..3 {
            p[c] = h00 * p1[c] + h10 * m1[c] + h01 * p2[c] + h11 * m2[c];
            d[c] = d00 * p1[c] + d10 * m1[c] + d01 * p2[c] + d11 * m2[c];
        }
        (p, d)
    }
}

/// One sample of the ribbon frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Point on the spline.
    pub position: V3,
    /// Unit tangent.
    pub tangent: V3,
    /// Unit width direction (the carbonyl direction made perpendicular to the tangent).
    pub width_dir: V3,
    /// Unit thickness direction, `tangent × width_dir`.
    pub normal: V3,
}

/// Makes per-residue orientation vectors consistent: each is flipped when it turns more than
/// 90° from the previous one, so ribbons do not twist by 180° at every β pleat.
pub(crate) fn flip_consistent(dirs: &mut [Option<V3>]) {
    let mut prev: Option<V3> = None;
    for v in dirs.iter_mut().flatten() {
        if let Some(p) = prev {
            if dot(*v, p) < 0.0 {
                *v = scale(*v, -1.0);
            }
        }
        prev = Some(*v);
    }
}

/// Frames at parameters `us` (ascending) of `curve`, with orientation vectors `dirs` (one per
/// control point, already flipped consistently) interpolated linearly between control points.
pub(crate) fn frames(curve: &Curve, dirs: &[Option<V3>], us: &[f32]) -> Vec<Frame> {
    let mut out = Vec::with_capacity(us.len());
    let mut prev_tangent: Option<V3> = None;
    let mut prev_width: Option<V3> = None;
    let n = curve.points.len();
    for &u in us {
        let (position, d) = curve.eval(u);
        let tangent = normalize(d)
            .or(prev_tangent)
            .or_else(|| normalize(sub(curve.points[n - 1], curve.points[0])))
            .unwrap_or([1.0, 0.0, 0.0]);
        let k = (u.max(0.0).floor() as usize).min(n - 1);
        let f = u - k as f32;
        let wanted = match (dirs[k], dirs.get(k + 1).copied().flatten()) {
            (Some(a), Some(b)) => Some(lerp(a, b, f.clamp(0.0, 1.0))),
            (Some(a), None) => Some(a),
            (None, Some(b)) => Some(b),
            (None, None) => None,
        };
        // Orthogonalise against the tangent; without a usable direction, carry the previous
        // frame along (a discrete parallel transport).
        let ortho = |v: V3| normalize(sub(v, scale(tangent, dot(v, tangent))));
        let width_dir = wanted
            .and_then(ortho)
            .or_else(|| prev_width.and_then(ortho))
            .unwrap_or_else(|| any_perpendicular(tangent));
        let normal = cross(tangent, width_dir);
        prev_tangent = Some(tangent);
        prev_width = Some(width_dir);
        out.push(Frame {
            position,
            tangent,
            width_dir,
            normal,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_interpolates_control_points() {
        let pts = [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [2.0, 0.0, 0.0],
            [3.0, 1.0, 1.0],
        ];
        let c = Curve {
            points: &pts,
            tension: 0.5,
        };
        for (i, p) in pts.iter().enumerate() {
            let (q, _) = c.eval(i as f32);
            assert!(length(sub(*p, q)) < 1e-5, "{i}: {q:?}");
        }
        // The derivative matches a finite difference.
        let (a, _) = c.eval(1.3);
        let (b, _) = c.eval(1.301);
        let (_, d) = c.eval(1.3005);
        let fd = scale(sub(b, a), 1000.0);
        assert!(length(sub(fd, d)) < 1e-2, "{fd:?} vs {d:?}");
    }

    #[test]
    fn frames_are_orthonormal_and_follow_dirs() {
        let pts: Vec<V3> = (0..6).map(|i| [i as f32 * 3.8, 0.0, 0.0]).collect();
        let mut dirs: Vec<Option<V3>> = (0..6)
            .map(|i| Some([0.0, if i % 2 == 0 { 1.0 } else { -1.0 }, 0.1]))
            .collect();
        flip_consistent(&mut dirs);
        let c = Curve {
            points: &pts,
            tension: 0.5,
        };
        let us: Vec<f32> = (0..=40).map(|j| j as f32 * 5.0 / 40.0).collect();
        for f in frames(&c, &dirs, &us) {
            assert!((length(f.tangent) - 1.0).abs() < 1e-5);
            assert!(dot(f.tangent, f.width_dir).abs() < 1e-5);
            assert!(f.width_dir[1] > 0.99, "flipped: {:?}", f.width_dir);
            assert!((length(f.normal) - 1.0).abs() < 1e-5);
        }
    }
}
