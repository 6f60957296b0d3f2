//! Per-frame GPU uniforms: view, (tile) projection, lights and fog.

use ferromol_data::scene::{math, Mat4, Scene};

/// The `Frame` uniform block of `common.wgsl` (std140-compatible layout).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    /// World to view.
    pub view: Mat4,
    /// View to clip, including the tile's sub-frustum adjustment.
    pub proj: Mat4,
    /// Inverse of `proj`.
    pub inv_proj: Mat4,
    /// Target width, height and their reciprocals.
    pub viewport: [f32; 4],
    /// Unit vectors towards each light, view space.
    pub light_dir: [[f32; 4]; 4],
    /// Light colour × intensity.
    pub light_color: [[f32; 4]; 4],
    /// Ambient, light count, fog start, fog end.
    pub ambient_fog: [f32; 4],
    /// Fog colour and on/off.
    pub fog_color: [f32; 4],
}

/// A rectangle of the full image, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Left edge.
    pub x: u32,
    /// Top edge.
    pub y: u32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

/// The projection restricted to `tile` of a `full_w × full_h` image: an off-centre frustum
/// whose pixels coincide exactly with the full image's.
pub fn tile_projection(proj: &Mat4, full_w: u32, full_h: u32, tile: Rect) -> Mat4 {
    let (fw, fh) = (full_w as f32, full_h as f32);
    let sx = fw / tile.width as f32;
    let sy = fh / tile.height as f32;
    let cx = (2.0 * tile.x as f32 + tile.width as f32) / fw - 1.0;
    let cy = 1.0 - (2.0 * tile.y as f32 + tile.height as f32) / fh;
    let mut s = math::IDENTITY;
    s[0][0] = sx;
    s[1][1] = sy;
    s[3][0] = -cx * sx;
    s[3][1] = -cy * sy;
    math::mul(&s, proj)
}

impl FrameUniforms {
    /// Uniforms for drawing `tile` of a `full_w × full_h` rendering of `scene`.
    pub fn new(scene: &Scene, full_w: u32, full_h: u32, tile: Rect) -> FrameUniforms {
        Self::jittered(scene, full_w, full_h, tile, [0.0, 0.0])
    }

    /// Like [`FrameUniforms::new`] with the image shifted by `jitter` pixels (temporal
    /// multisampling), the same shift in every tile.
    pub fn jittered(
        scene: &Scene,
        full_w: u32,
        full_h: u32,
        tile: Rect,
        jitter: [f32; 2],
    ) -> FrameUniforms {
        let cam = &scene.camera;
        let aspect = full_w as f32 / full_h.max(1) as f32;
        let mut shift = math::IDENTITY;
        shift[3][0] = 2.0 * jitter[0] / full_w as f32;
        shift[3][1] = -2.0 * jitter[1] / full_h as f32;
        let base = math::mul(&shift, &cam.projection_matrix(aspect));
        let proj = tile_projection(&base, full_w, full_h, tile);
        let inv_proj = math::invert(&proj).unwrap_or(math::IDENTITY);
        let mut light_dir = [[0.0; 4]; 4];
        let mut light_color = [[0.0; 4]; 4];
        let lights: Vec<_> = scene.lights.directional.iter().take(4).collect();
        for (i, l) in lights.iter().enumerate() {
            let d = math::normalize(math::scale(l.direction, -1.0));
            light_dir[i] = [d[0], d[1], d[2], 0.0];
            light_color[i] = [
                l.color[0] * l.intensity,
                l.color[1] * l.intensity,
                l.color[2] * l.intensity,
                1.0,
            ];
        }
        let (fog_start, fog_end, fog_color) = match &scene.fog {
            Some(f) => {
                let c = f.color.unwrap_or([
                    scene.background[0],
                    scene.background[1],
                    scene.background[2],
                ]);
                (f.start, f.end, [c[0], c[1], c[2], 1.0])
            }
            None => (0.0, 0.0, [0.0; 4]),
        };
        FrameUniforms {
            view: cam.view_matrix(),
            proj,
            inv_proj,
            viewport: [
                tile.width as f32,
                tile.height as f32,
                1.0 / tile.width as f32,
                1.0 / tile.height as f32,
            ],
            light_dir,
            light_color,
            ambient_fog: [
                scene.lights.ambient,
                lights.len() as f32,
                fog_start,
                fog_end,
            ],
            fog_color,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_image_tile_is_identity() {
        let p = math::perspective_rh(0.8, 1.5, 0.1, 10.0);
        let t = tile_projection(
            &p,
            300,
            200,
            Rect {
                x: 0,
                y: 0,
                width: 300,
                height: 200,
            },
        );
        for c in 0..4 {
            for r in 0..4 {
                assert!((t[c][r] - p[c][r]).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn tile_maps_its_corner_to_ndc_corner() {
        let p = math::perspective_rh(0.8, 1.0, 0.1, 10.0);
        // Pixel (100, 50) of a 200×200 image is the top-left corner of this tile.
        let t = tile_projection(
            &p,
            200,
            200,
            Rect {
                x: 100,
                y: 50,
                width: 50,
                height: 50,
            },
        );
        let full = math::transform_vec4(&p, [0.0, 0.0, -1.0, 1.0]);
        let tile = math::transform_vec4(&t, [0.0, 0.0, -1.0, 1.0]);
        // The view axis hits the full image's centre (ndc 0,0) = the tile's bottom-left corner.
        assert!((full[0] / full[3]).abs() < 1e-6);
        assert!((tile[0] / tile[3] + 1.0).abs() < 1e-5);
        assert!((tile[1] / tile[3] + 1.0).abs() < 1e-5);
    }
}
