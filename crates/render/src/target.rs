//! Offscreen render targets (colour, depth, pick ids) and their readback with row padding.

use crate::error::{RenderError, Result};
use crate::texture::{texture_2d, texture_with_view, Tex, TARGET_USAGE};

/// Colour target format: linear RGBA8, colours written as given (like Mol*'s canvas).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Pick-id format: object + 1, instance, group, depth bits.
pub const PICK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// An RGBA8 image, rows top to bottom, tightly packed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbaImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes.
    pub pixels: Vec<u8>,
}

impl RgbaImage {
    /// A blank (transparent black) image.
    pub fn new(width: u32, height: u32) -> RgbaImage {
        RgbaImage {
            width,
            height,
            pixels: vec![0; width as usize * height as usize * 4],
        }
    }

    /// The RGBA value at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = (y as usize * self.width as usize + x as usize) * 4;
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }
}

/// One set of offscreen attachments of a fixed size.
pub struct Targets {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Colour texture.
    pub color: wgpu::Texture,
    /// Its view.
    pub color_view: wgpu::TextureView,
    /// Depth texture (copied for the transparent layer).
    pub depth: wgpu::Texture,
    /// Depth texture view (also read by post-processing).
    pub depth_view: wgpu::TextureView,
    /// Pick-id texture (created on first use).
    pub pick: Option<Tex>,
}

impl Targets {
    /// Allocates colour and depth targets of `width × height`.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Targets {
        let color = texture_2d(device, "color", (width, height), COLOR_FORMAT, TARGET_USAGE);
        let color_view = color.create_view(&Default::default());
        let depth = texture_2d(device, "depth", (width, height), DEPTH_FORMAT, TARGET_USAGE);
        let depth_view = depth.create_view(&Default::default());
        Targets {
            width,
            height,
            color,
            color_view,
            depth,
            depth_view,
            pick: None,
        }
    }

    /// The pick target, allocated on first use.
    pub fn pick_view(&mut self, device: &wgpu::Device) -> &wgpu::TextureView {
        if self.pick.is_none() {
            let size = (self.width, self.height);
            self.pick = Some(texture_with_view(
                device,
                "pick",
                size,
                PICK_FORMAT,
                TARGET_USAGE,
            ));
        }
        &self.pick.as_ref().expect("just created").1
    }
}

/// Copies a `width × height` region at the origin of `texture` (of `bytes_per_pixel`) back to
/// the CPU, removing the 256-byte row padding the copy requires.
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
    bytes_per_pixel: u32,
) -> Result<Vec<u8>> {
    read_texture_at(
        device,
        queue,
        texture,
        [0, 0],
        width,
        height,
        bytes_per_pixel,
    )
}

/// Like [`read_texture`] for the region starting at `origin` (tiles cropped of their guard band).
pub fn read_texture_at(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    origin: [u32; 2],
    width: u32,
    height: u32,
    bytes_per_pixel: u32,
) -> Result<Vec<u8>> {
    let unpadded = width * bytes_per_pixel;
    let padded =
        unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let size = padded as u64 * height as u64;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = device.create_command_encoder(&Default::default());
    enc.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: origin[0],
                y: origin[1],
                z: 0,
            },
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    queue.submit([enc.finish()]);
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let data = slice.get_mapped_range();
    let mut out = Vec::with_capacity(unpadded as usize * height as usize);
    for row in data.chunks(padded as usize).take(height as usize) {
        out.extend_from_slice(&row[..unpadded as usize]);
    }
    drop(data);
    buffer.unmap();
    Ok(out)
}
