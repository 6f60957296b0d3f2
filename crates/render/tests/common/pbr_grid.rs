//! The material test scene shared by the raster image test and the CPU/GPU agreement test
//! (the ray tracer's tests include this file by path): a grid of spheres, metalness rising
//! down the rows and roughness along the columns.

use ferromol_data::scene::*;

/// Metalness of each row, top to bottom.
pub const METALNESS: [f32; 3] = [0.0, 0.5, 1.0];
/// Roughness of each column, left to right.
pub const ROUGHNESS: [f32; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];
/// Base colour of every sphere (a gold-like orange, so metal tinting shows).
pub const BASE: [f32; 4] = [0.9, 0.55, 0.15, 1.0];
/// Image size the tests render at.
pub const SIZE: (u32, u32) = (500, 300);
/// Sphere spacing and radius (world units).
const STEP: f32 = 2.2;
const RADIUS: f32 = 1.0;

/// World centre of the sphere in `row`, `col`.
pub fn center(row: usize, col: usize) -> [f32; 3] {
    [(col as f32 - 2.0) * STEP, (1.0 - row as f32) * STEP, 0.0]
}

/// The grid; `specular_only` zeroes ambient and diffuse light so only highlights remain.
pub fn scene(specular_only: bool) -> Scene {
    let mut objects = Vec::new();
    for (row, &metalness) in METALNESS.iter().enumerate() {
        for (col, &roughness) in ROUGHNESS.iter().enumerate() {
            let mut st = Style::uniform(BASE);
            st.material.metalness = metalness;
            st.material.roughness = roughness;
            if specular_only {
                st.material.ambient = 0.0;
                st.material.diffuse = 0.0;
            }
            objects.push(
                RenderObject::new(Primitive::Spheres {
                    centers: vec![center(row, col)],
                    radii: vec![RADIUS],
                    groups: None,
                })
                .with_style(st),
            );
        }
    }
    let camera = Camera {
        position: [0.0, 0.0, 10.0],
        target: [0.0; 3],
        near: 1.0,
        far: 20.0,
        ..Camera::default()
    };
    let background = if specular_only {
        [0.0, 0.0, 0.0, 1.0]
    } else {
        Scene::default().background
    };
    Scene {
        objects,
        camera,
        background,
        ..Scene::default()
    }
}

/// Pixels of the sphere in `row`, `col` in an image of the grid: its projected disc shrunk
/// by 10 % (no edge pixels), as RGBA bytes.
pub fn disc_pixels(s: &Scene, pixels: &[u8], row: usize, col: usize) -> Vec<[u8; 4]> {
    let (w, h) = SIZE;
    let vp = math::mul(
        &s.camera.projection_matrix(w as f32 / h as f32),
        &s.camera.view_matrix(),
    );
    let px = |p: [f32; 3]| {
        let c = math::transform_vec4(&vp, [p[0], p[1], p[2], 1.0]);
        (
            (c[0] / c[3] * 0.5 + 0.5) * w as f32,
            (0.5 - c[1] / c[3] * 0.5) * h as f32,
        )
    };
    let c = center(row, col);
    let (cx, cy) = px(c);
    let (ex, _) = px([c[0] + RADIUS, c[1], c[2]]);
    let r = 0.9 * (ex - cx).abs();
    let mut out = Vec::new();
    for y in (cy - r).floor() as i32..=(cy + r).ceil() as i32 {
        for x in (cx - r).floor() as i32..=(cx + r).ceil() as i32 {
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            if dx * dx + dy * dy <= r * r && x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                let i = ((y as u32 * w + x as u32) * 4) as usize;
                out.push([pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]]);
            }
        }
    }
    out
}

/// A highlight's peak brightness (mean of RGB, 0–255) and its area in pixels at half the
/// peak, from the pixels of one sphere in the specular-only image.
pub fn highlight(disc: &[[u8; 4]]) -> (f32, usize) {
    let lum = |p: &[u8; 4]| (p[0] as f32 + p[1] as f32 + p[2] as f32) / 3.0;
    let peak = disc.iter().map(lum).fold(0.0, f32::max);
    let area = disc.iter().filter(|p| lum(p) >= 0.5 * peak).count();
    (peak, area)
}

/// The brightest pixel of a disc.
pub fn brightest(disc: &[[u8; 4]]) -> [u8; 4] {
    *disc
        .iter()
        .max_by_key(|p| p[0] as u32 + p[1] as u32 + p[2] as u32)
        .expect("disc has pixels")
}
