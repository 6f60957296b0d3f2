//! The CPU engine draws the same backdrops as the raster engine: gradients, a cover-scaled
//! image and cube-map and equirectangular skyboxes, compared pixel by pixel where no object
//! is (lavapipe in CI; there a missing adapter fails).

use ferromol_data::scene::*;
use ferromol_raytrace::{RenderOptions, Tracer};
use ferromol_render::{PostSettings, RenderContext, Renderer};
use std::sync::Arc;

/// Largest accepted channel difference (0–255) on background pixels.
const MAX_DIFF: u8 = 3;

fn image(seed: u8, w: u32, h: u32) -> BackgroundImage {
    let pixels = (0..w * h)
        .flat_map(|i| {
            let (x, y) = ((i % w) as u8, (i / w) as u8);
            [
                x.wrapping_mul(37),
                y.wrapping_mul(53),
                seed.wrapping_mul(70),
                255,
            ]
        })
        .collect();
    BackgroundImage {
        width: w,
        height: h,
        pixels,
    }
}

#[test]
fn cpu_backdrops_match_the_gpu() {
    let Some(ctx) = RenderContext::for_tests("backdrop") else {
        return;
    };
    let (w, h) = (120, 80);
    let ball = RenderObject::new(Primitive::Spheres {
        centers: vec![[0.0; 3]],
        radii: vec![1.0],
        groups: None,
    });
    let mut camera = Camera::look_at([4.0, 3.0, 9.0], [0.0; 3], [0.0, 1.0, 0.0]);
    camera.near = 1.0;
    camera.far = 40.0;
    let faces: [BackgroundImage; 6] = std::array::from_fn(|i| image(i as u8, 8, 8));
    let kinds = [
        Background::Gradient {
            from: [0.1, 0.2, 0.6, 1.0],
            to: [0.9, 0.9, 1.0, 1.0],
            direction: GradientDirection::Vertical,
        },
        Background::Radial {
            center: [1.0, 1.0, 0.9, 1.0],
            edge: [0.1, 0.1, 0.2, 1.0],
        },
        Background::Image(Arc::new(image(1, 16, 8))),
        Background::Skybox(Skybox::Cube(Arc::new(faces))),
        Background::Skybox(Skybox::Equirect(Arc::new(image(2, 32, 16)))),
    ];
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_post(PostSettings::off());
    for b in kinds {
        let scene = Scene {
            objects: vec![ball.clone()],
            camera: camera.clone(),
            backdrop: Some(b.clone()),
            ..Scene::default()
        };
        let gpu = r.render_scene(&scene, w, h).unwrap();
        let cpu = Tracer::new(&scene).render(w, h, &RenderOptions::default(), None);
        let depth = Tracer::new(&scene).render_depth(w, h);
        let (mut worst, mut n) = (0u8, 0);
        for (i, d) in depth.iter().enumerate() {
            // Background pixels away from the ball's silhouette.
            let (x, y) = (i as u32 % w, i as u32 / w);
            let near_ball = (x.saturating_sub(1)..=(x + 1).min(w - 1)).any(|xx| {
                (y.saturating_sub(1)..=(y + 1).min(h - 1))
                    .any(|yy| depth[(yy * w + xx) as usize] < 1.0)
            });
            if *d < 1.0 || near_ball {
                continue;
            }
            let o = i * 4;
            let diff = (0..4)
                .map(|k| gpu.pixels[o + k].abs_diff(cpu.pixels[o + k]))
                .max()
                .unwrap();
            worst = worst.max(diff);
            n += 1;
        }
        assert!(n > 5000, "{b:?}: {n} background pixels");
        assert!(
            worst <= MAX_DIFF,
            "backdrop {:?}: CPU and GPU differ by {worst}",
            std::mem::discriminant(&b)
        );
    }
}
