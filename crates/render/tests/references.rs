//! Image tests against committed reference PNGs (made on lavapipe and checked by eye).
//! Regenerate with `FERROMOL_UPDATE_REFERENCES=1 cargo test -p ferromol-render --test references`.

mod common;

use common::*;
use ferromol_data::scene::*;
use ferromol_render::Renderer;

/// Per-channel tolerance in levels, and the largest fraction of pixels allowed beyond it
/// (room for rasterisation differences between lavapipe and hardware GPUs on edges).
const TOLERANCE: u8 = 8;
const MAX_FRACTION: f64 = 0.005;

fn render(s: &Scene) -> Option<ferromol_render::RgbaImage> {
    let ctx = context()?;
    let mut r = Renderer::new(&ctx).unwrap();
    Some(r.render_scene(s, 320, 240).unwrap())
}

#[test]
fn showcase_perspective() {
    let s = showcase_scene();
    if let Some(img) = render(&s) {
        check_reference("showcase_perspective", &img, TOLERANCE, MAX_FRACTION);
    }
}

#[test]
fn showcase_orthographic() {
    let mut s = showcase_scene();
    s.camera.projection = Projection::Orthographic;
    if let Some(img) = render(&s) {
        check_reference("showcase_orthographic", &img, TOLERANCE, MAX_FRACTION);
    }
}

#[test]
fn showcase_fog_dark_background() {
    let mut s = showcase_scene();
    s.background = [0.05, 0.05, 0.1, 1.0];
    s.fog = Some(Fog::for_scene(&s.camera, &s.bounds()));
    if let Some(img) = render(&s) {
        check_reference("showcase_fog", &img, TOLERANCE, MAX_FRACTION);
    }
}

#[test]
fn materials_and_emissive() {
    // Specular strength, roughness and emissive vary along the row.
    let mut objects = Vec::new();
    for i in 0..4 {
        let mut st = Style::uniform([0.2, 0.5, 0.9, 1.0]);
        st.material.specular = [0.0, 0.3, 0.8, 0.3][i];
        st.material.roughness = [1.0, 0.5, 0.2, 0.5][i];
        st.emissive = if i == 3 { 1.0 } else { 0.0 };
        objects.push(spheres(vec![[i as f32 * 2.2 - 3.3, 0.0, 0.0]], 1.0, [0.0; 4]).with_style(st));
    }
    let s = scene(objects, front_camera(12.0, Projection::Perspective));
    if let Some(img) = render(&s) {
        check_reference("materials", &img, TOLERANCE, MAX_FRACTION);
    }
}
