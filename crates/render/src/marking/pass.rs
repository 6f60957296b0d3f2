//! The GPU side of marking: the marks and object ranges as integer textures (WebGL2-safe
//! `textureLoad`), an id pass of the marked objects against their own depth, and the
//! composite blended over the colour target.

use super::{MarkingSettings, Marks};
use crate::error::Result;
use crate::objects::draw_pass::{encode_draws, DrawTarget};
use crate::objects::GpuObject;
use crate::shader::{self, ShaderVariant};
use crate::target::{COLOR_FORMAT, DEPTH_FORMAT, PICK_FORMAT};
use crate::texture::{texture_2d, DATA_USAGE};

/// Row width of the marks and ranges textures (must match `marking.wgsl`).
const TEXTURE_WIDTH: u32 = 2048;
/// Window-depth slack under which a marked fragment counts as the visible one.
const DEPTH_TOLERANCE: f32 = 5e-5;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    highlight: [f32; 4],
    select: [f32; 4],
    params: [f32; 4],
    sizes: [u32; 4],
}

struct Ids {
    size: (u32, u32),
    ids: wgpu::TextureView,
    depth: wgpu::TextureView,
}

/// Marks on the GPU and the pass drawing them.
pub struct MarkingPass {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniforms: wgpu::Buffer,
    marks: (wgpu::Texture, u32, u32),
    ranges: (wgpu::Texture, u32, u32),
    ids: Option<Ids>,
    /// Where depth is read as a float texture (GL: [`crate::post::DEPTH_AS_FLOAT`]), the
    /// nearest sampler it is read through.
    depth_sampler: Option<wgpu::Sampler>,
}

fn int_texture(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
) -> (wgpu::Texture, u32, u32) {
    let t = texture_2d(device, "marks", (w, h), format, DATA_USAGE);
    (t, w, h)
}

fn layout_for(n: usize) -> (u32, u32) {
    let n = n.max(1) as u32;
    let w = n.min(TEXTURE_WIDTH);
    (w, n.div_ceil(w))
}

fn write(queue: &wgpu::Queue, t: &(wgpu::Texture, u32, u32), texel: u32, bytes: &[u8]) {
    let mut data = bytes.to_vec();
    data.resize((t.1 * t.2 * texel) as usize, 0);
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &t.0,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &data,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(t.1 * texel),
            rows_per_image: Some(t.2),
        },
        wgpu::Extent3d {
            width: t.1,
            height: t.2,
            depth_or_array_layers: 1,
        },
    );
}

fn attachment(
    device: &wgpu::Device,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
    texture_2d(device, "marking ids", size, format, usage).create_view(&Default::default())
}

impl MarkingPass {
    /// Builds the composite pipeline and empty mark textures.
    pub fn new(device: &wgpu::Device) -> Result<MarkingPass> {
        // The same depth reading as the post passes: GLSL cannot `textureLoad` a depth texture.
        let defines = crate::post::post_defines(&device.adapter_info());
        let as_float = defines.contains(&crate::post::DEPTH_AS_FLOAT);
        let module = shader::create_module(
            device,
            &ShaderVariant {
                file: "marking.wgsl",
                defines,
            },
        )?;
        let uint = wgpu::TextureSampleType::Uint;
        let depth = if as_float {
            wgpu::TextureSampleType::Float { filterable: false }
        } else {
            wgpu::TextureSampleType::Depth
        };
        let mut entries = vec![
            crate::layout::uniform_entry(0, wgpu::ShaderStages::FRAGMENT, false),
            crate::layout::texture_entry(1, uint),
            crate::layout::texture_entry(2, depth),
            crate::layout::texture_entry(3, uint),
            crate::layout::texture_entry(4, uint),
        ];
        let depth_sampler = as_float.then(|| {
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 5,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                count: None,
            });
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("marking depth"),
                ..Default::default()
            })
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("marking"),
            entries: &entries,
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("marking"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let over = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::SrcAlpha,
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("marking"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend: Some(wgpu::BlendState {
                        color: over,
                        alpha: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::One,
                            ..over
                        },
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("marking"),
            size: std::mem::size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(MarkingPass {
            pipeline,
            layout,
            uniforms,
            marks: int_texture(device, wgpu::TextureFormat::R8Uint, 1, 1),
            ranges: int_texture(device, wgpu::TextureFormat::Rg32Uint, 1, 1),
            ids: None,
            depth_sampler,
        })
    }

    /// Sends the object ranges to the GPU (after a new scene); returns the bytes written.
    pub fn upload_ranges(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        marks: &Marks,
    ) -> u64 {
        let (w, h) = layout_for(marks.ranges.len());
        if (self.ranges.1, self.ranges.2) != (w, h) {
            self.ranges = int_texture(device, wgpu::TextureFormat::Rg32Uint, w, h);
        }
        let bytes: Vec<u8> = marks
            .ranges
            .iter()
            .flat_map(|&(o, n)| [o, n])
            .flat_map(u32::to_le_bytes)
            .collect();
        write(queue, &self.ranges, 8, &bytes);
        bytes.len() as u64
    }

    /// Sends the mark bytes to the GPU; returns the bytes written.
    pub fn upload_marks(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        marks: &Marks,
    ) -> u64 {
        let (w, h) = layout_for(marks.bytes.len());
        if (self.marks.1, self.marks.2) != (w, h) {
            self.marks = int_texture(device, wgpu::TextureFormat::R8Uint, w, h);
        }
        write(queue, &self.marks, 1, &marks.bytes);
        marks.bytes.len() as u64
    }

    /// Encodes the id pass of `objects` (their id pipelines, the frame bind group `frame` of
    /// the colour pass) and the composite over `color`, whose depth is `depth`.
    #[allow(clippy::too_many_arguments)]
    pub fn encode<'a>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        enc: &mut wgpu::CommandEncoder,
        settings: &MarkingSettings,
        frame: &wgpu::BindGroup,
        objects: impl Iterator<Item = (&'a wgpu::RenderPipeline, &'a GpuObject)>,
        color: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        size: (u32, u32),
    ) {
        if self
            .ids
            .as_ref()
            .is_none_or(|t| t.size.0 < size.0 || t.size.1 < size.1)
        {
            self.ids = Some(Ids {
                size,
                ids: attachment(device, size, PICK_FORMAT),
                depth: attachment(device, size, DEPTH_FORMAT),
            });
        }
        let ids = self.ids.as_ref().expect("allocated above");
        {
            let target = DrawTarget {
                label: "marking ids",
                color: &ids.ids,
                depth: &ids.depth,
                depth_ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                },
                size,
            };
            encode_draws(enc, &target, frame, objects);
        }
        let c = |rgb: [f32; 3]| [rgb[0], rgb[1], rgb[2], 1.0];
        let u = Uniforms {
            highlight: c(settings.highlight_color),
            select: c(settings.select_color),
            params: [
                settings.tint.clamp(0.0, 1.0),
                settings.edge_strength.clamp(0.0, 1.0),
                settings.ghost_strength.clamp(0.0, 1.0),
                DEPTH_TOLERANCE,
            ],
            sizes: [settings.edge_scale.min(8), size.0, size.1, self.marks.1],
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let (marks, ranges) = (view(&self.marks.0), view(&self.ranges.0));
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: 0,
                resource: self.uniforms.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&ids.ids),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::TextureView(depth),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: wgpu::BindingResource::TextureView(&marks),
            },
            wgpu::BindGroupEntry {
                binding: 4,
                resource: wgpu::BindingResource::TextureView(&ranges),
            },
        ];
        if let Some(s) = &self.depth_sampler {
            entries.push(wgpu::BindGroupEntry {
                binding: 5,
                resource: wgpu::BindingResource::Sampler(s),
            });
        }
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("marking"),
            layout: &self.layout,
            entries: &entries,
        });
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("marking composite"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_viewport(0.0, 0.0, size.0 as f32, size.1 as f32, 0.0, 1.0);
        pass.set_scissor_rect(0, 0, size.0, size.1);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.draw(0..3, 0..1);
    }
}
