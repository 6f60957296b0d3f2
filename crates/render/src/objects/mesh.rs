//! Triangle meshes: 28 bytes per vertex (position, normal, group) plus u32 indices.
//! Missing normals are uploaded as zero, which the shader replaces by flat ones.

use super::Geometry;

/// Vertex attributes.
pub const ATTRS: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Uint32];

/// Buffer layouts.
pub fn layouts() -> Vec<wgpu::VertexBufferLayout<'static>> {
    vec![wgpu::VertexBufferLayout {
        array_stride: 28,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRS,
    }]
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    group: u32,
}

/// Packs a mesh for upload.
pub fn pack(
    positions: &[[f32; 3]],
    normals: Option<&[[f32; 3]]>,
    indices: &[u32],
    groups: Option<&[u32]>,
) -> Geometry {
    let data: Vec<Vertex> = positions
        .iter()
        .enumerate()
        .map(|(i, p)| Vertex {
            position: *p,
            normal: normals.map_or([0.0; 3], |n| n[i]),
            group: groups.map_or(i as u32, |g| g[i]),
        })
        .collect();
    Geometry {
        buffers: vec![bytemuck::cast_slice(&data).to_vec()],
        indices: Some(bytemuck::cast_slice(indices).to_vec()),
        vertices: indices.len() as u32,
        instances: 1,
    }
}
