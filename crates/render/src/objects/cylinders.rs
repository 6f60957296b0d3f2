//! Cylinder impostors: 36 bytes per cylinder (start, end, radius, two end groups).

use super::Geometry;
use ferromol_data::scene::radius_at;

/// Vertex attributes.
pub const ATTRS: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32, 3 => Uint32x2];

/// Buffer layouts.
pub fn layouts() -> Vec<wgpu::VertexBufferLayout<'static>> {
    vec![wgpu::VertexBufferLayout {
        array_stride: 36,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRS,
    }]
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Cyl {
    start: [f32; 3],
    end: [f32; 3],
    radius: f32,
    groups: [u32; 2],
}

/// Packs cylinders for upload.
pub fn pack(
    starts: &[[f32; 3]],
    ends: &[[f32; 3]],
    radii: &[f32],
    groups: Option<&[[u32; 2]]>,
) -> Geometry {
    let data: Vec<Cyl> = starts
        .iter()
        .zip(ends)
        .enumerate()
        .map(|(i, (s, e))| Cyl {
            start: *s,
            end: *e,
            radius: radius_at(radii, i),
            groups: groups.map_or([i as u32; 2], |g| g[i]),
        })
        .collect();
    Geometry {
        buffers: vec![bytemuck::cast_slice(&data).to_vec()],
        indices: None,
        vertices: 14,
        instances: starts.len() as u32,
    }
}
