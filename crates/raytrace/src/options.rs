//! What to render: shading mode, shadows, anti-aliasing, seed and tiling.

/// The shading mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// Physically based shading with camera-fixed lights and fog, exactly as the raster engine.
    Shaded,
    /// Shaded, with the ambient term scaled by ambient occlusion.
    AmbientOcclusion {
        /// Cosine-weighted hemisphere samples per hit.
        samples: u32,
        /// Largest occluder distance in world units (≤ 0: a quarter of the scene radius).
        distance: f32,
    },
    /// Progressive path tracing: diffuse and specular bounces, emissive objects as lights,
    /// the background as a uniform environment light.
    PathTrace {
        /// Paths per pixel per pass.
        samples_per_pass: u32,
        /// Bounces after the first hit.
        max_bounces: u32,
    },
}

/// Shadows from the directional lights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shadows {
    /// No shadow rays.
    Off,
    /// One shadow ray per light.
    Hard,
    /// A disc light of apparent diameter `angle_deg`, sampled `samples` times.
    Soft {
        /// Apparent angular diameter of the light in degrees.
        angle_deg: f32,
        /// Shadow rays per light per hit.
        samples: u32,
    },
}

/// Render options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Shading mode.
    pub mode: Mode,
    /// Shadows.
    pub shadows: Shadows,
    /// Jittered samples per pixel (1: the pixel centre, as the raster engine samples).
    pub samples_per_pixel: u32,
    /// Seed of every random decision.
    pub seed: u64,
    /// Tile edge in pixels.
    pub tile_size: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            mode: Mode::Shaded,
            shadows: Shadows::Off,
            samples_per_pixel: 1,
            seed: 0,
            tile_size: 64,
        }
    }
}
