//! Orbit, pan and zoom of a [`Camera`] about its target, driven by pointer deltas in pixels.

use ferromol_data::scene::{math, Camera};

/// Radians of rotation per pixel of drag.
const ORBIT_RAD_PER_PX: f32 = 0.01;
/// Wheel units (pixels) that double or halve the distance.
const ZOOM_PX_PER_DOUBLING: f32 = 500.0;

/// Camera manipulation in pixel units of a viewport of known height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Viewport height in pixels (pans move the target by the same screen distance).
    pub viewport_height: f32,
}

impl Orbit {
    /// Rotates the eye about the target: `dx` about the up axis, `dy` about the right axis.
    pub fn rotate(&self, cam: &mut Camera, dx: f32, dy: f32) {
        let offset = math::sub(cam.position, cam.target);
        let up = math::normalize(cam.up);
        let right = math::normalize(math::cross(up, offset));
        let yaw = math::rotation(up, -dx * ORBIT_RAD_PER_PX);
        let pitch = math::rotation(right, -dy * ORBIT_RAD_PER_PX);
        let m = math::mul(&pitch, &yaw);
        let offset = math::transform_vector(&m, offset);
        let new_up = math::transform_vector(&pitch, up);
        cam.position = math::add(cam.target, offset);
        // Keep `up` orthogonal to the view so the camera never flips at the poles.
        let fwd = math::normalize(offset);
        cam.up = math::normalize(math::sub(new_up, math::scale(fwd, math::dot(new_up, fwd))));
    }

    /// Moves eye and target together so the scene follows the pointer by `(dx, dy)` pixels.
    pub fn pan(&self, cam: &mut Camera, dx: f32, dy: f32) {
        let offset = math::sub(cam.position, cam.target);
        let dist = math::length(offset);
        let world_per_px =
            2.0 * dist * (cam.fov_y_deg.to_radians() * 0.5).tan() / self.viewport_height.max(1.0);
        let up = math::normalize(cam.up);
        let right = math::normalize(math::cross(up, offset));
        let shift = math::add(
            math::scale(right, -dx * world_per_px),
            math::scale(up, dy * world_per_px),
        );
        cam.position = math::add(cam.position, shift);
        cam.target = math::add(cam.target, shift);
    }

    /// Moves the eye towards (`delta < 0`) or away from the target; clipping planes follow.
    pub fn zoom(&self, cam: &mut Camera, delta: f32) {
        let offset = math::sub(cam.position, cam.target);
        let dist = math::length(offset);
        let new = (dist * (delta / ZOOM_PX_PER_DOUBLING).exp2()).max(1e-3);
        cam.position = math::add(cam.target, math::scale(offset, new / dist));
        let shift = new - dist;
        cam.far = (cam.far + shift).max(cam.near * 2.0);
        cam.near = (cam.near + shift).max(cam.far * 1e-4).max(1e-3);
        if cam.near >= cam.far {
            cam.near = cam.far * 0.5;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera {
            position: [0.0, 0.0, 50.0],
            target: [0.0; 3],
            near: 10.0,
            far: 90.0,
            ..Camera::default()
        }
    }

    #[test]
    fn rotate_keeps_distance_and_up_orthogonal() {
        let o = Orbit {
            viewport_height: 600.0,
        };
        let mut c = cam();
        o.rotate(&mut c, 120.0, -80.0);
        let off = math::sub(c.position, c.target);
        assert!((math::length(off) - 50.0).abs() < 1e-3);
        assert!(math::dot(math::normalize(off), c.up).abs() < 1e-4);
        assert!(
            c.position[0].abs() > 1.0,
            "a horizontal drag moves the eye sideways"
        );
    }

    #[test]
    fn pan_moves_target_by_screen_distance() {
        let o = Orbit {
            viewport_height: 600.0,
        };
        let mut c = cam();
        o.pan(&mut c, 0.0, 300.0);
        // Half the viewport height at distance 50 with a 45° field of view.
        let expect = 50.0 * (22.5f32).to_radians().tan();
        assert!((c.target[1] - expect).abs() < 1e-3, "{:?}", c.target);
        assert_eq!(math::sub(c.position, c.target), [0.0, 0.0, 50.0]);
    }

    #[test]
    fn zoom_halves_distance_and_keeps_clip_range_valid() {
        let o = Orbit {
            viewport_height: 600.0,
        };
        let mut c = cam();
        o.zoom(&mut c, -500.0);
        assert!((c.position[2] - 25.0).abs() < 1e-3);
        assert!(c.near > 0.0 && c.near < c.far);
        assert!(c.near < 25.0 && c.far > 25.0);
    }
}
