//! Points: 16 bytes per point (position, group), drawn as pixel-sized quads.

use super::Geometry;

/// Vertex attributes.
pub const ATTRS: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Uint32];

/// Buffer layouts.
pub fn layouts() -> Vec<wgpu::VertexBufferLayout<'static>> {
    vec![wgpu::VertexBufferLayout {
        array_stride: 16,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRS,
    }]
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Point {
    position: [f32; 3],
    group: u32,
}

/// Packs points for upload.
pub fn pack(positions: &[[f32; 3]], groups: Option<&[u32]>) -> Geometry {
    let data: Vec<Point> = positions
        .iter()
        .enumerate()
        .map(|(i, p)| Point {
            position: *p,
            group: groups.map_or(i as u32, |g| g[i]),
        })
        .collect();
    Geometry {
        buffers: vec![bytemuck::cast_slice(&data).to_vec()],
        indices: None,
        vertices: 4,
        instances: positions.len() as u32,
    }
}
