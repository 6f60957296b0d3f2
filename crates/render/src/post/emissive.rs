//! The emissive target of emissive bloom: objects with `Style::emissive > 0` drawn again
//! with their own pipelines, against the colour pass's depth (their pipelines test
//! less-or-equal, so exactly their visible fragments land). Objects of full strength go
//! straight into the sum; weaker ones are drawn per strength and added scaled.

use crate::objects::GpuObject;

/// Encodes a pass clearing `target` and drawing `objects` (pipeline, object) into it, with
/// the colour pass's `depth` loaded and the frame bind group `frame` of that pass.
pub fn encode<'a>(
    enc: &mut wgpu::CommandEncoder,
    target: &wgpu::TextureView,
    depth: &wgpu::TextureView,
    size: (u32, u32),
    frame: &wgpu::BindGroup,
    objects: impl Iterator<Item = (&'a wgpu::RenderPipeline, &'a GpuObject)>,
) {
    let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("emissive"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Load,
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_viewport(0.0, 0.0, size.0 as f32, size.1 as f32, 0.0, 1.0);
    pass.set_scissor_rect(0, 0, size.0, size.1);
    pass.set_bind_group(0, frame, &[]);
    for (pipeline, o) in objects {
        pass.set_pipeline(pipeline);
        o.draw(&mut pass);
    }
}
