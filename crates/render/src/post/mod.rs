//! Screen-space post-processing after the colour pass: ambient occlusion, outlines, FXAA and
//! temporal multisampling (jittered frames averaged in a float target).
//!
//! Every pass is a full-target triangle sharing one bind-group layout; tiles are drawn with
//! a guard band of [`PostSettings::guard_px`] pixels so effects read the same neighbours as
//! in a one-shot render, and noise is keyed on full-image pixels.

pub mod fxaa;
pub mod outline;
pub mod ssao;

pub use outline::OutlineSettings;
pub use ssao::SsaoSettings;

use crate::error::Result;
use crate::shader::{self, ShaderVariant};
use crate::target::COLOR_FORMAT;
use ferromol_data::scene::Mat4;

/// Float format of the temporal accumulation target.
pub const ACCUM_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of the occlusion targets.
pub const AO_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

/// Which screen-space effects run after the colour pass (render settings, not scene data).
#[derive(Clone, Debug, PartialEq)]
pub struct PostSettings {
    /// Ambient occlusion; `None` off.
    pub ssao: Option<SsaoSettings>,
    /// Depth outlines; `None` off.
    pub outline: Option<OutlineSettings>,
    /// FXAA antialiasing (stands in for Mol*'s SMAA).
    pub fxaa: bool,
    /// Jittered frames averaged per image (1: no temporal multisampling).
    pub samples: u32,
}

impl Default for PostSettings {
    /// Mol*'s defaults: occlusion on, outlines off, antialiasing on (FXAA for SMAA), 1 sample.
    fn default() -> PostSettings {
        PostSettings {
            ssao: Some(SsaoSettings::default()),
            outline: None,
            fxaa: true,
            samples: 1,
        }
    }
}

impl PostSettings {
    /// No post-processing at all: the raw colour pass.
    pub fn off() -> PostSettings {
        PostSettings {
            ssao: None,
            outline: None,
            fxaa: false,
            samples: 1,
        }
    }

    /// Whether any pass runs after the colour pass.
    pub fn any(&self) -> bool {
        self.ssao.is_some() || self.outline.is_some() || self.fxaa || self.samples > 1
    }

    /// Pixels a tile must be extended by so its effects match a one-shot render.
    pub fn guard_px(&self) -> u32 {
        self.ssao.as_ref().map_or(0, |s| s.guard_px())
            + self.outline.as_ref().map_or(0, |o| o.guard_px())
            + if self.fxaa { fxaa::GUARD_PX } else { 0 }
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

/// The `Post` uniform block of `post_common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PostUniforms {
    proj: Mat4,
    inv_proj: Mat4,
    size: [f32; 4],
    origin: [f32; 4],
    ssao: [f32; 4],
    ssao2: [f32; 4],
    radii: [f32; 4],
    outline: [f32; 4],
    outline_color: [f32; 4],
    fog: [f32; 4],
}

/// Post-processing textures of one size.
struct PostTargets {
    width: u32,
    height: u32,
    ao: [(wgpu::Texture, wgpu::TextureView); 2],
    color: [(wgpu::Texture, wgpu::TextureView); 2],
    accum: (wgpu::Texture, wgpu::TextureView),
}

fn make(
    device: &wgpu::Device,
    w: u32,
    h: u32,
    f: wgpu::TextureFormat,
) -> (wgpu::Texture, wgpu::TextureView) {
    let t = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("post"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: f,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let v = t.create_view(&Default::default());
    (t, v)
}

/// One frame's inputs to the chain.
pub struct FrameInputs<'a> {
    /// The scene's colour (RGBA8).
    pub color: &'a wgpu::TextureView,
    /// The scene's depth.
    pub depth: &'a wgpu::TextureView,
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
    /// The nearest transparent layer (depth and opacity), when transparent objects were
    /// drawn: occlusion and outlines include it.
    pub layer: Option<crate::transparency::TransparentLayer<'a>>,
}

/// Pipelines and textures of the post-processing chain.
pub struct Post {
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    uniforms: wgpu::Buffer,
    ao: wgpu::RenderPipeline,
    blur_x: wgpu::RenderPipeline,
    blur_y: wgpu::RenderPipeline,
    composite: wgpu::RenderPipeline,
    fxaa: wgpu::RenderPipeline,
    accum: wgpu::RenderPipeline,
    resolve: wgpu::RenderPipeline,
    targets: Option<PostTargets>,
    timer: Option<Timer>,
    /// A 1×1 opacity standing in when a frame has no transparent layer.
    no_layer: wgpu::TextureView,
}

/// The passes [`Post::gpu_times`] reports, in order.
pub const TIMED_PASSES: [&str; 6] = [
    "ssao",
    "blur_x",
    "blur_y",
    "composite",
    "fxaa",
    "accumulate",
];

/// GPU timestamp queries around each post pass (devices with `TIMESTAMP_QUERY`).
struct Timer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    /// Nanoseconds per tick.
    period: f64,
    /// Which passes the last frame ran.
    ran: [bool; 6],
}

/// The post shader files (each validated by `tests/shaders.rs`) with their fragment entries.
pub const SHADERS: &[(&str, &[&str])] = &[
    ("post_ssao.wgsl", &["fs_ao", "fs_blur_x", "fs_blur_y"]),
    ("post_composite.wgsl", &["fs_composite"]),
    ("post_fxaa.wgsl", &["fs_fxaa"]),
    ("post_accum.wgsl", &["fs_accum", "fs_resolve"]),
];

fn tex_entry(binding: u32, sample_type: wgpu::TextureSampleType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

impl Post {
    /// Creates the chain's pipelines on `device`.
    pub fn new(device: &wgpu::Device) -> Result<Post> {
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post"),
            entries: &[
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
                tex_entry(1, wgpu::TextureSampleType::Depth),
                tex_entry(2, float),
                tex_entry(3, float),
                wgpu::BindGroupLayoutEntry {
                    binding: 4,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                // The transparent layer: nearest depth and its opacity.
                tex_entry(5, wgpu::TextureSampleType::Depth),
                tex_entry(6, float),
            ],
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("post"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = |file: &'static str| {
            shader::create_module(device, &ShaderVariant { file, defines: &[] })
        };
        let ssao = module("post_ssao.wgsl")?;
        let composite = module("post_composite.wgsl")?;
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
        Ok(Post {
            sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("post"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            }),
            uniforms: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("post"),
                size: std::mem::size_of::<PostUniforms>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            ao: pipe(&ssao, "fs_ao", AO_FORMAT, None),
            blur_x: pipe(&ssao, "fs_blur_x", AO_FORMAT, None),
            blur_y: pipe(&ssao, "fs_blur_y", AO_FORMAT, None),
            composite: pipe(&composite, "fs_composite", COLOR_FORMAT, None),
            fxaa: pipe(&fxaa, "fs_fxaa", COLOR_FORMAT, None),
            accum: pipe(&accum, "fs_accum", ACCUM_FORMAT, additive),
            resolve: pipe(&accum, "fs_resolve", COLOR_FORMAT, None),
            layout,
            targets: None,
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
            let n = 2 * TIMED_PASSES.len() as u32;
            let size = n as u64 * 8;
            let buf = |usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("post timing"),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            self.timer = Some(Timer {
                set: device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("post timing"),
                    ty: wgpu::QueryType::Timestamp,
                    count: n,
                }),
                resolve: buf(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
                read: buf(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
                period: queue.get_timestamp_period() as f64,
                ran: [false; 6],
            });
        }
        true
    }

    /// GPU milliseconds of each of [`TIMED_PASSES`] in the last frame encoded (`None`: timing
    /// off; 0 for passes that did not run). Waits for the GPU.
    pub fn gpu_times(&self, device: &wgpu::Device) -> Option<[f64; 6]> {
        let t = self.timer.as_ref()?;
        let slice = t.read.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .ok()?;
        rx.recv().ok()?.ok()?;
        let ticks: Vec<u64> = {
            let data = slice.get_mapped_range();
            data.chunks(8)
                .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect()
        };
        t.read.unmap();
        let mut out = [0.0; 6];
        for (i, o) in out.iter_mut().enumerate() {
            if t.ran[i] {
                *o = ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64 * t.period * 1e-6;
            }
        }
        Some(out)
    }

    fn ensure(&mut self, device: &wgpu::Device, w: u32, h: u32) {
        if self
            .targets
            .as_ref()
            .is_none_or(|t| t.width < w || t.height < h)
        {
            self.targets = Some(PostTargets {
                width: w,
                height: h,
                ao: [make(device, w, h, AO_FORMAT), make(device, w, h, AO_FORMAT)],
                color: [
                    make(device, w, h, COLOR_FORMAT),
                    make(device, w, h, COLOR_FORMAT),
                ],
                accum: make(device, w, h, ACCUM_FORMAT),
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
        self.ensure(device, frame.width, frame.height);
        let u = uniforms(settings, frame);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let t = self.targets.as_ref().expect("ensured");
        let bind = |color: &wgpu::TextureView, aux: &wgpu::TextureView| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("post"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.uniforms.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(frame.depth),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(color),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::TextureView(aux),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: wgpu::BindingResource::Sampler(&self.sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 5,
                        resource: wgpu::BindingResource::TextureView(
                            frame.layer.as_ref().map_or(frame.depth, |l| l.depth),
                        ),
                    },
                    wgpu::BindGroupEntry {
                        binding: 6,
                        resource: wgpu::BindingResource::TextureView(
                            frame.layer.as_ref().map_or(&self.no_layer, |l| l.opacity),
                        ),
                    },
                ],
            })
        };
        let (w, h) = (frame.width, frame.height);
        let timer = self.timer.as_ref();
        let mut ran = [false; 6];
        let mut pass = |enc: &mut wgpu::CommandEncoder,
                        slot: usize,
                        pipe: &wgpu::RenderPipeline,
                        bg: &wgpu::BindGroup,
                        out: &wgpu::TextureView,
                        load: wgpu::LoadOp<wgpu::Color>| {
            let mut p = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("post"),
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
                timestamp_writes: timer.map(|t| wgpu::RenderPassTimestampWrites {
                    query_set: &t.set,
                    beginning_of_pass_write_index: Some(2 * slot as u32),
                    end_of_pass_write_index: Some(2 * slot as u32 + 1),
                }),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            ran[slot] = true;
            p.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
            p.set_scissor_rect(0, 0, w, h);
            p.set_pipeline(pipe);
            p.set_bind_group(0, bg, &[]);
            p.draw(0..3, 0..1);
        };
        let clear = wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT);
        // Which colour texture holds the current result: None = the scene's.
        let mut cur: Option<usize> = None;
        if settings.ssao.is_some() {
            pass(
                enc,
                0,
                &self.ao,
                &bind(frame.color, &t.ao[1].1),
                &t.ao[0].1,
                clear,
            );
            pass(
                enc,
                1,
                &self.blur_x,
                &bind(frame.color, &t.ao[0].1),
                &t.ao[1].1,
                clear,
            );
            pass(
                enc,
                2,
                &self.blur_y,
                &bind(frame.color, &t.ao[1].1),
                &t.ao[0].1,
                clear,
            );
        }
        if settings.ssao.is_some() || settings.outline.is_some() {
            pass(
                enc,
                3,
                &self.composite,
                &bind(frame.color, &t.ao[0].1),
                &t.color[0].1,
                clear,
            );
            cur = Some(0);
        }
        let view = |c: Option<usize>| c.map_or(frame.color, |i| &t.color[i].1);
        if settings.fxaa {
            let dst = cur.map_or(0, |i| 1 - i);
            pass(
                enc,
                4,
                &self.fxaa,
                &bind(view(cur), &t.ao[0].1),
                &t.color[dst].1,
                clear,
            );
            cur = Some(dst);
        }
        if settings.samples > 1 {
            let load = if frame.sample == 0 {
                clear
            } else {
                wgpu::LoadOp::Load
            };
            pass(
                enc,
                5,
                &self.accum,
                &bind(view(cur), &t.ao[0].1),
                &t.accum.1,
                load,
            );
        }
        if let Some(tm) = self.timer.as_mut() {
            let n = 2 * TIMED_PASSES.len() as u32;
            enc.resolve_query_set(&tm.set, 0..n, &tm.resolve, 0);
            enc.copy_buffer_to_buffer(&tm.resolve, 0, &tm.read, 0, n as u64 * 8);
            tm.ran = ran;
        }
        let t = self.targets.as_ref().expect("ensured");
        if settings.samples > 1 {
            return Some(&t.accum.0);
        }
        cur.map(|i| &t.color[i].0)
    }

    /// Resolves the accumulated samples into an RGBA8 texture and returns it.
    pub fn resolve(
        &mut self,
        device: &wgpu::Device,
        enc: &mut wgpu::CommandEncoder,
        depth: &wgpu::TextureView,
        width: u32,
        height: u32,
    ) -> &wgpu::Texture {
        let t = self.targets.as_ref().expect("encode ran before resolve");
        let bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("resolve"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(depth),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&t.color[0].1),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&t.accum.1),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::TextureView(depth),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::TextureView(&self.no_layer),
                },
            ],
        });
        {
            let mut p = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("resolve"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &t.color[1].1,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            p.set_viewport(0.0, 0.0, width as f32, height as f32, 0.0, 1.0);
            p.set_scissor_rect(0, 0, width, height);
            p.set_pipeline(&self.resolve);
            p.set_bind_group(0, &bg, &[]);
            p.draw(0..3, 0..1);
        }
        &t.color[1].0
    }
}

fn uniforms(s: &PostSettings, f: &FrameInputs) -> PostUniforms {
    let inv_proj =
        ferromol_data::scene::math::invert(&f.proj).unwrap_or(ferromol_data::scene::math::IDENTITY);
    let (w, h) = (f.width as f32, f.height as f32);
    let mut u = PostUniforms {
        proj: f.proj,
        inv_proj,
        size: [w, h, 1.0 / w, 1.0 / h],
        origin: [
            f.origin[0] as f32,
            f.origin[1] as f32,
            f.sample as f32,
            1.0 / s.samples.max(1) as f32,
        ],
        ssao: [0.0; 4],
        ssao2: [0.0; 4],
        radii: [0.0; 4],
        outline: [0.0; 4],
        outline_color: [0.0; 4],
        fog: f.fog.map_or([0.0; 4], |[a, b]| [a, b, 1.0, 0.0]),
    };
    if let Some(a) = &s.ssao {
        let (radii, n) = a.radii();
        u.ssao = [a.max_radius(), a.bias, a.intensity, a.samples.max(1) as f32];
        if n == 0.0 {
            u.ssao[0] = a.radius;
        }
        u.ssao2 = [
            a.blur_kernel.max(1) as f32,
            n,
            a.max_radius_px.max(1.0),
            0.0,
        ];
        u.radii = radii;
        u.outline[3] = 1.0;
    }
    if let Some(o) = &s.outline {
        u.outline[0] = o.scale;
        u.outline[1] = o.threshold;
        u.outline[2] = 1.0;
        u.outline_color = o.color;
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_molstar() {
        let p = PostSettings::default();
        let s = p.ssao.as_ref().expect("occlusion on by default");
        assert_eq!((s.samples, s.blur_kernel), (32, 15));
        assert!(p.outline.is_none() && p.fxaa && p.samples == 1);
        let o = OutlineSettings::default();
        assert_eq!((o.scale, o.threshold), (1.0, 0.33));
        assert_eq!(
            SsaoSettings::multi_scale().multi_scale,
            Some(vec![2.0, 5.0, 8.0, 11.0])
        );
        assert!(!PostSettings::off().any() && PostSettings::off().guard_px() == 0);
        // The guard covers the occlusion radius, blur and FXAA's edge search.
        assert!(p.guard_px() >= s.max_radius_px as u32 + s.blur_kernel / 2 + fxaa::GUARD_PX);
    }
}
