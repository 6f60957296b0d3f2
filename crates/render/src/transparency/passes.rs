//! Encoding of the transparent passes of one tile.

use super::pipelines::{textures_layout, Face, ObjectPipelines, Pass};
use super::targets::{OitTargets, PEEL_COLOR_FORMAT};
use crate::error::Result;
use crate::objects::GpuObject;
use crate::shader::{self, ShaderVariant};
use crate::target::COLOR_FORMAT;
use ferromol_data::scene::Backfaces;

/// A transparent object to draw (the caller orders them back to front).
pub type ObjectDraw<'a> = &'a GpuObject;

/// What every pass of a tile shares.
pub struct PassContext<'a> {
    /// The device.
    pub device: &'a wgpu::Device,
    /// Group 0 (frame uniforms).
    pub frame: &'a wgpu::BindGroup,
    /// Transparent objects, back to front.
    pub draws: &'a [ObjectDraw<'a>],
    /// Drawn size of the tile.
    pub size: [u32; 2],
    /// The opaque pass's depth (tested, never written).
    pub depth: &'a wgpu::TextureView,
}

/// The faces of a transparent object that its passes draw, far side first.
fn faces(o: &GpuObject) -> &'static [Face] {
    match o.backfaces {
        Backfaces::On => &[Face::Back, Face::Front],
        // Opaque back faces went to the opaque pass.
        Backfaces::Off | Backfaces::Opaque => &[Face::Front],
    }
}

/// The full-target passes: WBOIT resolve, back-layer blending and the final peel blend.
pub struct Composite {
    layout: wgpu::BindGroupLayout,
    wboit: wgpu::RenderPipeline,
    blend_back: wgpu::RenderPipeline,
    dpoit: wgpu::RenderPipeline,
}

impl Composite {
    /// Builds the pipelines.
    pub fn new(device: &wgpu::Device) -> Result<Composite> {
        let layout = textures_layout(device, "oit composite", 2);
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("oit composite"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = shader::create_module(
            device,
            &ShaderVariant {
                file: "oit_composite.wgsl",
                defines: &[],
            },
        )?;
        use wgpu::{BlendComponent as C, BlendFactor as F, BlendOperation as O};
        let comp = |src_factor, dst_factor| C {
            src_factor,
            dst_factor,
            operation: O::Add,
        };
        let straight = wgpu::BlendState {
            color: comp(F::SrcAlpha, F::OneMinusSrcAlpha),
            alpha: comp(F::One, F::OneMinusSrcAlpha),
        };
        let premultiplied = wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING;
        let pipe = |entry: &str, format, blend| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(entry),
                layout: Some(&pl),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    buffers: &[],
                    compilation_options: Default::default(),
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: Some(blend),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: Default::default(),
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        Ok(Composite {
            wboit: pipe("fs_wboit", COLOR_FORMAT, straight),
            blend_back: pipe("fs_blend_back", PEEL_COLOR_FORMAT, straight),
            dpoit: pipe("fs_dpoit", COLOR_FORMAT, premultiplied),
            layout,
        })
    }

    /// Draws `pipeline` over `out` reading `a` and `b`.
    fn run(
        &self,
        ctx: &PassContext,
        enc: &mut wgpu::CommandEncoder,
        pipeline: &wgpu::RenderPipeline,
        a: &wgpu::TextureView,
        b: &wgpu::TextureView,
        out: &wgpu::TextureView,
    ) {
        let bg = textures_bind_group(ctx.device, &self.layout, a, b);
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("oit composite"),
            color_attachments: &[Some(attachment(out, None))],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        viewport(&mut pass, ctx.size);
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &bg, &[]);
        pass.draw(0..3, 0..1);
    }
}

fn textures_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    a: &wgpu::TextureView,
    b: &wgpu::TextureView,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("oit textures"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(a),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(b),
            },
        ],
    })
}

/// A colour attachment cleared to `clear`, or loaded when `None`.
fn attachment(
    view: &wgpu::TextureView,
    clear: Option<wgpu::Color>,
) -> wgpu::RenderPassColorAttachment<'_> {
    wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear),
            store: wgpu::StoreOp::Store,
        },
    }
}

/// A depth attachment that is kept (and, in passes with depth writes, updated).
fn depth_attachment(view: &wgpu::TextureView) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Load,
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: None,
    }
}

fn viewport(pass: &mut wgpu::RenderPass<'_>, size: [u32; 2]) {
    pass.set_viewport(0.0, 0.0, size[0] as f32, size[1] as f32, 0.0, 1.0);
    pass.set_scissor_rect(0, 0, size[0], size[1]);
}

fn rgba(r: f64, g: f64, b: f64, a: f64) -> wgpu::Color {
    wgpu::Color { r, g, b, a }
}

/// Draws every object's faces of `pass` (with `extra` as group 2 for peeling).
fn draw_objects(
    ctx: &PassContext,
    pass: &mut wgpu::RenderPass<'_>,
    pipelines: &mut ObjectPipelines,
    kind_pass: Pass,
    extra: Option<&wgpu::BindGroup>,
    faces_of: impl Fn(&GpuObject) -> &'static [Face],
) -> Result<()> {
    viewport(pass, ctx.size);
    pass.set_bind_group(0, ctx.frame, &[]);
    if let Some(g) = extra {
        pass.set_bind_group(2, g, &[]);
    }
    for o in ctx.draws {
        for &face in faces_of(o) {
            let p = pipelines.get(ctx.device, o.kind, kind_pass, face)?;
            pass.set_pipeline(&p);
            o.draw(pass);
        }
    }
    Ok(())
}

/// Weighted blended OIT: accumulate, then resolve over `color`.
pub fn wboit(
    ctx: &PassContext,
    enc: &mut wgpu::CommandEncoder,
    pipelines: &mut ObjectPipelines,
    composite: &Composite,
    targets: &mut OitTargets,
    color: &wgpu::TextureView,
) -> Result<()> {
    let t = targets.wboit(ctx.device);
    {
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("wboit"),
            color_attachments: &[
                Some(attachment(&t.accum.1, Some(rgba(0.0, 0.0, 0.0, 0.0)))),
                Some(attachment(&t.reveal.1, Some(rgba(1.0, 1.0, 1.0, 1.0)))),
            ],
            depth_stencil_attachment: Some(depth_attachment(ctx.depth)),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        draw_objects(ctx, &mut pass, pipelines, Pass::Wboit, None, faces)?;
    }
    composite.run(ctx, enc, &composite.wboit, &t.accum.1, &t.reveal.1, color);
    Ok(())
}

/// Dual depth peeling with `iterations` peels (after one pass finding the depth range).
#[allow(clippy::too_many_arguments)]
pub fn dpoit(
    ctx: &PassContext,
    enc: &mut wgpu::CommandEncoder,
    pipelines: &mut ObjectPipelines,
    composite: &Composite,
    targets: &mut OitTargets,
    color: &wgpu::TextureView,
    iterations: u32,
) -> Result<()> {
    let peel_group = pipelines.peel_group.clone();
    let t = targets.peel(ctx.device);
    // The "previous peel" before the first: nothing in front of 0 or behind 1 peeled yet,
    // so every fragment only reports its depth.
    {
        let _clear = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("peel clear"),
            color_attachments: &[
                Some(attachment(&t.depth[1].1, Some(rgba(1.0, 2.0, 0.0, 0.0)))),
                Some(attachment(&t.front[1].1, Some(rgba(0.0, 0.0, 0.0, 0.0)))),
                Some(attachment(&t.back_accum.1, Some(rgba(0.0, 0.0, 0.0, 0.0)))),
            ],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
    }
    let mut cur = 0;
    for i in 0..=iterations {
        cur = (i % 2) as usize;
        let prev = 1 - cur;
        let bg = textures_bind_group(ctx.device, &peel_group, &t.depth[prev].1, &t.front[prev].1);
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("peel"),
                color_attachments: &[
                    Some(attachment(&t.front[cur].1, Some(rgba(0.0, 0.0, 0.0, 0.0)))),
                    Some(attachment(&t.back.1, Some(rgba(0.0, 0.0, 0.0, 0.0)))),
                    Some(attachment(
                        &t.depth[cur].1,
                        Some(rgba(-2.0, -2.0, 0.0, 0.0)),
                    )),
                ],
                depth_stencil_attachment: Some(depth_attachment(ctx.depth)),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            draw_objects(ctx, &mut pass, pipelines, Pass::Dpoit, Some(&bg), faces)?;
        }
        if i > 0 {
            composite.run(
                ctx,
                enc,
                &composite.blend_back,
                &t.back.1,
                &t.back.1,
                &t.back_accum.1,
            );
        }
    }
    composite.run(
        ctx,
        enc,
        &composite.dpoit,
        &t.front[cur].1,
        &t.back_accum.1,
        color,
    );
    Ok(())
}

/// Plain blending over `color`, objects back to front, each object's back faces first.
pub fn blended(
    ctx: &PassContext,
    enc: &mut wgpu::CommandEncoder,
    pipelines: &mut ObjectPipelines,
    color: &wgpu::TextureView,
) -> Result<()> {
    let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("blended"),
        color_attachments: &[Some(attachment(color, None))],
        depth_stencil_attachment: Some(depth_attachment(ctx.depth)),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    draw_objects(ctx, &mut pass, pipelines, Pass::Blended, None, faces)
}

/// The nearest transparent surface: the opaque depth copied, then transparent objects drawn
/// with depth writes, keeping the opacity of whatever ends up nearest.
pub fn transparent_layer(
    ctx: &PassContext,
    enc: &mut wgpu::CommandEncoder,
    pipelines: &mut ObjectPipelines,
    targets: &mut OitTargets,
    opaque_depth: &wgpu::Texture,
) -> Result<()> {
    let t = targets.layer(ctx.device);
    enc.copy_texture_to_texture(
        opaque_depth.as_image_copy(),
        t.depth.0.as_image_copy(),
        opaque_depth.size(),
    );
    let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("transparent layer"),
        color_attachments: &[Some(attachment(
            &t.opacity.1,
            Some(rgba(0.0, 0.0, 0.0, 0.0)),
        ))],
        depth_stencil_attachment: Some(depth_attachment(&t.depth.1)),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    // Whatever surface is nearest, back faces included where they are drawn.
    draw_objects(ctx, &mut pass, pipelines, Pass::Layer, None, |o| {
        match o.backfaces {
            Backfaces::Off => &[Face::Front],
            Backfaces::On | Backfaces::Opaque => &[Face::Nearest],
        }
    })
}
