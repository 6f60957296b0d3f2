//! One pipeline family per primitive, and the GPU side of a render object.

pub mod cylinders;
pub mod draw_pass;
pub mod lines;
pub mod mesh;
pub mod points;
pub mod spheres;
pub mod text;

use crate::error::Result;
use crate::shader::{self, ShaderVariant};
use crate::styling::{self, ObjectUniforms};
use crate::target::{COLOR_FORMAT, DEPTH_FORMAT, PICK_FORMAT};
use ferromol_data::scene::{math, CylinderCaps, Mat4, Primitive, RenderObject};

/// Packed geometry ready for upload.
pub struct Geometry {
    /// Vertex buffers' bytes, in layout order.
    pub buffers: Vec<Vec<u8>>,
    /// Index bytes (u32), meshes only.
    pub indices: Option<Vec<u8>>,
    /// Vertices per draw (indices for meshes).
    pub vertices: u32,
    /// Instances per draw (elements for instanced impostors).
    pub instances: u32,
}

/// The pipeline family an object is drawn with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// Spheres with implicit groups.
    Spheres,
    /// Spheres with an explicit group buffer.
    SpheresGrouped,
    /// Cylinders.
    Cylinders,
    /// Meshes.
    Mesh,
    /// Points.
    Points,
    /// Lines.
    Lines,
    /// Text labels.
    Text,
}

/// All kinds, in pipeline-table order.
pub const KINDS: [Kind; 7] = [
    Kind::Spheres,
    Kind::SpheresGrouped,
    Kind::Cylinders,
    Kind::Mesh,
    Kind::Points,
    Kind::Lines,
    Kind::Text,
];

impl Kind {
    /// The shader variant drawing this kind (`conservative_depth`: early-depth spheres).
    pub fn variant(self, conservative_depth: bool) -> ShaderVariant {
        if self == Kind::Text {
            return shader::VARIANTS[shader::TEXT_VARIANT];
        }
        let i = self as usize;
        match shader::conservative_variant(i) {
            Some(c) if conservative_depth => shader::VARIANTS[c],
            _ => shader::VARIANTS[i],
        }
    }

    fn layouts(self) -> Vec<wgpu::VertexBufferLayout<'static>> {
        match self {
            Kind::Spheres => spheres::layouts(false),
            Kind::SpheresGrouped => spheres::layouts(true),
            Kind::Cylinders => cylinders::layouts(),
            Kind::Mesh => mesh::layouts(),
            Kind::Points => points::layouts(),
            Kind::Lines => lines::layouts(),
            Kind::Text => text::layouts(),
        }
    }

    fn topology(self) -> wgpu::PrimitiveTopology {
        match self {
            Kind::Mesh => wgpu::PrimitiveTopology::TriangleList,
            _ => wgpu::PrimitiveTopology::TriangleStrip,
        }
    }
}

/// The pipelines every kind needs up front: opaque colour and id; the transparent passes'
/// pipelines are made on first use (see `crate::transparency`).
pub struct Pipelines {
    /// Opaque colour pass.
    pub opaque: wgpu::RenderPipeline,
    /// Id pass.
    pub pick: wgpu::RenderPipeline,
}

/// How one object pipeline differs from the others of its kind.
pub struct PipelineSpec<'a> {
    /// The composed shader module of the kind.
    pub module: &'a wgpu::ShaderModule,
    /// The pipeline layout (object layouts, plus the peel textures for depth peeling).
    pub layout: &'a wgpu::PipelineLayout,
    /// Fragment entry point.
    pub fs: &'a str,
    /// Colour targets.
    pub targets: &'a [Option<wgpu::ColorTargetState>],
    /// Depth writes on.
    pub depth_write: bool,
    /// Override constants (`FACE`, `OPAQUE_OUT`).
    pub constants: &'a [(&'a str, f64)],
}

/// Builds one pipeline of `kind` with depth test less-or-equal.
pub fn object_pipeline(
    device: &wgpu::Device,
    kind: Kind,
    spec: &PipelineSpec,
) -> wgpu::RenderPipeline {
    let buffers = kind.layouts();
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.fs),
        layout: Some(spec.layout),
        vertex: wgpu::VertexState {
            module: spec.module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: kind.topology(),
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(spec.depth_write),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: spec.module,
            entry_point: Some(spec.fs),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: spec.constants,
                ..Default::default()
            },
            targets: spec.targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Bind group layouts shared by all pipelines.
pub struct Layouts {
    /// Group 0: frame uniforms.
    pub frame: wgpu::BindGroupLayout,
    /// Group 1: object uniforms, colour texture, instance uniforms (dynamic offset).
    pub object: wgpu::BindGroupLayout,
    /// The pipeline layout over both.
    pub pipeline: wgpu::PipelineLayout,
    /// Group 2 of text pipelines: the font atlas.
    pub atlas: wgpu::BindGroupLayout,
    /// The pipeline layout of text: both groups plus the atlas.
    pub text_pipeline: wgpu::PipelineLayout,
}

/// Stride of one instance's slot in the instance uniform buffer.
pub const INSTANCE_STRIDE: u64 = 256;

/// The `Instance` uniform block of `common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct InstanceUniforms {
    /// Model matrix.
    pub model: Mat4,
    /// Inverse transpose of the model matrix.
    pub normal_mat: Mat4,
    /// Instance index.
    pub ids: [u32; 4],
    /// Uniform scale of the model matrix.
    pub scale: [f32; 4],
}

impl Layouts {
    /// Creates the layouts.
    pub fn new(device: &wgpu::Device) -> Layouts {
        let frame = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[crate::layout::uniform_entry(
                0,
                wgpu::ShaderStages::VERTEX_FRAGMENT,
                false,
            )],
        });
        let object = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[
                crate::layout::uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT, false),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                crate::layout::uniform_entry(2, wgpu::ShaderStages::VERTEX_FRAGMENT, true),
            ],
        });
        let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ferromol"),
            bind_group_layouts: &[Some(&frame), Some(&object)],
            immediate_size: 0,
        });
        let atlas = text::atlas_layout(device);
        let text_pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ferromol text"),
            bind_group_layouts: &[Some(&frame), Some(&object), Some(&atlas)],
            immediate_size: 0,
        });
        Layouts {
            frame,
            object,
            pipeline,
            atlas,
            text_pipeline,
        }
    }
}

/// Builds the opaque and id pipelines of `kind`; `conservative_depth` picks the early-depth
/// sphere shaders (the device must have `SHADER_EARLY_DEPTH_TEST`).
pub fn create_pipelines(
    device: &wgpu::Device,
    layouts: &Layouts,
    kind: Kind,
    conservative_depth: bool,
) -> Result<Pipelines> {
    let module = shader::create_module(device, &kind.variant(conservative_depth))?;
    // Text samples its glyph atlas from an extra bind group.
    let layout = if kind == Kind::Text {
        &layouts.text_pipeline
    } else {
        &layouts.pipeline
    };
    let make = |fs: &str, format| {
        object_pipeline(
            device,
            kind,
            &PipelineSpec {
                module: &module,
                layout,
                fs,
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                depth_write: true,
                constants: &[],
            },
        )
    };
    Ok(Pipelines {
        opaque: make("fs_main", COLOR_FORMAT),
        pick: make("fs_pick", PICK_FORMAT),
    })
}

/// Which pipeline kind, packed geometry and shader flags a primitive needs.
pub fn prepare(primitive: &Primitive) -> (Kind, Geometry, u32, f32) {
    match primitive {
        Primitive::Spheres {
            centers,
            radii,
            groups,
        } => {
            let kind = if groups.is_some() {
                Kind::SpheresGrouped
            } else {
                Kind::Spheres
            };
            (
                kind,
                spheres::pack(centers, radii, groups.as_deref()),
                0,
                0.0,
            )
        }
        Primitive::Cylinders {
            starts,
            ends,
            radii,
            caps,
            groups,
        } => {
            let flags = match caps {
                CylinderCaps::None => 0,
                CylinderCaps::Flat => styling::FLAG_CAP_FLAT,
                CylinderCaps::Round => styling::FLAG_CAP_ROUND,
            };
            (
                Kind::Cylinders,
                cylinders::pack(starts, ends, radii, groups.as_deref()),
                flags,
                0.0,
            )
        }
        Primitive::Mesh {
            positions,
            normals,
            indices,
            groups,
        } => (
            Kind::Mesh,
            mesh::pack(positions, normals.as_deref(), indices, groups.as_deref()),
            0,
            0.0,
        ),
        Primitive::Points {
            positions,
            size_px,
            groups,
        } => (
            Kind::Points,
            points::pack(positions, groups.as_deref()),
            0,
            *size_px,
        ),
        Primitive::Lines {
            starts,
            ends,
            width_px,
            groups,
        } => (
            Kind::Lines,
            lines::pack(starts, ends, groups.as_deref()),
            0,
            *width_px,
        ),
        Primitive::Text {
            labels,
            size,
            offset,
            background,
            padding,
            groups,
        } => {
            let (flags, em) = text::size_params(size);
            (
                Kind::Text,
                text::pack(labels, *offset, *background, *padding, groups.as_deref()),
                flags,
                em,
            )
        }
    }
}

/// The GPU side of one render object.
pub struct GpuObject {
    /// Pipeline family.
    pub kind: Kind,
    /// Geometry buffers (never rewritten by restyling).
    pub vertex_buffers: Vec<wgpu::Buffer>,
    /// Index buffer for meshes.
    pub index_buffer: Option<wgpu::Buffer>,
    /// Vertices per draw.
    pub vertices: u32,
    /// Instances per draw.
    pub draw_instances: u32,
    /// Number of object instances (transforms).
    pub instance_count: u32,
    /// Object uniforms.
    pub object_buffer: wgpu::Buffer,
    /// Colour data texture and its colour count.
    pub colors: (wgpu::Texture, usize),
    /// Instance uniforms, one 256-byte slot per instance.
    pub instance_buffer: wgpu::Buffer,
    /// Group 1 bind group.
    pub bind_group: wgpu::BindGroup,
    /// Group 2 bind group of kinds that have one (text: the font atlas).
    pub extra_bind_group: Option<wgpu::BindGroup>,
    /// Primitive-specific shader flags.
    pub extra_flags: u32,
    /// Pixel size for points and lines.
    pub pixel_size: f32,
    /// World-space centre of the bounds (for back-to-front sorting).
    pub center: [f32; 3],
    /// Drawn in the transparent passes (opacity below 1 or x-ray).
    pub transparent: bool,
    /// How its back faces are drawn when transparent.
    pub backfaces: ferromol_data::scene::Backfaces,
    /// Drawn at all.
    pub visible: bool,
    /// Drawn in the id pass.
    pub pickable: bool,
    /// Bytes of geometry uploaded.
    pub geometry_bytes: u64,
}

fn instance_uniforms(instances: &[Mat4]) -> Vec<u8> {
    let mut out = vec![0u8; instances.len() * INSTANCE_STRIDE as usize];
    for (i, m) in instances.iter().enumerate() {
        let inv = math::invert(m).unwrap_or(math::IDENTITY);
        let mut normal_mat = math::transpose(&inv);
        normal_mat[3] = [0.0, 0.0, 0.0, 1.0];
        for col in normal_mat.iter_mut().take(3) {
            col[3] = 0.0;
        }
        let scale = math::length([m[0][0], m[0][1], m[0][2]]);
        let u = InstanceUniforms {
            model: *m,
            normal_mat,
            ids: [i as u32, 0, 0, 0],
            scale: [scale, 0.0, 0.0, 0.0],
        };
        let o = i * INSTANCE_STRIDE as usize;
        out[o..o + std::mem::size_of::<InstanceUniforms>()].copy_from_slice(bytemuck::bytes_of(&u));
    }
    out
}

impl GpuObject {
    /// Uploads `object` (geometry, styling, instances) as object number `id`.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        id: u32,
        object: &RenderObject,
    ) -> GpuObject {
        let (kind, geom, extra_flags, pixel_size) = prepare(&object.primitive);
        let mut geometry_bytes = 0u64;
        let vertex_buffers: Vec<wgpu::Buffer> = geom
            .buffers
            .iter()
            .map(|b| {
                geometry_bytes += b.len() as u64;
                // Zero-length buffers are invalid as vertex buffers; empty objects draw nothing anyway.
                let contents: &[u8] = if b.is_empty() { &[0u8; 16] } else { b };
                upload_buffer(
                    device,
                    queue,
                    &wgpu::util::BufferInitDescriptor {
                        label: Some("geometry"),
                        contents,
                        usage: wgpu::BufferUsages::VERTEX,
                    },
                )
            })
            .collect();
        let index_buffer = geom.indices.as_ref().map(|b| {
            geometry_bytes += b.len() as u64;
            let contents: &[u8] = if b.is_empty() { &[0u8; 16] } else { b };
            upload_buffer(
                device,
                queue,
                &wgpu::util::BufferInitDescriptor {
                    label: Some("indices"),
                    contents,
                    usage: wgpu::BufferUsages::INDEX,
                },
            )
        });
        let transforms = object.instance_transforms();
        let object_buffer = upload_buffer(
            device,
            queue,
            &wgpu::util::BufferInitDescriptor {
                label: Some("object"),
                contents: bytemuck::bytes_of(&styling::object_uniforms(
                    id,
                    &object.style,
                    &object.flags,
                    extra_flags,
                    pixel_size,
                )),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            },
        );
        let (_, colors) = styling::style_colors(&object.style);
        let color_tex = styling::create_color_texture(device, queue, &colors);
        let instance_buffer = upload_buffer(
            device,
            queue,
            &wgpu::util::BufferInitDescriptor {
                label: Some("instances"),
                contents: &instance_uniforms(&transforms),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            },
        );
        let bind_group = Self::bind(
            device,
            layouts,
            &object_buffer,
            &color_tex,
            &instance_buffer,
        );
        let extra_bind_group =
            (kind == Kind::Text).then(|| text::atlas_bind_group(device, queue, &layouts.atlas));
        GpuObject {
            kind,
            extra_bind_group,
            vertex_buffers,
            index_buffer,
            vertices: geom.vertices,
            draw_instances: geom.instances,
            instance_count: transforms.len() as u32,
            object_buffer,
            colors: (color_tex, colors.len()),
            instance_buffer,
            bind_group,
            extra_flags,
            pixel_size,
            center: object.bounds().center(),
            // Labels blend their own edges in the opaque pass; the OIT passes know no atlas.
            transparent: object.is_transparent() && kind != Kind::Text,
            backfaces: object.flags.backfaces,
            visible: object.flags.visible,
            pickable: object.flags.pickable,
            geometry_bytes,
        }
    }

    fn bind(
        device: &wgpu::Device,
        layouts: &Layouts,
        object_buffer: &wgpu::Buffer,
        color_tex: &wgpu::Texture,
        instance_buffer: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        let view = color_tex.create_view(&Default::default());
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object"),
            layout: &layouts.object,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: object_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: instance_buffer,
                        offset: 0,
                        size: wgpu::BufferSize::new(std::mem::size_of::<InstanceUniforms>() as u64),
                    }),
                },
            ],
        })
    }

    /// Rewrites only the styling (uniform block and colour texture); returns bytes written.
    pub fn restyle(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        id: u32,
        style: &ferromol_data::scene::Style,
        flags: &ferromol_data::scene::ObjectFlags,
    ) -> u64 {
        let u = styling::object_uniforms(id, style, flags, self.extra_flags, self.pixel_size);
        queue.write_buffer(&self.object_buffer, 0, bytemuck::bytes_of(&u));
        let (_, colors) = styling::style_colors(style);
        if styling::color_texture_size(colors.len()) == styling::color_texture_size(self.colors.1) {
            styling::write_color_texture(queue, &self.colors.0, &colors);
        } else {
            let tex = styling::create_color_texture(device, queue, &colors);
            self.bind_group = Self::bind(
                device,
                layouts,
                &self.object_buffer,
                &tex,
                &self.instance_buffer,
            );
            self.colors.0 = tex;
        }
        self.colors.1 = colors.len();
        self.transparent = (style.alpha < 1.0 || flags.xray != ferromol_data::scene::Xray::Off)
            && self.kind != Kind::Text;
        (std::mem::size_of::<ObjectUniforms>() + styling::color_bytes(&colors).len()) as u64
    }

    /// Records the draws of this object (one per instance) into `pass`; the pipeline is set.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.draw_instances == 0 || self.vertices == 0 {
            return;
        }
        for (slot, b) in self.vertex_buffers.iter().enumerate() {
            pass.set_vertex_buffer(slot as u32, b.slice(..));
        }
        if let Some(ib) = &self.index_buffer {
            pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
        }
        if let Some(g) = &self.extra_bind_group {
            pass.set_bind_group(2, g, &[]);
        }
        for i in 0..self.instance_count {
            pass.set_bind_group(1, &self.bind_group, &[(i as u64 * INSTANCE_STRIDE) as u32]);
            if self.index_buffer.is_some() {
                pass.draw_indexed(0..self.vertices, 0, 0..self.draw_instances);
            } else {
                pass.draw(0..self.vertices, 0..self.draw_instances);
            }
        }
    }
}

/// A buffer holding `desc.contents`, written through the queue rather than mapped at
/// creation: headless browsers' WebGPU (chromium on SwiftShader) refuses mapped creation.
fn upload_buffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    desc: &wgpu::util::BufferInitDescriptor,
) -> wgpu::Buffer {
    let align = wgpu::COPY_BUFFER_ALIGNMENT as usize;
    let size = desc.contents.len().div_ceil(align).max(1) * align;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: desc.label,
        size: size as u64,
        usage: desc.usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    if size == desc.contents.len() {
        queue.write_buffer(&buffer, 0, desc.contents);
    } else {
        let mut padded = desc.contents.to_vec();
        padded.resize(size, 0);
        queue.write_buffer(&buffer, 0, &padded);
    }
    buffer
}
