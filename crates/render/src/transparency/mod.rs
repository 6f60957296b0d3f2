//! Transparent objects after the opaque pass, in one of three modes (Mol*'s set):
//! weighted blended order-independent transparency (the default), dual depth peeling with
//! a number of iterations, and plain blending of depth-sorted objects with back faces drawn
//! before front faces. Each transparent object is drawn once per face it shows, so the far
//! side of a sphere or cylinder impostor blends like a mesh's back faces.
//!
//! An optional extra pass keeps the nearest transparent surface's depth and opacity, so
//! ambient occlusion and outlines can include transparent layers.

mod passes;
mod pipelines;
mod targets;
mod timing;

pub use passes::ObjectDraw;
pub use targets::{OPACITY_FORMAT, WBOIT_ACCUM_FORMAT, WBOIT_REVEAL_FORMAT};

use crate::error::Result;
use crate::objects::Layouts;
use pipelines::ObjectPipelines;
use targets::OitTargets;

/// How transparent objects are composited.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TransparencyMode {
    /// Weighted blended order-independent transparency (McGuire & Bavoil, Mol*'s weights):
    /// one pass, approximate where layers of different colours overlap.
    #[default]
    Wboit,
    /// Dual depth peeling: each iteration peels the nearest and the farthest remaining layer
    /// (exact up to `2 × iterations` layers per pixel).
    Dpoit,
    /// Objects sorted back to front by their centre, each drawn back faces first: exact
    /// between separate objects, wrong where objects interpenetrate.
    Blended,
}

impl TransparencyMode {
    /// Every mode's name, in the order of the enum.
    pub const NAMES: [&'static str; 3] = ["wboit", "dpoit", "blended"];

    /// The mode called `name` (one of [`TransparencyMode::NAMES`]).
    pub fn from_name(name: &str) -> Option<TransparencyMode> {
        match name {
            "wboit" => Some(TransparencyMode::Wboit),
            "dpoit" => Some(TransparencyMode::Dpoit),
            "blended" => Some(TransparencyMode::Blended),
            _ => None,
        }
    }

    /// The mode's name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// Largest number of depth-peeling iterations accepted.
pub const MAX_DPOIT_ITERATIONS: u32 = 64;

/// Transparency settings of a renderer (render settings, not scene data).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TransparencySettings {
    /// Compositing mode.
    pub mode: TransparencyMode,
    /// Peeling iterations of [`TransparencyMode::Dpoit`] (1 to [`MAX_DPOIT_ITERATIONS`]).
    pub dpoit_iterations: u32,
}

impl Default for TransparencySettings {
    /// Mol*'s defaults: WBOIT, and 2 iterations when depth peeling is chosen.
    fn default() -> TransparencySettings {
        TransparencySettings {
            mode: TransparencyMode::Wboit,
            dpoit_iterations: 2,
        }
    }
}

/// The defines of each transparent pass's object shader outputs (see `oit_out.wgsl`); the
/// shader test validates every kind with each.
pub const OUTPUT_DEFINES: [&str; 3] = ["OUT_WBOIT", "OUT_DPOIT", "OUT_TDEPTH"];

/// The nearest transparent layer for screen-space effects: depth (nearest of opaque and
/// transparent surfaces) and the opacity there (0 where the opaque surface is nearest).
pub struct TransparentLayer<'a> {
    /// Depth of the nearest surface, transparent or not.
    pub depth: &'a wgpu::TextureView,
    /// Opacity of the nearest transparent surface (R8).
    pub opacity: &'a wgpu::TextureView,
}

/// Pipelines and targets of the transparent passes.
pub struct Transparency {
    pipelines: ObjectPipelines,
    composite: passes::Composite,
    targets: Option<OitTargets>,
    /// Whether the device blends 32-bit float targets (dual depth peeling needs it).
    float32_blend: bool,
    warned: bool,
    /// Whether the last frame drew a transparent layer for screen-space effects.
    layer_valid: bool,
    timer: Option<timing::StageTimer>,
}

impl Transparency {
    /// Creates the composite pipelines; object pipelines are made on first use.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, conservative_depth: bool) -> Result<Self> {
        Ok(Transparency {
            pipelines: ObjectPipelines::new(device, layouts, conservative_depth),
            composite: passes::Composite::new(device)?,
            targets: None,
            float32_blend: device
                .features()
                .contains(wgpu::Features::FLOAT32_BLENDABLE),
            warned: false,
            layer_valid: false,
            timer: None,
        })
    }

    /// Times the transparent stage on the GPU (for benchmarks); false when the device
    /// cannot.
    pub fn set_timing(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, on: bool) -> bool {
        self.timer = if on {
            timing::StageTimer::new(device, queue)
        } else {
            None
        };
        !on || self.timer.is_some()
    }

    /// GPU milliseconds of the last frame's transparent stage (its last tile and sample;
    /// 0 when it had no transparent objects); `None` unless timing is on. Waits for the GPU.
    pub fn gpu_ms(&self, device: &wgpu::Device) -> Option<f64> {
        self.timer.as_ref()?.ms(device)
    }

    /// The mode actually used for `mode`: depth peeling falls back to WBOIT on devices that
    /// cannot blend 32-bit float targets (warned once).
    pub fn effective_mode(&mut self, mode: TransparencyMode) -> TransparencyMode {
        if mode == TransparencyMode::Dpoit && !self.float32_blend {
            if !self.warned {
                tracing::warn!(
                    "dual depth peeling needs FLOAT32_BLENDABLE, which this device lacks: using WBOIT"
                );
                self.warned = true;
            }
            return TransparencyMode::Wboit;
        }
        mode
    }

    /// Encodes the transparent objects of a tile over `color`, depth-tested against the
    /// opaque `depth` (never written); with `layer`, also the nearest transparent layer for
    /// screen-space effects. `draws` are the transparent objects, back to front.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        enc: &mut wgpu::CommandEncoder,
        frame: &wgpu::BindGroup,
        settings: &TransparencySettings,
        draws: &[ObjectDraw],
        color: &wgpu::TextureView,
        depth: (&wgpu::Texture, &wgpu::TextureView),
        size: [u32; 2],
        layer: bool,
    ) -> Result<()> {
        self.layer_valid = false;
        if draws.is_empty() {
            if let Some(t) = self.timer.as_mut() {
                t.clear();
            }
            return Ok(());
        }
        if let Some(t) = self.timer.as_mut() {
            t.mark(enc, color, 0);
        }
        let (dw, dh) = (depth.0.width(), depth.0.height());
        if self
            .targets
            .as_ref()
            .is_none_or(|t| t.width != dw || t.height != dh)
        {
            self.targets = Some(OitTargets::new(dw, dh));
        }
        let mode = self.effective_mode(settings.mode);
        let targets = self.targets.as_mut().expect("made above");
        let ctx = passes::PassContext {
            device,
            frame,
            draws,
            size,
            depth: depth.1,
        };
        if layer {
            passes::transparent_layer(&ctx, enc, &mut self.pipelines, targets, depth.0)?;
            self.layer_valid = true;
        }
        match mode {
            TransparencyMode::Wboit => passes::wboit(
                &ctx,
                enc,
                &mut self.pipelines,
                &self.composite,
                targets,
                color,
            ),
            TransparencyMode::Dpoit => passes::dpoit(
                &ctx,
                enc,
                &mut self.pipelines,
                &self.composite,
                targets,
                color,
                settings.dpoit_iterations.clamp(1, MAX_DPOIT_ITERATIONS),
            ),
            TransparencyMode::Blended => passes::blended(&ctx, enc, &mut self.pipelines, color),
        }?;
        if let Some(t) = self.timer.as_mut() {
            t.mark(enc, color, 1);
        }
        Ok(())
    }

    /// The nearest transparent layer of the last frame, when it was asked for and the frame
    /// had transparent objects.
    pub fn layer(&self) -> Option<TransparentLayer<'_>> {
        let t = self
            .targets
            .as_ref()
            .filter(|_| self.layer_valid)?
            .layer_ref()?;
        Some(TransparentLayer {
            depth: &t.depth.1,
            opacity: &t.opacity.1,
        })
    }

    /// The pipeline for the back faces of objects with opaque back faces, drawn in the
    /// opaque pass (made on first use).
    pub fn opaque_back_pipeline(
        &mut self,
        device: &wgpu::Device,
        kind: crate::objects::Kind,
    ) -> Result<wgpu::RenderPipeline> {
        self.pipelines.get(
            device,
            kind,
            pipelines::Pass::OpaqueBack,
            pipelines::Face::Back,
        )
    }
}
