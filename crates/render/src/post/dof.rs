//! Depth-of-field settings: a circle of confusion from each pixel's distance to the focus.

/// How distance from the focus is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FocusShape {
    /// Along the view axis: a plane facing the camera is sharp.
    Plane,
    /// From the eye: a sphere around the camera is sharp.
    Sphere,
}

/// Depth of field: pixels away from the focus are blurred over a disc that grows with the
/// distance (Mol*'s plane and sphere modes).
#[derive(Clone, Debug, PartialEq)]
pub struct DofSettings {
    /// Focus distance from the eye (Å); `None`: the camera target.
    pub focus: Option<f32>,
    /// Depth range (Å) around the focus that stays sharp.
    pub in_focus: f32,
    /// Distance (Å) beyond the sharp range over which the blur reaches its full radius.
    pub spread: f32,
    /// Largest blur radius (circle of confusion) in pixels.
    pub blur_px: f32,
    /// Plane or sphere of focus.
    pub shape: FocusShape,
}

impl Default for DofSettings {
    /// Mol*'s blur size 9 px, focused on the camera target with a plane; 20 Å sharp.
    fn default() -> DofSettings {
        DofSettings {
            focus: None,
            in_focus: 20.0,
            spread: 20.0,
            blur_px: 9.0,
            shape: FocusShape::Plane,
        }
    }
}

impl DofSettings {
    /// Pixels around a tile this effect reads.
    pub fn guard_px(&self) -> u32 {
        self.blur_px.ceil() as u32 + 2
    }
}
