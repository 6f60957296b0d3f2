//! Lines: 28 bytes per segment (start, end, group), drawn as pixel-wide screen quads.

use super::Geometry;

/// Vertex attributes.
pub const ATTRS: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Uint32];

/// Buffer layouts.
pub fn layouts() -> Vec<wgpu::VertexBufferLayout<'static>> {
    vec![wgpu::VertexBufferLayout {
        array_stride: 28,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRS,
    }]
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Segment {
    start: [f32; 3],
    end: [f32; 3],
    group: u32,
}

/// Packs segments for upload.
pub fn pack(starts: &[[f32; 3]], ends: &[[f32; 3]], groups: Option<&[u32]>) -> Geometry {
    let data: Vec<Segment> = starts
        .iter()
        .zip(ends)
        .enumerate()
        .map(|(i, (s, e))| Segment {
            start: *s,
            end: *e,
            group: groups.map_or(i as u32, |g| g[i]),
        })
        .collect();
    Geometry {
        buffers: vec![bytemuck::cast_slice(&data).to_vec()],
        indices: None,
        vertices: 4,
        instances: starts.len() as u32,
    }
}
