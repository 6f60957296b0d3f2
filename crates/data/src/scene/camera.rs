//! The scene camera: where it is, how it projects, and the interactions a viewer needs.

use super::math::{self, Mat4};
use super::Aabb;

/// How the camera projects the view volume onto the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Projection {
    /// A pinhole camera with vertical field of view `fov_y_deg`.
    #[default]
    Perspective,
    /// Parallel projection; the visible height equals the perspective one at the target distance.
    Orthographic,
}

/// A look-at camera with a perspective or orthographic projection (right-handed, y up).
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Eye position in world space.
    pub position: [f32; 3],
    /// The point looked at (orbit centre).
    pub target: [f32; 3],
    /// Approximate up direction.
    pub up: [f32; 3],
    /// Vertical field of view in degrees (also sets the orthographic extent).
    pub fov_y_deg: f32,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Near clipping distance (> 0).
    pub near: f32,
    /// Far clipping distance (> near).
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Self {
        // Mol*'s default field of view is 45°.
        Camera {
            position: [0.0, 0.0, 10.0],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov_y_deg: 45.0,
            projection: Projection::Perspective,
            near: 0.1,
            far: 100.0,
        }
    }
}

impl Camera {
    /// A perspective camera at `position` looking at `target`.
    pub fn look_at(position: [f32; 3], target: [f32; 3], up: [f32; 3]) -> Camera {
        let d = math::length(math::sub(target, position)).max(1e-3);
        Camera {
            position,
            target,
            up,
            near: d * 0.01,
            far: d * 10.0,
            ..Camera::default()
        }
    }

    /// Distance from the eye to the target.
    pub fn distance(&self) -> f32 {
        math::length(math::sub(self.target, self.position))
    }

    /// The unit vector from the eye towards the target.
    pub fn forward(&self) -> [f32; 3] {
        math::normalize(math::sub(self.target, self.position))
    }

    /// The unit right vector of the view.
    pub fn right(&self) -> [f32; 3] {
        math::normalize(math::cross(self.forward(), self.up))
    }

    /// The world-to-view matrix.
    pub fn view_matrix(&self) -> Mat4 {
        math::look_at_rh(self.position, self.target, self.up)
    }

    /// Half the visible height at the target distance (the orthographic half-extent).
    pub fn half_height_at_target(&self) -> f32 {
        self.distance() * (0.5 * self.fov_y_deg.to_radians()).tan()
    }

    /// The view-to-clip matrix for an image of aspect `width / height` (depth in `[0, 1]`).
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective => {
                math::perspective_rh(self.fov_y_deg.to_radians(), aspect, self.near, self.far)
            }
            Projection::Orthographic => {
                let h = self.half_height_at_target();
                let w = h * aspect;
                math::orthographic_rh(-w, w, -h, h, self.near, self.far)
            }
        }
    }

    /// Rotates the eye about the target: `dx` radians about `up`, `dy` radians about the right axis.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        let offset = math::sub(self.position, self.target);
        let yaw = math::rotation(self.up, -dx);
        let right = self.right();
        let pitch = math::rotation(right, -dy);
        let m = math::mul(&pitch, &yaw);
        let new_offset = math::transform_vector(&m, offset);
        self.up = math::normalize(math::transform_vector(&pitch, self.up));
        self.position = math::add(self.target, new_offset);
    }

    /// Moves the eye towards the target by the factor `f` (> 1 zooms in, < 1 out).
    pub fn zoom(&mut self, f: f32) {
        if f <= 0.0 || !f.is_finite() {
            return;
        }
        let offset = math::sub(self.position, self.target);
        self.position = math::add(self.target, math::scale(offset, 1.0 / f));
    }

    /// Shifts eye and target in the view plane by `dx`, `dy` in units of the visible half-height.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let h = self.half_height_at_target();
        let right = self.right();
        let up = math::normalize(math::cross(right, self.forward()));
        let t = math::add(math::scale(right, dx * h), math::scale(up, dy * h));
        self.position = math::add(self.position, t);
        self.target = math::add(self.target, t);
    }

    /// Frames `bounds` like Mol* does on load: the whole bounding sphere visible with a margin,
    /// looking along the current view direction, near/far fitted to the scene.
    pub fn fit_bounds(&mut self, bounds: &Aabb, aspect: f32) {
        let center = bounds.center();
        let radius = bounds.radius().max(1e-3);
        let half_y = 0.5 * self.fov_y_deg.to_radians();
        let half_x = (half_y.tan() * aspect.max(1e-3)).atan();
        let half = half_y.min(half_x);
        // 5 % margin around the bounding sphere.
        let distance = radius * 1.05 / half.sin();
        let mut dir = self.forward();
        if math::length(dir).is_nan() || math::length(dir) <= 0.5 {
            dir = [0.0, 0.0, -1.0];
        }
        if math::length(math::cross(dir, self.up)) < 1e-4 {
            self.up = if dir[1].abs() < 0.9 {
                [0.0, 1.0, 0.0]
            } else {
                [0.0, 0.0, 1.0]
            };
        }
        self.target = center;
        self.position = math::sub(center, math::scale(dir, distance));
        self.near = (distance - radius * 1.5).max(distance * 0.01);
        self.far = distance + radius * 1.5;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_bounds_keeps_sphere_in_view() {
        let mut c = Camera::default();
        let b = Aabb {
            min: [-5.0, -1.0, -1.0],
            max: [5.0, 1.0, 1.0],
        };
        c.fit_bounds(&b, 1.5);
        assert!(c.near < c.distance() - b.radius());
        assert!(c.far > c.distance() + b.radius());
        let v = c.view_matrix();
        let p = c.projection_matrix(1.5);
        for corner in b.corners() {
            let clip =
                math::transform_vec4(&math::mul(&p, &v), [corner[0], corner[1], corner[2], 1.0]);
            assert!((clip[0] / clip[3]).abs() < 1.0 && (clip[1] / clip[3]).abs() < 1.0);
        }
    }

    #[test]
    fn orbit_keeps_distance_and_zoom_scales_it() {
        let mut c = Camera::default();
        c.orbit(0.3, -0.2);
        assert!((c.distance() - 10.0).abs() < 1e-4);
        c.zoom(2.0);
        assert!((c.distance() - 5.0).abs() < 1e-4);
        let t0 = c.target;
        c.pan(1.0, 0.0);
        assert!(math::length(math::sub(c.target, t0)) > 0.1);
        assert!((c.distance() - 5.0).abs() < 1e-4);
    }
}
