//! Bloom settings: bright or emissive pixels glow through a chain of downsampled blurs.

/// What glows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BloomSource {
    /// Objects with `Style::emissive > 0`, drawn again into an emissive target in their colour
    /// × their strength (Mol*'s default).
    Emissive,
    /// Every pixel brighter than the threshold.
    Luminance,
}

/// Levels of the blur chain (each half the previous size), as Mol*'s 5 mips.
pub const BLOOM_LEVELS: usize = 5;

/// Bloom: a glow added around emissive or bright pixels (Mol*'s bloom parameters).
#[derive(Clone, Debug, PartialEq)]
pub struct BloomSettings {
    /// How much glow is added (0–3).
    pub strength: f32,
    /// How far the glow reaches: 0 keeps it tight (fine levels), 1 spreads it (coarse levels).
    pub radius: f32,
    /// Luminance (0–1) above which pixels glow, for [`BloomSource::Luminance`].
    pub threshold: f32,
    /// What glows.
    pub source: BloomSource,
}

impl Default for BloomSettings {
    /// Mol*'s strength 1, radius 0, threshold 0, emissive only.
    fn default() -> BloomSettings {
        BloomSettings {
            strength: 1.0,
            radius: 0.0,
            threshold: 0.0,
            source: BloomSource::Emissive,
        }
    }
}

impl BloomSettings {
    /// Pixels around a tile this effect reads: each level's down- and upsampling filters
    /// reach about 2.5 of its texels (2^(k+1) pixels at level k), summed over the levels.
    pub fn guard_px(&self) -> u32 {
        (5u32 << BLOOM_LEVELS) + 8
    }

    /// Weight of level `i` (0 finest) in the glow: the radius shifts weight to coarse levels.
    pub fn level_weight(&self, i: usize) -> f32 {
        let f = 1.0 - 0.2 * i as f32;
        let r = self.radius.clamp(0.0, 1.0);
        (f + r * (1.2 - 2.0 * f)).max(0.0)
    }
}
