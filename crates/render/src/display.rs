//! Frames for a UI on the same device (egui-wgpu): the renderer draws offscreen as always,
//! then the frame is copied on the GPU into a texture the UI samples — no CPU readback.

use crate::error::{RenderError, Result};
use crate::renderer::Renderer;

/// Format of display textures: the renderer's RGBA8 display bytes as they are. egui 0.35
/// samples its textures in gamma space and wants plain `Rgba8Unorm`; an sRGB view would
/// decode the bytes once more and darken the whole view.
pub const DISPLAY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// A `width × height` texture frames are copied into and a UI samples.
pub fn display_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
    let usage = crate::texture::DATA_USAGE | wgpu::TextureUsages::COPY_SRC;
    crate::texture::texture_2d(device, "display", (width, height), DISPLAY_FORMAT, usage)
}

impl Renderer {
    /// Draws a frame the size of `target` (a [`display_texture`] of this renderer's device)
    /// and copies it there on the GPU; frames larger than one tile are read back and written
    /// instead. Returns once the work is submitted.
    pub fn render_to(&mut self, target: &wgpu::Texture) -> Result<()> {
        let (w, h) = (target.width(), target.height());
        if target.format().remove_srgb_suffix() != crate::target::COLOR_FORMAT {
            return Err(RenderError::InvalidScene(format!(
                "display texture format {:?}",
                target.format()
            )));
        }
        let extent = wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        };
        if w > self.tile_size() || h > self.tile_size() {
            let img = self.render(w, h)?;
            self.context().queue.write_texture(
                target.as_image_copy(),
                &img.pixels,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(w * 4),
                    rows_per_image: Some(h),
                },
                extent,
            );
            return Ok(());
        }
        let frame = self.render_texture(w, h)?;
        let ctx = self.context();
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.copy_texture_to_texture(frame.as_image_copy(), target.as_image_copy(), extent);
        ctx.queue.submit([enc.finish()]);
        Ok(())
    }
}
