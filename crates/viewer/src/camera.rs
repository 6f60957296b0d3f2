//! The interactive camera: trackball orbit, pan, zoom, roll, fly mode, reset and smooth
//! focus transitions, independent of any window system.

use ferromol_data::scene::{math, Aabb, Camera};

/// A camera move in progress, eased from `from` to `to`.
#[derive(Debug, Clone)]
struct Transition {
    from: Camera,
    to: Camera,
    start: f64,
    duration: f64,
}

/// Turns mouse and key input into camera changes.
#[derive(Debug, Clone, Default)]
pub struct CameraController {
    camera: Camera,
    home: Option<Camera>,
    bounds: Option<Aabb>,
    transition: Option<Transition>,
    /// Fly mode: keys move the eye, dragging turns it (instead of orbiting the target).
    pub fly: bool,
}

/// Seconds a focus or reset transition takes (Mol*'s is about as long).
pub const TRANSITION_SECONDS: f64 = 0.35;

fn lerp(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t)
}

impl CameraController {
    /// The camera to draw with, near and far planes fitted to the scene.
    pub fn camera(&self) -> Camera {
        let mut c = self.camera.clone();
        if let Some(b) = &self.bounds {
            let d = math::length(math::sub(b.center(), c.position));
            let r = b.radius().max(1e-3);
            c.near = (d - r * 1.2).max(r * 0.01).max(1e-3);
            c.far = (d + r * 1.2).max(c.near * 2.0);
        }
        c
    }

    /// Whether a camera has been set (a scene was shown).
    pub fn has_camera(&self) -> bool {
        self.home.is_some()
    }

    /// Adopts a scene's camera as the home position and jumps there.
    pub fn set_home(&mut self, camera: Camera, bounds: Option<Aabb>) {
        self.camera = camera.clone();
        self.home = Some(camera);
        self.bounds = bounds;
        self.transition = None;
    }

    /// Updates the scene bounds (near/far planes) without moving.
    pub fn set_bounds(&mut self, bounds: Option<Aabb>) {
        self.bounds = bounds;
    }

    /// Keeps the scene's lens (field of view, projection) while the user owns the pose.
    pub fn set_lens(&mut self, scene: &Camera) {
        self.camera.fov_y_deg = scene.fov_y_deg;
        self.camera.projection = scene.projection;
    }

    /// Moves back to the home camera smoothly.
    pub fn reset(&mut self, now: f64) {
        if let Some(home) = self.home.clone() {
            self.move_to(home, now);
        }
    }

    fn move_to(&mut self, to: Camera, now: f64) {
        self.transition = Some(Transition {
            from: self.camera.clone(),
            to,
            start: now,
            duration: TRANSITION_SECONDS,
        });
    }

    /// Advances a running transition; returns whether one is still running.
    pub fn update(&mut self, now: f64) -> bool {
        let Some(t) = &self.transition else {
            return false;
        };
        let s = ((now - t.start) / t.duration).clamp(0.0, 1.0) as f32;
        // Smoothstep: starts and stops gently.
        let e = s * s * (3.0 - 2.0 * s);
        let mut c = t.to.clone();
        c.position = lerp(t.from.position, t.to.position, e);
        c.target = lerp(t.from.target, t.to.target, e);
        c.up = math::normalize(lerp(t.from.up, t.to.up, e));
        self.camera = c;
        if s >= 1.0 {
            self.transition = None;
            return false;
        }
        true
    }

    /// Centres `point` and moves to a distance that shows `radius` around it, smoothly.
    pub fn focus(&mut self, point: [f32; 3], radius: f32, now: f64) {
        let mut to = self.camera.clone();
        let dir = to.forward();
        let half = (0.5 * to.fov_y_deg.to_radians()).tan().max(1e-3);
        let distance = (radius.max(1.0) * 1.6 / half).max(2.0);
        to.target = point;
        to.position = math::sub(point, math::scale(dir, distance));
        self.move_to(to, now);
    }

    /// Trackball rotation from a drag of `dx, dy` pixels in a view `height` pixels tall.
    pub fn orbit(&mut self, dx: f32, dy: f32, height: f32) {
        self.transition = None;
        let k = std::f32::consts::PI / height.max(1.0);
        if self.fly {
            self.look(dx * k, dy * k);
        } else {
            self.camera.orbit(dx * k, dy * k);
        }
    }

    /// Turns the eye in place (fly mode): the target moves around the eye.
    fn look(&mut self, yaw: f32, pitch: f32) {
        let c = &mut self.camera;
        let offset = math::sub(c.target, c.position);
        let right = c.right();
        let m = math::mul(&math::rotation(right, -pitch), &math::rotation(c.up, -yaw));
        c.target = math::add(c.position, math::transform_vector(&m, offset));
        c.up = math::normalize(math::transform_vector(&m, c.up));
    }

    /// Rotates about the view axis by `angle` radians.
    pub fn roll(&mut self, angle: f32) {
        self.transition = None;
        let c = &mut self.camera;
        c.up = math::normalize(math::transform_vector(
            &math::rotation(c.forward(), angle),
            c.up,
        ));
    }

    /// Moves in the view plane by a drag of `dx, dy` pixels in a view `height` pixels tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        self.transition = None;
        let k = 2.0 / height.max(1.0);
        self.camera.pan(-dx * k, dy * k);
    }

    /// Zooms by `steps` (positive: in), each step 10 %.
    pub fn zoom(&mut self, steps: f32) {
        self.transition = None;
        let f = 1.1f32.powf(steps);
        if self.fly {
            // Flying moves the eye and its target together.
            let d = self.camera.distance() * (1.0 - 1.0 / f);
            self.fly_move([d, 0.0, 0.0]);
        } else {
            let d = self.camera.distance();
            // Never through the target, never out past a thousand scene radii.
            let limit = self.bounds.map(|b| b.radius() * 1000.0).unwrap_or(1e6);
            if (d / f) > 0.05 && (d / f) < limit {
                self.camera.zoom(f);
            }
        }
    }

    /// Moves eye and target by `[forward, right, up]` world units.
    pub fn fly_move(&mut self, amount: [f32; 3]) {
        self.transition = None;
        let c = &mut self.camera;
        let (f, r) = (c.forward(), c.right());
        let u = math::normalize(math::cross(r, f));
        let t = math::add(
            math::add(math::scale(f, amount[0]), math::scale(r, amount[1])),
            math::scale(u, amount[2]),
        );
        c.position = math::add(c.position, t);
        c.target = math::add(c.target, t);
    }

    /// A fly-mode step: the scene radius per second scaled by `dt` seconds.
    pub fn fly_speed(&self) -> f32 {
        self.bounds.map(|b| b.radius() * 0.5).unwrap_or(10.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller() -> CameraController {
        let mut c = CameraController::default();
        let b = Aabb {
            min: [-10.0; 3],
            max: [10.0; 3],
        };
        c.set_home(
            Camera::look_at([0.0, 0.0, 50.0], [0.0; 3], [0.0, 1.0, 0.0]),
            Some(b),
        );
        c
    }

    #[test]
    fn orbit_keeps_distance_and_reset_returns_home() {
        let mut c = controller();
        c.orbit(100.0, 40.0, 400.0);
        assert!((c.camera().distance() - 50.0).abs() < 1e-3);
        assert!(c.camera().position != [0.0, 0.0, 50.0]);
        c.reset(0.0);
        assert!(c.update(0.1));
        assert!(!c.update(1.0));
        let p = c.camera().position;
        assert!(math::length(math::sub(p, [0.0, 0.0, 50.0])) < 1e-3);
    }

    #[test]
    fn zoom_pan_roll_and_focus() {
        let mut c = controller();
        c.zoom(3.0);
        assert!(c.camera().distance() < 50.0);
        let before = c.camera().target;
        c.pan(50.0, 0.0, 400.0);
        assert!(c.camera().target[0] < before[0]);
        c.roll(std::f32::consts::FRAC_PI_2);
        assert!(c.camera().up[0].abs() > 0.99);
        c.focus([5.0, 5.0, 5.0], 3.0, 0.0);
        c.update(10.0);
        assert_eq!(c.camera().target, [5.0, 5.0, 5.0]);
        let cam = c.camera();
        assert!(cam.near > 0.0 && cam.far > cam.near);
    }

    #[test]
    fn fly_mode_moves_eye_and_target() {
        let mut c = controller();
        c.fly = true;
        c.fly_move([10.0, 0.0, 0.0]);
        let cam = c.camera();
        assert!((cam.position[2] - 40.0).abs() < 1e-3);
        assert!((cam.target[2] + 10.0).abs() < 1e-3);
        c.orbit(50.0, 0.0, 400.0);
        // Looking around keeps the eye where it is.
        assert!((c.camera().position[2] - 40.0).abs() < 1e-3);
    }
}
