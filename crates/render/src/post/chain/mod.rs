//! The post-processing chain: pipelines, intermediate targets and the per-frame encoding.

mod emissive_pass;
mod resolve;

use super::timing::{slot, Timer, TIMED_PASSES};
use super::uniforms::{uniforms, PostUniforms};
use super::{smaa, Antialias, BloomSource, PostSettings, ACCUM_FORMAT, AO_FORMAT, BLOOM_LEVELS};
use crate::error::Result;
use crate::shader::{self, ShaderVariant};
use crate::target::COLOR_FORMAT;
use ferromol_data::scene::Mat4;

use crate::texture::{texture_2d, texture_with_view, Tex, DATA_USAGE, TARGET_USAGE};

/// Post-processing textures of one size (at least the drawn size).
struct PostTargets {
    width: u32,
    height: u32,
    ao: [Tex; 2],
    color: [Tex; 2],
    accum: Tex,
    edges: Tex,
    weights: Tex,
    /// Depth of field: circle of confusion and distance per pixel.
    coc: Tex,
}

/// The bloom chain of one drawn size: per level a downsampled and an upsampled texture.
struct BloomTargets {
    size: (u32, u32),
    down: Vec<Tex>,
    up: Vec<Tex>,
}

fn make(device: &wgpu::Device, w: u32, h: u32, f: wgpu::TextureFormat) -> Tex {
    texture_with_view(device, "post", (w, h), f, TARGET_USAGE)
}

/// Size of bloom level `k` (level 0 is half the drawn size, rounded up so partial blocks at
/// the far edges keep their texel).
fn level_size(w: u32, h: u32, k: usize) -> (u32, u32) {
    let up = |v: u32| v.div_ceil(1 << (k + 1)).max(1);
    (up(w), up(h))
}

/// One frame's inputs to the chain.
pub struct FrameInputs<'a> {
    /// The scene's colour (RGBA8).
    pub color: &'a wgpu::TextureView,
    /// The scene's depth.
    pub depth: &'a wgpu::TextureView,
    /// The emissive objects' colour (emissive bloom), drawn into [`Post::emissive_views`].
    pub emissive: bool,
    /// Projection the frame was drawn with (tile and jitter included).
    pub proj: Mat4,
    /// Drawn size in pixels.
    pub width: u32,
    /// Drawn height in pixels.
    pub height: u32,
    /// Full-image pixel of the target's origin.
    pub origin: [u32; 2],
    /// Temporal sample index.
    pub sample: u32,
    /// Fog start and end (view distance) when the scene has fog.
    pub fog: Option<[f32; 2]>,
    /// Unit vector towards the first light, view space (screen-space shadows).
    pub light: [f32; 3],
    /// Distance from the eye to the camera target (depth of field's default focus).
    pub focus_distance: f32,
    /// The nearest transparent layer (depth and opacity), when transparent objects were
    /// drawn: occlusion and outlines include it.
    pub layer: Option<crate::transparency::TransparentLayer<'a>>,
}

/// Pipelines and textures of the post-processing chain.
pub struct Post {
    layout: wgpu::BindGroupLayout,
    sampler: Samplers,
    uniforms: wgpu::Buffer,
    /// Per bloom level: uniforms of the downsampling and upsampling passes.
    level_uniforms: Vec<[wgpu::Buffer; 2]>,
    ao: wgpu::RenderPipeline,
    blur_x: wgpu::RenderPipeline,
    blur_y: wgpu::RenderPipeline,
    composite: wgpu::RenderPipeline,
    dof: wgpu::RenderPipeline,
    dof_coc: wgpu::RenderPipeline,
    bloom_prefilter: wgpu::RenderPipeline,
    bloom_down: wgpu::RenderPipeline,
    bloom_up: wgpu::RenderPipeline,
    bloom_composite: wgpu::RenderPipeline,
    smaa_edges: wgpu::RenderPipeline,
    smaa_weights: wgpu::RenderPipeline,
    smaa_blend: wgpu::RenderPipeline,
    fxaa: wgpu::RenderPipeline,
    accum: wgpu::RenderPipeline,
    resolve: wgpu::RenderPipeline,
    area: Tex,
    targets: Option<PostTargets>,
    /// A 1×1 opacity standing in when a frame has no transparent layer.
    no_layer: wgpu::TextureView,
    bloom: Option<BloomTargets>,
    /// Emissive targets: the sum every emissive object adds, and one group's drawing.
    emissive: Option<(u32, u32, Tex, Tex)>,
    /// Adds a texture scaled by the blend constant (emissive groups by their strength).
    scale_add: wgpu::RenderPipeline,
    timer: Option<Timer>,
}

/// The full-screen shader files (post passes and the backdrop, each validated by
/// `tests/shaders.rs`) with their fragment entries.
pub const SHADERS: &[(&str, &[&str])] = &[
    ("background.wgsl", &["fs_background"]),
    ("post_ssao.wgsl", &["fs_ao", "fs_blur_x", "fs_blur_y"]),
    ("post_composite.wgsl", &["fs_composite"]),
    ("post_dof.wgsl", &["fs_dof_coc", "fs_dof"]),
    (
        "post_bloom.wgsl",
        &[
            "fs_bloom_prefilter",
            "fs_bloom_down",
            "fs_bloom_up",
            "fs_bloom_composite",
        ],
    ),
    (
        "post_smaa.wgsl",
        &["fs_smaa_edges", "fs_smaa_weights", "fs_smaa_blend"],
    ),
    ("post_fxaa.wgsl", &["fs_fxaa"]),
    ("post_accum.wgsl", &["fs_accum", "fs_resolve", "fs_copy"]),
];

/// The chain's samplers: the linear one of every pass, and where depth is bound as float
/// ([`DEPTH_AS_FLOAT`]) a nearest one for it at binding 7.
struct Samplers {
    lin: wgpu::Sampler,
    depth: Option<wgpu::Sampler>,
}

/// Define reading the depth textures as unfilterable float textures (see [`post_defines`]).
pub const DEPTH_AS_FLOAT: &str = "DEPTH_AS_FLOAT";

/// Shader defines of the post passes on an adapter. wgpu's GL backend (WebGL2, GLES) goes
/// through naga's GLSL output, where a `texture_depth_2d` is a shadow sampler that
/// `texelFetch` cannot read, and a depth texture read without a sampler keeps GL's default
/// linear filter, which leaves it incomplete (every read 0). There the depth textures are
/// bound as unfilterable float textures and sampled through a nearest sampler instead.
/// Every other backend keeps depth bindings and `textureLoad`.
pub fn post_defines(info: &wgpu::AdapterInfo) -> &'static [&'static str] {
    if info.backend == wgpu::Backend::Gl {
        &[DEPTH_AS_FLOAT]
    } else {
        &[]
    }
}

/// The chain's one bind group layout filled in: uniforms, depth, two colour inputs, the
/// sampler, and the transparent layer's depth and opacity.
#[allow(clippy::too_many_arguments)]
fn post_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    sampler: &Samplers,
    label: &str,
    ubuf: &wgpu::Buffer,
    depth: &wgpu::TextureView,
    (color, aux): (&wgpu::TextureView, &wgpu::TextureView),
    (layer_depth, layer_opacity): (&wgpu::TextureView, &wgpu::TextureView),
) -> wgpu::BindGroup {
    let view = wgpu::BindingResource::TextureView;
    let mut entries = vec![
        wgpu::BindGroupEntry {
            binding: 0,
            resource: ubuf.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 1,
            resource: view(depth),
        },
        wgpu::BindGroupEntry {
            binding: 2,
            resource: view(color),
        },
        wgpu::BindGroupEntry {
            binding: 3,
            resource: view(aux),
        },
        wgpu::BindGroupEntry {
            binding: 4,
            resource: wgpu::BindingResource::Sampler(&sampler.lin),
        },
        wgpu::BindGroupEntry {
            binding: 5,
            resource: view(layer_depth),
        },
        wgpu::BindGroupEntry {
            binding: 6,
            resource: view(layer_opacity),
        },
    ];
    if let Some(nearest) = &sampler.depth {
        entries.push(wgpu::BindGroupEntry {
            binding: 7,
            resource: wgpu::BindingResource::Sampler(nearest),
        });
    }
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

fn uniform_buffer(device: &wgpu::Device) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("post"),
        size: std::mem::size_of::<PostUniforms>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The precomputed SMAA area table as a texture.
fn area_texture(device: &wgpu::Device, queue: &wgpu::Queue) -> Tex {
    let n = smaa::AREA_SIZE;
    let size = wgpu::Extent3d {
        width: n,
        height: n,
        depth_or_array_layers: 1,
    };
    let t = texture_2d(
        device,
        "smaa area",
        (n, n),
        wgpu::TextureFormat::Rgba8Unorm,
        DATA_USAGE,
    );
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &t,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &smaa::area_texture(),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * n),
            rows_per_image: Some(n),
        },
        size,
    );
    let v = t.create_view(&Default::default());
    (t, v)
}

impl Post {
    /// Creates the chain's pipelines on `device`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Post> {
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let defines = post_defines(&device.adapter_info());
        let as_float = defines.contains(&DEPTH_AS_FLOAT);
        let depth = if as_float {
            wgpu::TextureSampleType::Float { filterable: false }
        } else {
            wgpu::TextureSampleType::Depth
        };
        let mut entries = vec![
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
            crate::layout::texture_entry(1, depth),
            crate::layout::texture_entry(2, float),
            crate::layout::texture_entry(3, float),
            wgpu::BindGroupLayoutEntry {
                binding: 4,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
            // The transparent layer: nearest depth and its opacity.
            crate::layout::texture_entry(5, depth),
            crate::layout::texture_entry(6, float),
        ];
        if as_float {
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 7,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                count: None,
            });
        }
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post"),
            entries: &entries,
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("post"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = |file: &'static str| {
            shader::create_module_with(device, &ShaderVariant { file, defines: &[] }, defines)
        };
        let ssao = module("post_ssao.wgsl")?;
        let composite = module("post_composite.wgsl")?;
        let dof = module("post_dof.wgsl")?;
        let bloom = module("post_bloom.wgsl")?;
        let smaa_m = module("post_smaa.wgsl")?;
        let fxaa = module("post_fxaa.wgsl")?;
        let accum = module("post_accum.wgsl")?;
        let pipe = |m: &wgpu::ShaderModule, entry: &str, format, blend| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(entry),
                layout: Some(&pl),
                vertex: wgpu::VertexState {
                    module: m,
                    entry_point: Some("vs_main"),
                    buffers: &[],
                    compilation_options: Default::default(),
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: m,
                    entry_point: Some(entry),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: Default::default(),
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let add = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
        let additive = Some(wgpu::BlendState {
            color: add,
            alpha: add,
        });
        let scale = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::Constant,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
        let scaled = wgpu::BlendState {
            color: scale,
            alpha: scale,
        };
        let rgba8 = wgpu::TextureFormat::Rgba8Unorm;
        Ok(Post {
            sampler: Samplers {
                lin: device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some("post"),
                    mag_filter: wgpu::FilterMode::Linear,
                    min_filter: wgpu::FilterMode::Linear,
                    ..Default::default()
                }),
                depth: as_float.then(|| {
                    device.create_sampler(&wgpu::SamplerDescriptor {
                        label: Some("post depth"),
                        ..Default::default()
                    })
                }),
            },
            uniforms: uniform_buffer(device),
            level_uniforms: (0..BLOOM_LEVELS)
                .map(|_| [uniform_buffer(device), uniform_buffer(device)])
                .collect(),
            ao: pipe(&ssao, "fs_ao", AO_FORMAT, None),
            blur_x: pipe(&ssao, "fs_blur_x", AO_FORMAT, None),
            blur_y: pipe(&ssao, "fs_blur_y", AO_FORMAT, None),
            composite: pipe(&composite, "fs_composite", COLOR_FORMAT, None),
            dof: pipe(&dof, "fs_dof", COLOR_FORMAT, None),
            dof_coc: pipe(&dof, "fs_dof_coc", ACCUM_FORMAT, None),
            bloom_prefilter: pipe(&bloom, "fs_bloom_prefilter", ACCUM_FORMAT, None),
            bloom_down: pipe(&bloom, "fs_bloom_down", ACCUM_FORMAT, None),
            bloom_up: pipe(&bloom, "fs_bloom_up", ACCUM_FORMAT, None),
            bloom_composite: pipe(&bloom, "fs_bloom_composite", COLOR_FORMAT, None),
            smaa_edges: pipe(&smaa_m, "fs_smaa_edges", rgba8, None),
            smaa_weights: pipe(&smaa_m, "fs_smaa_weights", rgba8, None),
            smaa_blend: pipe(&smaa_m, "fs_smaa_blend", COLOR_FORMAT, None),
            fxaa: pipe(&fxaa, "fs_fxaa", COLOR_FORMAT, None),
            accum: pipe(&accum, "fs_accum", ACCUM_FORMAT, additive),
            resolve: pipe(&accum, "fs_resolve", COLOR_FORMAT, None),
            scale_add: pipe(&accum, "fs_copy", COLOR_FORMAT, Some(scaled)),
            area: area_texture(device, queue),
            layout,
            targets: None,
            bloom: None,
            emissive: None,
            timer: None,
            no_layer: make(device, 1, 1, crate::transparency::OPACITY_FORMAT).1,
        })
    }

    /// Switches GPU timing of the post passes on or off; false when the device has no
    /// timestamp queries.
    pub fn set_timing(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, on: bool) -> bool {
        if !on || !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            self.timer = None;
            return !on;
        }
        if self.timer.is_none() {
            self.timer = Some(Timer::new(device, queue));
        }
        true
    }

    /// GPU milliseconds of each of [`TIMED_PASSES`] in the last frame encoded (`None`: timing
    /// off; 0 for passes that did not run). Waits for the GPU.
    pub fn gpu_times(&self, device: &wgpu::Device) -> Option<Vec<f64>> {
        self.timer.as_ref()?.read(device)
    }
    fn ensure(&mut self, device: &wgpu::Device, w: u32, h: u32, bloom: bool) {
        if self
            .targets
            .as_ref()
            .is_none_or(|t| t.width < w || t.height < h)
        {
            let rgba8 = wgpu::TextureFormat::Rgba8Unorm;
            self.targets = Some(PostTargets {
                width: w,
                height: h,
                ao: [make(device, w, h, AO_FORMAT), make(device, w, h, AO_FORMAT)],
                color: [
                    make(device, w, h, COLOR_FORMAT),
                    make(device, w, h, COLOR_FORMAT),
                ],
                accum: make(device, w, h, ACCUM_FORMAT),
                edges: make(device, w, h, rgba8),
                weights: make(device, w, h, rgba8),
                coc: make(device, w, h, ACCUM_FORMAT),
            });
        }
        if bloom && self.bloom.as_ref().is_none_or(|b| b.size != (w, h)) {
            let level = |k| {
                let (lw, lh) = level_size(w, h, k);
                make(device, lw, lh, ACCUM_FORMAT)
            };
            self.bloom = Some(BloomTargets {
                size: (w, h),
                down: (0..BLOOM_LEVELS).map(level).collect(),
                up: (0..BLOOM_LEVELS).map(level).collect(),
            });
        }
    }

    /// Encodes the chain for one frame of `settings`; returns which texture holds the result
    /// (`None`: the scene colour itself, nothing ran). With several samples the frame is
    /// added to the accumulation target and [`Post::resolve`] produces the image.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        enc: &mut wgpu::CommandEncoder,
        settings: &PostSettings,
        frame: &FrameInputs,
    ) -> Option<&wgpu::Texture> {
        if !settings.any() {
            return None;
        }
        let (w, h) = (frame.width, frame.height);
        self.ensure(device, w, h, settings.bloom.is_some());
        let u = uniforms(settings, frame);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        if let Some(b) = &settings.bloom {
            for (k, bufs) in self.level_uniforms.iter().enumerate() {
                let src = if k == 0 {
                    (w, h)
                } else {
                    level_size(w, h, k - 1)
                };
                let (lw, lh) = level_size(w, h, k);
                let mut d = u;
                d.size = [lw as f32, lh as f32, 1.0 / lw as f32, 1.0 / lh as f32];
                d.level = [src.0 as f32, src.1 as f32, lw as f32, lh as f32];
                queue.write_buffer(&bufs[0], 0, bytemuck::bytes_of(&d));
                let mut up = d;
                up.level2 = [
                    b.level_weight(k),
                    if k + 1 < BLOOM_LEVELS { 1.0 } else { 0.0 },
                    0.0,
                    0.0,
                ];
                queue.write_buffer(&bufs[1], 0, bytemuck::bytes_of(&up));
            }
        }
        let t = self.targets.as_ref().expect("ensured");
        let layer = (
            frame.layer.as_ref().map_or(frame.depth, |l| l.depth),
            frame.layer.as_ref().map_or(&self.no_layer, |l| l.opacity),
        );
        let bind = |ubuf: &wgpu::Buffer, color: &wgpu::TextureView, aux: &wgpu::TextureView| {
            post_bind_group(
                device,
                &self.layout,
                &self.sampler,
                "post",
                ubuf,
                frame.depth,
                (color, aux),
                layer,
            )
        };
        let main = &self.uniforms;
        let timer = self.timer.as_ref();
        let mut ran = [false; TIMED_PASSES.len()];
        // One full-target draw; `first`/`last` place the slot's timestamps around the
        // passes of a multi-pass effect.
        let mut pass = |enc: &mut wgpu::CommandEncoder,
                        slot: usize,
                        (first, last): (bool, bool),
                        pipe: &wgpu::RenderPipeline,
                        bg: &wgpu::BindGroup,
                        out: &wgpu::TextureView,
                        size: (u32, u32),
                        load: wgpu::LoadOp<wgpu::Color>| {
            let mut p = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(TIMED_PASSES[slot]),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: out,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: timer.filter(|_| first || last).map(|t| {
                    wgpu::RenderPassTimestampWrites {
                        query_set: &t.set,
                        beginning_of_pass_write_index: first.then_some(2 * slot as u32),
                        end_of_pass_write_index: last.then_some(2 * slot as u32 + 1),
                    }
                }),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            ran[slot] = true;
            p.set_viewport(0.0, 0.0, size.0 as f32, size.1 as f32, 0.0, 1.0);
            p.set_scissor_rect(0, 0, size.0, size.1);
            p.set_pipeline(pipe);
            p.set_bind_group(0, bg, &[]);
            p.draw(0..3, 0..1);
        };
        let one = (true, true);
        let full = (w, h);
        let clear = wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT);
        // Which colour texture holds the current result: None = the scene's.
        let mut cur: Option<usize> = None;
        let next = |c: Option<usize>| c.map_or(0, |i| 1 - i);
        let view = |c: Option<usize>| c.map_or(frame.color, |i| &t.color[i].1);
        if settings.ssao.is_some() {
            let (a0, a1) = (&t.ao[0].1, &t.ao[1].1);
            let c = frame.color;
            pass(
                enc,
                slot::SSAO,
                one,
                &self.ao,
                &bind(main, c, a1),
                a0,
                full,
                clear,
            );
            let bx = bind(main, c, a0);
            pass(enc, slot::BLUR_X, one, &self.blur_x, &bx, a1, full, clear);
            let by = bind(main, c, a1);
            pass(enc, slot::BLUR_Y, one, &self.blur_y, &by, a0, full, clear);
        }
        if settings.composite() {
            let bg = bind(main, frame.color, &t.ao[0].1);
            let out = &t.color[0].1;
            pass(
                enc,
                slot::COMPOSITE,
                one,
                &self.composite,
                &bg,
                out,
                full,
                clear,
            );
            cur = Some(0);
        }
        if settings.dof.is_some() {
            let dst = next(cur);
            let (f, l) = ((true, false), (false, true));
            let bg = bind(main, view(cur), &t.ao[0].1);
            pass(enc, slot::DOF, f, &self.dof_coc, &bg, &t.coc.1, full, clear);
            let bg = bind(main, view(cur), &t.coc.1);
            pass(
                enc,
                slot::DOF,
                l,
                &self.dof,
                &bg,
                &t.color[dst].1,
                full,
                clear,
            );
            cur = Some(dst);
        }
        if let (Some(b), Some(bt)) = (&settings.bloom, self.bloom.as_ref()) {
            let src = match (b.source, frame.emissive, &self.emissive) {
                (BloomSource::Emissive, true, Some((_, _, e, _))) => &e.1,
                _ => view(cur),
            };
            let lu = &self.level_uniforms;
            let size = |k| level_size(w, h, k);
            let bg = bind(&lu[0][0], view(cur), src);
            let (pre, down, up) = (&self.bloom_prefilter, &self.bloom_down, &self.bloom_up);
            let f = (true, false);
            pass(enc, slot::BLOOM, f, pre, &bg, &bt.down[0].1, size(0), clear);
            let mid = (false, false);
            for (k, bufs) in lu.iter().enumerate().skip(1) {
                let bg = bind(&bufs[0], &bt.down[k - 1].1, &bt.down[k - 1].1);
                pass(
                    enc,
                    slot::BLOOM,
                    mid,
                    down,
                    &bg,
                    &bt.down[k].1,
                    size(k),
                    clear,
                );
            }
            for k in (0..BLOOM_LEVELS).rev() {
                let coarser = if k + 1 < BLOOM_LEVELS {
                    &bt.up[k + 1].1
                } else {
                    &bt.down[k].1
                };
                let bg = bind(&lu[k][1], &bt.down[k].1, coarser);
                pass(enc, slot::BLOOM, mid, up, &bg, &bt.up[k].1, size(k), clear);
            }
            let dst = next(cur);
            let bg = bind(main, view(cur), &bt.up[0].1);
            let last = (false, true);
            let out = &t.color[dst].1;
            pass(
                enc,
                slot::BLOOM,
                last,
                &self.bloom_composite,
                &bg,
                out,
                full,
                clear,
            );
            cur = Some(dst);
        }
        match settings.antialias {
            Antialias::Smaa => {
                let (e, wt) = (&t.edges.1, &t.weights.1);
                let bg = bind(main, view(cur), &t.ao[0].1);
                pass(
                    enc,
                    slot::SMAA_EDGES,
                    one,
                    &self.smaa_edges,
                    &bg,
                    e,
                    full,
                    clear,
                );
                let bg = bind(main, e, &self.area.1);
                pass(
                    enc,
                    slot::SMAA_WEIGHTS,
                    one,
                    &self.smaa_weights,
                    &bg,
                    wt,
                    full,
                    clear,
                );
                let dst = next(cur);
                let bg = bind(main, view(cur), wt);
                let out = &t.color[dst].1;
                pass(
                    enc,
                    slot::SMAA_BLEND,
                    one,
                    &self.smaa_blend,
                    &bg,
                    out,
                    full,
                    clear,
                );
                cur = Some(dst);
            }
            Antialias::Fxaa => {
                let dst = next(cur);
                let bg = bind(main, view(cur), &t.ao[0].1);
                pass(
                    enc,
                    slot::FXAA,
                    one,
                    &self.fxaa,
                    &bg,
                    &t.color[dst].1,
                    full,
                    clear,
                );
                cur = Some(dst);
            }
            Antialias::Off => {}
        }
        if settings.samples > 1 {
            let load = if frame.sample == 0 {
                clear
            } else {
                wgpu::LoadOp::Load
            };
            let bg = bind(main, view(cur), &t.ao[0].1);
            pass(
                enc,
                slot::ACCUM,
                one,
                &self.accum,
                &bg,
                &t.accum.1,
                full,
                load,
            );
        }
        if let Some(tm) = self.timer.as_mut() {
            tm.finish(enc, ran);
        }
        let t = self.targets.as_ref().expect("ensured");
        if settings.samples > 1 {
            return Some(&t.accum.0);
        }
        cur.map(|i| &t.color[i].0)
    }
}
