//! Resolving the accumulated temporal samples into the final RGBA8 image.

use super::{post_bind_group, Post};

impl Post {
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
        let bg = post_bind_group(
            device,
            &self.layout,
            &self.sampler,
            "resolve",
            &self.uniforms,
            depth,
            (&t.color[0].1, &t.accum.1),
            (depth, &self.no_layer),
        );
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
