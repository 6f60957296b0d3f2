//! GPU time of the whole transparent stage of a frame, from timestamp queries written by
//! two empty passes around it (devices with `TIMESTAMP_QUERY`; for benchmarks).

/// Timestamp queries and their readback.
pub struct StageTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    /// Nanoseconds per tick.
    period: f64,
    /// Whether the last frame wrote both timestamps.
    ran: bool,
}

impl StageTimer {
    /// A timer, or `None` when the device has no timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<StageTimer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let buf = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("transparency timing"),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(StageTimer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("transparency timing"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: buf(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            read: buf(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
            period: queue.get_timestamp_period() as f64,
            ran: false,
        })
    }

    /// Writes timestamp `index` (0 start, 1 end) with an empty pass on `target`.
    pub fn mark(&mut self, enc: &mut wgpu::CommandEncoder, target: &wgpu::TextureView, index: u32) {
        let _pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("transparency timestamp"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: Some(wgpu::RenderPassTimestampWrites {
                query_set: &self.set,
                beginning_of_pass_write_index: Some(index),
                end_of_pass_write_index: None,
            }),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        drop(_pass);
        if index == 1 {
            enc.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
            enc.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 16);
            self.ran = true;
        }
    }

    /// Forgets the last measurement (a frame without transparent objects).
    pub fn clear(&mut self) {
        self.ran = false;
    }

    /// Milliseconds between the marks of the last frame (0 when it drew no transparency).
    /// Waits for the GPU.
    pub fn ms(&self, device: &wgpu::Device) -> Option<f64> {
        if !self.ran {
            return Some(0.0);
        }
        let ticks = crate::timestamps::read_ticks(device, &self.read)?;
        Some(ticks[1].saturating_sub(ticks[0]) as f64 * self.period * 1e-6)
    }
}
