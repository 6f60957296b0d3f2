//! Screen-space shadow settings: each pixel marches the depth buffer towards the light.

/// Shadows found by marching from each surface point towards the first light in the depth
/// buffer (Mol*'s screen-space shadows).
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowSettings {
    /// March steps per pixel.
    pub steps: u32,
    /// How far (Å) towards the light occluders are looked for.
    pub distance: f32,
    /// Largest depth (Å) a surface may lie in front of the ray and still count as blocking
    /// (thicker gaps are taken for surfaces far in front, not occluders).
    pub tolerance: f32,
    /// Fraction of the light's contribution a full shadow removes.
    pub intensity: f32,
    /// Largest march length in pixels (bounds the cost and tiles' guard bands).
    pub max_px: f32,
}

impl Default for ShadowSettings {
    /// Mol*'s maximum distance 3 Å and tolerance 1 Å; 16 steps (Mol*'s 1 step leaves the
    /// shadow a single sample) and a half-strength shadow.
    fn default() -> ShadowSettings {
        ShadowSettings {
            steps: 16,
            distance: 3.0,
            tolerance: 1.0,
            intensity: 0.5,
            max_px: 64.0,
        }
    }
}

impl ShadowSettings {
    /// Pixels around a tile this effect reads.
    pub fn guard_px(&self) -> u32 {
        self.max_px.ceil() as u32 + 2
    }
}
