//! GPU timestamp queries around each post pass (devices with `TIMESTAMP_QUERY`).

/// The passes [`super::Post::gpu_times`] reports, in order (a multi-pass effect is one entry).
pub const TIMED_PASSES: [&str; 11] = [
    "ssao",
    "blur_x",
    "blur_y",
    "composite",
    "dof",
    "bloom",
    "smaa_edges",
    "smaa_weights",
    "smaa_blend",
    "fxaa",
    "accumulate",
];

/// Timestamp slots of [`TIMED_PASSES`].
pub(crate) mod slot {
    pub const SSAO: usize = 0;
    pub const BLUR_X: usize = 1;
    pub const BLUR_Y: usize = 2;
    pub const COMPOSITE: usize = 3;
    pub const DOF: usize = 4;
    pub const BLOOM: usize = 5;
    pub const SMAA_EDGES: usize = 6;
    pub const SMAA_WEIGHTS: usize = 7;
    pub const SMAA_BLEND: usize = 8;
    pub const FXAA: usize = 9;
    pub const ACCUM: usize = 10;
}

/// Query set and read-back buffers of the timestamps.
pub(crate) struct Timer {
    pub set: wgpu::QuerySet,
    pub resolve: wgpu::Buffer,
    pub read: wgpu::Buffer,
    /// Nanoseconds per tick.
    pub period: f64,
    /// Which passes the last frame ran.
    pub ran: [bool; TIMED_PASSES.len()],
}

impl Timer {
    /// A timer on `device` (which must have `TIMESTAMP_QUERY`).
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Timer {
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
        Timer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("post timing"),
                ty: wgpu::QueryType::Timestamp,
                count: n,
            }),
            resolve: buf(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            read: buf(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
            period: queue.get_timestamp_period() as f64,
            ran: [false; TIMED_PASSES.len()],
        }
    }

    /// Copies this frame's timestamps towards the read-back buffer.
    pub fn finish(&mut self, enc: &mut wgpu::CommandEncoder, ran: [bool; TIMED_PASSES.len()]) {
        let n = 2 * TIMED_PASSES.len() as u32;
        enc.resolve_query_set(&self.set, 0..n, &self.resolve, 0);
        enc.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, n as u64 * 8);
        self.ran = ran;
    }

    /// GPU milliseconds of each pass of the last frame (0 for those that did not run).
    pub fn read(&self, device: &wgpu::Device) -> Option<Vec<f64>> {
        let ticks = crate::timestamps::read_ticks(device, &self.read)?;
        Some(
            (0..TIMED_PASSES.len())
                .map(|i| {
                    if self.ran[i] {
                        ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64 * self.period * 1e-6
                    } else {
                        0.0
                    }
                })
                .collect(),
        )
    }
}
