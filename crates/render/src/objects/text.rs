//! Text labels: one instanced quad per glyph plus one per background box, 68 bytes each
//! (anchor and depth offset, em rectangle, atlas rectangle, background colour, group),
//! drawn camera-facing with the shared SDF font atlas bound as group 2.

use super::Geometry;
use ferromol_data::scene::text::{self, GlyphAtlas};
use ferromol_data::scene::{Label, TextSize};
use wgpu::util::DeviceExt;

/// Shader flag: the em size is in pixels (else world units).
pub const FLAG_TEXT_PIXELS: u32 = 32;

/// Vertex attributes.
pub const ATTRS: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x4, 1 => Float32x4, 2 => Float32x4, 3 => Float32x4, 4 => Uint32
];

/// Buffer layouts.
pub fn layouts() -> Vec<wgpu::VertexBufferLayout<'static>> {
    vec![wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Quad>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRS,
    }]
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Quad {
    /// Anchor xyz; w: shift towards the camera (world units).
    anchor: [f32; 4],
    /// Em rectangle relative to the anchor.
    rect: [f32; 4],
    /// Atlas rectangle in pixels; all zero for a background box.
    uv: [f32; 4],
    /// Background colour (alpha 0: none).
    background: [f32; 4],
    group: u32,
}

/// Packs labels for upload: per label its background box first, then its glyphs, so glyphs
/// win the equal-depth test against their own box.
pub fn pack(
    labels: &[Label],
    offset: [f32; 3],
    background: Option<[f32; 4]>,
    padding: f32,
    groups: Option<&[u32]>,
) -> Geometry {
    let atlas = text::atlas();
    let background = background.filter(|c| c[3] > 0.0);
    let bg = background.unwrap_or([0.0; 4]);
    let mut data = Vec::new();
    for (i, l) in labels.iter().enumerate() {
        let lay = text::layout(atlas, &l.text, [offset[0], offset[1]], padding);
        let group = groups.map_or(i as u32, |g| g[i]);
        let anchor = [l.position[0], l.position[1], l.position[2], offset[2]];
        if background.is_some() {
            data.push(Quad {
                anchor,
                rect: lay.background,
                uv: [0.0; 4],
                background: bg,
                group,
            });
        }
        data.extend(lay.glyphs.iter().map(|g| Quad {
            anchor,
            rect: g.rect,
            uv: g.uv,
            background: bg,
            group,
        }));
    }
    Geometry {
        buffers: vec![bytemuck::cast_slice(&data).to_vec()],
        indices: None,
        vertices: 4,
        instances: data.len() as u32,
    }
}

/// Shader flags and em size of a text primitive.
pub fn size_params(size: &TextSize) -> (u32, f32) {
    match *size {
        TextSize::World(s) => (0, s),
        TextSize::Pixels(px) => (FLAG_TEXT_PIXELS, px),
    }
}

/// The layout of group 2: the atlas texture.
pub fn atlas_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("text atlas"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        }],
    })
}

/// Uploads the font atlas and binds it as group 2.
pub fn atlas_bind_group(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
) -> wgpu::BindGroup {
    let a: &GlyphAtlas = text::atlas();
    let tex = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some("text atlas"),
            size: wgpu::Extent3d {
                width: a.width,
                height: a.height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        &a.pixels,
    );
    let view = tex.create_view(&Default::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("text atlas"),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&view),
        }],
    })
}
