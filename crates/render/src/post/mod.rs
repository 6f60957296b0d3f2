//! Screen-space post-processing after the colour pass: ambient occlusion, screen-space
//! shadows and outlines (one composite), depth of field, bloom, antialiasing (SMAA or FXAA)
//! and temporal multisampling (jittered frames averaged in a float target).
//!
//! Every pass is a full-target triangle sharing one bind-group layout; tiles are drawn with
//! a guard band of [`PostSettings::guard_px`] pixels so effects read the same neighbours as
//! in a one-shot render, and noise is keyed on full-image pixels.

pub mod bloom;
mod chain;
pub mod dof;
pub mod fxaa;
pub mod outline;
pub mod shadows;
pub mod smaa;
pub mod ssao;
mod timing;
mod uniforms;

pub use bloom::{BloomSettings, BloomSource, BLOOM_LEVELS};
pub use chain::{post_defines, FrameInputs, Post, DEPTH_AS_FLOAT, SHADERS};
pub use dof::{DofSettings, FocusShape};
pub use outline::OutlineSettings;
pub use shadows::ShadowSettings;
pub use ssao::SsaoSettings;
pub use timing::TIMED_PASSES;

/// Float format of the temporal accumulation target and the bloom chain.
pub const ACCUM_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of the occlusion targets.
pub const AO_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

/// Which antialiasing filter runs on the final colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Antialias {
    /// None.
    Off,
    /// FXAA (one pass, softer).
    Fxaa,
    /// SMAA (three passes, keeps edges crisper), Mol*'s default.
    #[default]
    Smaa,
}

impl Antialias {
    /// The parameter spelling: `off`, `fxaa` or `smaa`.
    pub fn name(self) -> &'static str {
        match self {
            Antialias::Off => "off",
            Antialias::Fxaa => "fxaa",
            Antialias::Smaa => "smaa",
        }
    }

    /// Parses [`Antialias::name`] (and `true`/`false` of the old boolean parameter).
    pub fn parse(s: &str) -> Option<Antialias> {
        match s {
            "off" | "false" | "none" => Some(Antialias::Off),
            "fxaa" => Some(Antialias::Fxaa),
            "smaa" | "true" => Some(Antialias::Smaa),
            _ => None,
        }
    }

    fn guard_px(self) -> u32 {
        match self {
            Antialias::Off => 0,
            Antialias::Fxaa => fxaa::GUARD_PX,
            Antialias::Smaa => smaa::GUARD_PX,
        }
    }
}

/// Which screen-space effects run after the colour pass (render settings, not scene data).
#[derive(Clone, Debug, PartialEq)]
pub struct PostSettings {
    /// Ambient occlusion; `None` off.
    pub ssao: Option<SsaoSettings>,
    /// Depth outlines; `None` off.
    pub outline: Option<OutlineSettings>,
    /// Screen-space shadows from the first light; `None` off.
    pub shadows: Option<ShadowSettings>,
    /// Depth of field; `None` off.
    pub dof: Option<DofSettings>,
    /// Bloom; `None` off.
    pub bloom: Option<BloomSettings>,
    /// Antialiasing filter.
    pub antialias: Antialias,
    /// Jittered frames averaged per image (1: no temporal multisampling).
    pub samples: u32,
}

impl Default for PostSettings {
    /// Mol*'s defaults as the issue fixes them: occlusion and SMAA on, everything else off,
    /// one sample.
    fn default() -> PostSettings {
        PostSettings {
            ssao: Some(SsaoSettings::default()),
            antialias: Antialias::Smaa,
            ..PostSettings::off()
        }
    }
}

impl PostSettings {
    /// No post-processing at all: the raw colour pass.
    pub fn off() -> PostSettings {
        PostSettings {
            ssao: None,
            outline: None,
            shadows: None,
            dof: None,
            bloom: None,
            antialias: Antialias::Off,
            samples: 1,
        }
    }

    /// Whether the composite pass (occlusion, shadows, outlines) runs.
    pub fn composite(&self) -> bool {
        self.ssao.is_some() || self.outline.is_some() || self.shadows.is_some()
    }

    /// Whether any pass runs after the colour pass.
    pub fn any(&self) -> bool {
        self.composite()
            || self.dof.is_some()
            || self.bloom.is_some()
            || self.antialias != Antialias::Off
            || self.samples > 1
    }

    /// Pixels a tile must be extended by so its effects match a one-shot render.
    pub fn guard_px(&self) -> u32 {
        self.ssao.as_ref().map_or(0, |s| s.guard_px())
            + self.outline.as_ref().map_or(0, |o| o.guard_px())
            + self.shadows.as_ref().map_or(0, |s| s.guard_px())
            + self.dof.as_ref().map_or(0, |d| d.guard_px())
            + self.bloom.as_ref().map_or(0, |b| b.guard_px())
            + self.antialias.guard_px()
    }

    /// Multiple of full-image pixels a guarded tile's origin must sit on so its effects sample
    /// the same grid as a one-shot render (bloom's levels halve the size each time).
    pub fn tile_alignment(&self) -> u32 {
        if self.bloom.is_some() {
            1 << BLOOM_LEVELS
        } else {
            1
        }
    }

    /// Sub-pixel offset (pixels, in −½..½) of temporal sample `i`: Halton (2, 3); none for
    /// single-sample renders.
    pub fn jitter(&self, i: u32) -> [f32; 2] {
        if self.samples <= 1 {
            return [0.0, 0.0];
        }
        [halton(i + 1, 2) - 0.5, halton(i + 1, 3) - 0.5]
    }
}

/// The radical inverse of `i` in `base`.
pub fn halton(mut i: u32, base: u32) -> f32 {
    let (mut f, mut r) = (1.0f32, 0.0f32);
    while i > 0 {
        f /= base as f32;
        r += f * (i % base) as f32;
        i /= base;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_molstar() {
        let p = PostSettings::default();
        let s = p.ssao.as_ref().expect("occlusion on by default");
        assert_eq!((s.samples, s.blur_kernel), (32, 15));
        assert_eq!(p.antialias, Antialias::Smaa);
        assert!(p.outline.is_none() && p.shadows.is_none() && p.dof.is_none());
        assert!(p.bloom.is_none() && p.samples == 1);
        let o = OutlineSettings::default();
        assert_eq!((o.scale, o.threshold), (1.0, 0.33));
        let sh = ShadowSettings::default();
        assert_eq!((sh.distance, sh.tolerance), (3.0, 1.0));
        let b = BloomSettings::default();
        assert_eq!((b.strength, b.source), (1.0, BloomSource::Emissive));
        assert_eq!(DofSettings::default().blur_px, 9.0);
        assert_eq!(
            SsaoSettings::multi_scale().multi_scale,
            Some(vec![2.0, 5.0, 8.0, 11.0])
        );
        assert!(!PostSettings::off().any() && PostSettings::off().guard_px() == 0);
        // The guard covers the occlusion radius, blur and SMAA's edge search.
        assert!(p.guard_px() >= s.max_radius_px as u32 + s.blur_kernel / 2 + smaa::GUARD_PX);
        for a in [Antialias::Off, Antialias::Fxaa, Antialias::Smaa] {
            assert_eq!(Antialias::parse(a.name()), Some(a));
        }
        assert_eq!(Antialias::parse("true"), Some(Antialias::Smaa));
        assert_eq!(Antialias::parse("msaa"), None);
    }

    #[test]
    fn bloom_radius_moves_weight_to_coarse_levels() {
        let tight = BloomSettings::default();
        let wide = BloomSettings {
            radius: 1.0,
            ..BloomSettings::default()
        };
        assert!(tight.level_weight(0) > tight.level_weight(4));
        assert!(wide.level_weight(0) < wide.level_weight(4));
    }
}
