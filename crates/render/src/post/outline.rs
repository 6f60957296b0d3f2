//! Outline settings: edges where linear depth jumps.

/// Outlines drawn where view depth jumps between neighbouring pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlineSettings {
    /// Neighbour distance in pixels (line thickness).
    pub scale: f32,
    /// Smallest depth jump in world units (Å) that makes an edge.
    pub threshold: f32,
    /// Line colour (RGBA, alpha = coverage).
    pub color: [f32; 4],
}

impl Default for OutlineSettings {
    /// Mol*'s scale 1 and threshold 0.33, in black.
    fn default() -> OutlineSettings {
        OutlineSettings {
            scale: 1.0,
            threshold: 0.33,
            color: [0.0, 0.0, 0.0, 1.0],
        }
    }
}

impl OutlineSettings {
    /// Pixels around a tile this effect reads.
    pub fn guard_px(&self) -> u32 {
        self.scale.max(1.0).round() as u32 + 1
    }
}
