//! Sphere impostors: 16 bytes per sphere (centre f32×3 + radius f32), group implicit from
//! the sphere index unless explicit groups add a 4-byte buffer.

use super::Geometry;
use ferromol_data::scene::radius_at;

/// Vertex attributes of the compact layout.
pub const ATTRS: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x4];
/// Vertex attributes of the optional group buffer.
pub const GROUP_ATTRS: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![1 => Uint32];

/// Buffer layouts; `grouped` adds the explicit group buffer.
pub fn layouts(grouped: bool) -> Vec<wgpu::VertexBufferLayout<'static>> {
    let mut v = vec![wgpu::VertexBufferLayout {
        array_stride: 16,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRS,
    }];
    if grouped {
        v.push(wgpu::VertexBufferLayout {
            array_stride: 4,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &GROUP_ATTRS,
        });
    }
    v
}

/// Packs spheres for upload.
pub fn pack(centers: &[[f32; 3]], radii: &[f32], groups: Option<&[u32]>) -> Geometry {
    let mut data = Vec::with_capacity(centers.len() * 4);
    for (i, c) in centers.iter().enumerate() {
        data.extend_from_slice(&[c[0], c[1], c[2], radius_at(radii, i)]);
    }
    let mut buffers = vec![bytemuck::cast_slice(&data).to_vec()];
    if let Some(g) = groups {
        buffers.push(bytemuck::cast_slice(g).to_vec());
    }
    Geometry {
        buffers,
        indices: None,
        vertices: 4,
        instances: centers.len() as u32,
    }
}
