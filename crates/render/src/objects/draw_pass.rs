//! A render pass that draws a chosen list of objects again with given pipelines into its
//! own colour target: the emissive target of bloom and the marking pass's id target.

use super::GpuObject;

/// Where a redraw lands: a colour target cleared to transparent and the depth it tests.
pub struct DrawTarget<'a> {
    /// Pass label (for GPU debuggers and validation messages).
    pub label: &'static str,
    /// Colour target, cleared first.
    pub color: &'a wgpu::TextureView,
    /// Depth attachment.
    pub depth: &'a wgpu::TextureView,
    /// How the depth is loaded and stored (the colour pass's depth loaded, or a fresh one).
    pub depth_ops: wgpu::Operations<f32>,
    /// Viewport and scissor size in pixels.
    pub size: (u32, u32),
}

impl<'a> DrawTarget<'a> {
    /// A target drawn against an existing `depth` (loaded and kept), so pipelines testing
    /// less-or-equal land exactly on the fragments that pass already made visible.
    pub fn over_depth(
        label: &'static str,
        color: &'a wgpu::TextureView,
        depth: &'a wgpu::TextureView,
        size: (u32, u32),
    ) -> DrawTarget<'a> {
        DrawTarget {
            label,
            color,
            depth,
            depth_ops: wgpu::Operations {
                load: wgpu::LoadOp::Load,
                store: wgpu::StoreOp::Store,
            },
            size,
        }
    }
}

/// Encodes one pass drawing `objects` (pipeline, object) into `target` with the frame bind
/// group `frame`.
pub fn encode_draws<'a>(
    enc: &mut wgpu::CommandEncoder,
    target: &DrawTarget<'_>,
    frame: &wgpu::BindGroup,
    objects: impl Iterator<Item = (&'a wgpu::RenderPipeline, &'a GpuObject)>,
) {
    let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(target.label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target.color,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: target.depth,
            depth_ops: Some(target.depth_ops),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    let (w, h) = target.size;
    pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
    pass.set_scissor_rect(0, 0, w, h);
    pass.set_bind_group(0, frame, &[]);
    for (pipeline, o) in objects {
        pass.set_pipeline(pipeline);
        o.draw(&mut pass);
    }
}
