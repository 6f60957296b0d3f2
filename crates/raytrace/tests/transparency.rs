//! The CPU tracer against the raster engine on transparent scenes: overlapping glass
//! spheres over an opaque one, plain and with x-ray shading. The raster
//! side uses dual depth peeling with enough peels to be exact, so the two must agree up to
//! shading differences. Runs on lavapipe in CI; there a missing adapter fails the test.

use ferromol_data::scene::*;
use ferromol_raytrace::{RenderOptions, Tracer};
use ferromol_render::{
    PostSettings, RenderContext, Renderer, TransparencyMode, TransparencySettings,
};

const W: u32 = 200;
const H: u32 = 150;
/// Largest accepted mean absolute channel difference (0–255) where both show something.
const MAX_MEAN_DIFF: f64 = 3.0;

fn context() -> Option<RenderContext> {
    RenderContext::for_tests("transparency agreement")
}

fn glass(backfaces: Backfaces, xray: Xray) -> Scene {
    let sphere = |c: [f32; 3], r: f32, rgba: [f32; 4], alpha: f32| {
        RenderObject::new(Primitive::Spheres {
            centers: vec![c],
            radii: vec![r],
            groups: None,
        })
        .with_style(Style {
            alpha,
            ..Style::uniform(rgba)
        })
        .with_flags(ObjectFlags {
            backfaces,
            xray: if alpha < 1.0 { xray } else { Xray::Off },
            ..ObjectFlags::default()
        })
    };
    let mut s = Scene {
        objects: vec![
            sphere([0.0, 0.0, -3.0], 1.5, [0.9, 0.7, 0.1, 1.0], 1.0),
            sphere([-0.8, 0.1, 0.6], 1.3, [0.9, 0.1, 0.1, 1.0], 0.5),
            sphere([0.6, 0.4, 0.0], 1.4, [0.1, 0.8, 0.2, 1.0], 0.4),
            sphere([0.0, -0.6, -0.9], 1.5, [0.1, 0.2, 0.9, 1.0], 0.6),
        ],
        ..Scene::default()
    };
    s.fit_camera(W as f32 / H as f32);
    s
}

#[test]
fn transparent_scenes_agree_with_the_raster_engine() {
    let Some(ctx) = context() else { return };
    let mut gpu = Renderer::new(&ctx).expect("renderer");
    gpu.set_post(PostSettings::off());
    gpu.set_transparency(TransparencySettings {
        mode: TransparencyMode::Dpoit,
        dpoit_iterations: 4,
    });
    // Back faces stay off: the tracer's spheres are entry-only ("not seen from inside"),
    // so it never shows their far side.
    for (backfaces, xray) in [
        (Backfaces::Off, Xray::Off),
        (Backfaces::Off, Xray::On),
        (Backfaces::Off, Xray::Inverted),
    ] {
        let scene = glass(backfaces, xray);
        let raster = gpu.render_scene(&scene, W, H).expect("raster render");
        let traced = Tracer::new(&scene).render(W, H, &RenderOptions::default(), None);
        let (mut n, mut sum) = (0usize, 0f64);
        for (a, b) in raster.pixels.chunks(4).zip(traced.pixels.chunks(4)) {
            let bg = |p: &[u8]| p[..3].iter().all(|&c| c == 255);
            if bg(a) || bg(b) {
                continue;
            }
            n += 1;
            sum += (0..3)
                .map(|k| (a[k] as f64 - b[k] as f64).abs())
                .sum::<f64>()
                / 3.0;
        }
        let mean = sum / n.max(1) as f64;
        eprintln!("{backfaces:?}, x-ray {xray:?}: mean difference {mean:.2} over {n} pixels");
        assert!(
            n > 2000,
            "{backfaces:?}: both engines draw the spheres ({n})"
        );
        assert!(
            mean < MAX_MEAN_DIFF,
            "{backfaces:?}, x-ray {xray:?}: mean difference {mean:.2}"
        );
    }
}
