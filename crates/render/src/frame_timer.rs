//! GPU time of whole frames: a timestamp before the first command of a frame and one after
//! its last (empty compute passes carrying the writes), on devices with `TIMESTAMP_QUERY`.

use crate::context::RenderContext;

/// Timestamps around a frame and their read-back buffers.
pub struct FrameTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    /// Nanoseconds per tick.
    period: f64,
}

impl FrameTimer {
    /// A timer on `ctx`'s device, or `None` when it cannot take timestamps.
    pub fn new(ctx: &RenderContext) -> Option<FrameTimer> {
        let device = &ctx.device;
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let buf = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("frame timing"),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(FrameTimer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("frame timing"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: buf(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            read: buf(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
            period: ctx.queue.get_timestamp_period() as f64,
        })
    }

    fn stamp(&self, enc: &mut wgpu::CommandEncoder, index: u32) {
        enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("frame timestamp"),
            timestamp_writes: Some(wgpu::ComputePassTimestampWrites {
                query_set: &self.set,
                beginning_of_pass_write_index: Some(index),
                end_of_pass_write_index: None,
            }),
        });
    }

    /// Submits the start timestamp (before the frame's own submissions).
    pub fn begin(&self, ctx: &RenderContext) {
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        self.stamp(&mut enc, 0);
        ctx.queue.submit([enc.finish()]);
    }

    /// Submits the end timestamp, waits for the GPU and returns the frame's GPU
    /// milliseconds (from the start of its first command to the end of its last).
    pub fn end(&self, ctx: &RenderContext) -> Option<f64> {
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        self.stamp(&mut enc, 1);
        enc.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
        enc.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 16);
        ctx.queue.submit([enc.finish()]);
        let ticks = crate::timestamps::read_ticks(&ctx.device, &self.read)?;
        Some(ticks[1].saturating_sub(ticks[0]) as f64 * self.period * 1e-6)
    }
}
