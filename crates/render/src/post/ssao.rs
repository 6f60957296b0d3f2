//! Screen-space ambient occlusion settings and their pipelines.

/// Screen-space ambient occlusion from the depth buffer.
#[derive(Clone, Debug, PartialEq)]
pub struct SsaoSettings {
    /// Hemisphere samples per pixel (per radius with `multi_scale`).
    pub samples: u32,
    /// Sampling radius in world units (Å).
    pub radius: f32,
    /// Depth bias in world units (Å): occluders must be this much in front of a sample.
    pub bias: f32,
    /// Width in pixels of the depth-aware blur (odd; 1 disables it).
    pub blur_kernel: u32,
    /// Several radii (Å, at most 4), keeping each pixel's largest occlusion; `None`: one radius.
    pub multi_scale: Option<Vec<f32>>,
    /// How strongly occlusion darkens (0 none, 1 full).
    pub intensity: f32,
    /// Largest on-screen radius in pixels (bounds the cost close up and tiles' guard bands).
    pub max_radius_px: f32,
}

impl Default for SsaoSettings {
    /// Mol*'s 32 samples and blur 15; an 8 Å radius (about a residue, so crevices between
    /// atoms and between residues darken) and a 0.05 Å depth bias. Mol*'s radius 2^5 and
    /// bias 0.8 are in its own units (its bias is a strength), so they are not copied.
    fn default() -> SsaoSettings {
        SsaoSettings {
            samples: 32,
            radius: 8.0,
            bias: 0.05,
            blur_kernel: 15,
            multi_scale: None,
            intensity: 1.0,
            max_radius_px: 64.0,
        }
    }
}

impl SsaoSettings {
    /// Mol*'s multi-scale variant: radii 2, 5, 8 and 11 Å.
    pub fn multi_scale() -> SsaoSettings {
        SsaoSettings {
            multi_scale: Some(vec![2.0, 5.0, 8.0, 11.0]),
            radius: 11.0,
            ..SsaoSettings::default()
        }
    }

    /// Pixels around a tile this effect reads.
    pub fn guard_px(&self) -> u32 {
        self.max_radius_px.ceil() as u32 + self.blur_kernel / 2 + 2
    }

    /// The radii used and their count (the shader takes at most 4).
    pub(crate) fn radii(&self) -> ([f32; 4], f32) {
        let mut r = [0.0; 4];
        match &self.multi_scale {
            Some(v) if !v.is_empty() => {
                for (d, s) in r.iter_mut().zip(v) {
                    *d = *s;
                }
                (r, v.len().min(4) as f32)
            }
            _ => (r, 0.0),
        }
    }

    /// The largest radius, for the blur's depth scale.
    pub(crate) fn max_radius(&self) -> f32 {
        match &self.multi_scale {
            Some(v) if !v.is_empty() => v.iter().take(4).copied().fold(0.0, f32::max),
            _ => self.radius,
        }
    }
}
