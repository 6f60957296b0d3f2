//! Textures of the transparent passes, each group allocated when its mode first runs.

use crate::target::DEPTH_FORMAT;

/// Weighted, premultiplied colour sum and weight sum of WBOIT.
pub const WBOIT_ACCUM_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Revealage (Π(1 − α)) of WBOIT.
pub const WBOIT_REVEAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;
/// (−nearest, farthest) window depth of dual depth peeling; 32-bit so that a fragment
/// recognises its own depth exactly in the next peel.
pub const PEEL_DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Float;
/// Front and back colours of dual depth peeling.
pub const PEEL_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Opacity of the nearest transparent layer.
pub const OPACITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

pub use crate::texture::Tex;

fn make(device: &wgpu::Device, w: u32, h: u32, format: wgpu::TextureFormat, label: &str) -> Tex {
    let usage = crate::texture::TARGET_USAGE | wgpu::TextureUsages::COPY_DST;
    crate::texture::texture_with_view(device, label, (w, h), format, usage)
}

/// WBOIT's two targets.
pub struct WboitTargets {
    /// Weighted colour and weight sums.
    pub accum: Tex,
    /// Revealage.
    pub reveal: Tex,
}

/// Dual depth peeling's ping-pong targets.
pub struct PeelTargets {
    /// Min-max depth, read by one peel and written by the next.
    pub depth: [Tex; 2],
    /// Front colour (premultiplied), ping-pong like the depth.
    pub front: [Tex; 2],
    /// The back layer peeled in the current iteration (straight alpha).
    pub back: Tex,
    /// Back layers composited so far (premultiplied).
    pub back_accum: Tex,
}

/// The nearest transparent layer: depth (opaque depth where none) and opacity.
pub struct LayerTargets {
    /// Depth of the nearest surface.
    pub depth: Tex,
    /// Opacity of the nearest transparent surface.
    pub opacity: Tex,
}

/// Every transparency texture of one size (that of the renderer's colour target).
pub struct OitTargets {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    wboit: Option<WboitTargets>,
    peel: Option<PeelTargets>,
    layer: Option<LayerTargets>,
}

impl OitTargets {
    /// Targets of `width × height`, allocated on first use.
    pub fn new(width: u32, height: u32) -> OitTargets {
        OitTargets {
            width,
            height,
            wboit: None,
            peel: None,
            layer: None,
        }
    }

    /// WBOIT's targets.
    pub fn wboit(&mut self, device: &wgpu::Device) -> &WboitTargets {
        let (w, h) = (self.width, self.height);
        self.wboit.get_or_insert_with(|| WboitTargets {
            accum: make(device, w, h, WBOIT_ACCUM_FORMAT, "wboit accum"),
            reveal: make(device, w, h, WBOIT_REVEAL_FORMAT, "wboit reveal"),
        })
    }

    /// Depth peeling's targets.
    pub fn peel(&mut self, device: &wgpu::Device) -> &PeelTargets {
        let (w, h) = (self.width, self.height);
        self.peel.get_or_insert_with(|| PeelTargets {
            depth: [
                make(device, w, h, PEEL_DEPTH_FORMAT, "peel depth"),
                make(device, w, h, PEEL_DEPTH_FORMAT, "peel depth"),
            ],
            front: [
                make(device, w, h, PEEL_COLOR_FORMAT, "peel front"),
                make(device, w, h, PEEL_COLOR_FORMAT, "peel front"),
            ],
            back: make(device, w, h, PEEL_COLOR_FORMAT, "peel back"),
            back_accum: make(device, w, h, PEEL_COLOR_FORMAT, "peel back accum"),
        })
    }

    /// The transparent layer's targets.
    pub fn layer(&mut self, device: &wgpu::Device) -> &LayerTargets {
        let (w, h) = (self.width, self.height);
        self.layer.get_or_insert_with(|| LayerTargets {
            depth: make(device, w, h, DEPTH_FORMAT, "transparent depth"),
            opacity: make(device, w, h, OPACITY_FORMAT, "transparent opacity"),
        })
    }

    /// The transparent layer's targets if made.
    pub fn layer_ref(&self) -> Option<&LayerTargets> {
        self.layer.as_ref()
    }
}
