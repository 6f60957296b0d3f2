//! The chain's emissive targets: where emissive objects are drawn and how they add up.

use super::{make, post_bind_group, Post};
use crate::target::COLOR_FORMAT;

impl Post {
    /// The emissive targets (RGBA8, at least `w × h`): the sum the bloom reads, and a scratch
    /// target one group of equally emissive objects is drawn into before
    /// [`Post::add_emissive`] adds it scaled.
    pub fn emissive_views(
        &mut self,
        device: &wgpu::Device,
        w: u32,
        h: u32,
    ) -> (&wgpu::TextureView, &wgpu::TextureView) {
        if self
            .emissive
            .as_ref()
            .is_none_or(|(ew, eh, ..)| *ew < w || *eh < h)
        {
            let (a, b) = (
                make(device, w, h, COLOR_FORMAT),
                make(device, w, h, COLOR_FORMAT),
            );
            self.emissive = Some((w, h, a, b));
        }
        let e = self.emissive.as_ref().expect("made above");
        (&e.2 .1, &e.3 .1)
    }

    /// Adds the scratch emissive target × `strength` to the emissive sum (`w × h` drawn).
    pub fn add_emissive(
        &self,
        device: &wgpu::Device,
        enc: &mut wgpu::CommandEncoder,
        depth: &wgpu::TextureView,
        (w, h): (u32, u32),
        strength: f32,
    ) {
        let Some((_, _, sum, scratch)) = &self.emissive else {
            return;
        };
        let bg = post_bind_group(
            device,
            &self.layout,
            &self.sampler,
            "emissive",
            &self.uniforms,
            depth,
            (&scratch.1, &scratch.1),
            (depth, &self.no_layer),
        );
        let mut p = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("emissive add"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &sum.1,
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
        p.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
        p.set_scissor_rect(0, 0, w, h);
        p.set_pipeline(&self.scale_add);
        p.set_blend_constant(wgpu::Color {
            r: strength as f64,
            g: strength as f64,
            b: strength as f64,
            a: strength as f64,
        });
        p.set_bind_group(0, &bg, &[]);
        p.draw(0..3, 0..1);
    }
}
