//! The CPU tracer's physically based shading against the raster engine's on the
//! metalness × roughness sphere grid (the scene of the raster image test, shared by path):
//! per-sphere mean colours and highlight peaks must agree.

#[path = "../../render/tests/common/pbr_grid.rs"]
#[allow(dead_code)]
mod pbr_grid;

use ferromol_raytrace::{RenderOptions, Tracer};
use ferromol_render::{RenderContext, Renderer};
use pbr_grid::{METALNESS, ROUGHNESS, SIZE};

/// Largest accepted difference of a sphere's mean colour (0–255, per channel).
const MAX_MEAN_DIFF: f32 = 2.0;
/// Largest accepted fraction of a sphere's pixels differing by more than 16 in a channel.
const MAX_OUTLIERS: f64 = 0.02;

fn context() -> Option<RenderContext> {
    RenderContext::for_tests("material agreement")
}

fn mean(d: &[[u8; 4]]) -> [f32; 3] {
    let mut m = [0.0; 3];
    for p in d {
        for k in 0..3 {
            m[k] += p[k] as f32 / d.len() as f32;
        }
    }
    m
}

#[test]
fn raster_and_ray_traced_materials_agree() {
    let Some(ctx) = context() else { return };
    let mut gpu = Renderer::new(&ctx).expect("renderer");
    gpu.set_post(ferromol_render::PostSettings::off());
    let (w, h) = SIZE;
    for specular_only in [false, true] {
        let scene = pbr_grid::scene(specular_only);
        let raster = gpu.render_scene(&scene, w, h).expect("raster render");
        let traced = Tracer::new(&scene).render(w, h, &RenderOptions::default(), None);
        for (row, metalness) in METALNESS.iter().enumerate() {
            for (col, roughness) in ROUGHNESS.iter().enumerate() {
                let a = pbr_grid::disc_pixels(&scene, &raster.pixels, row, col);
                let b = pbr_grid::disc_pixels(&scene, &traced.pixels, row, col);
                let (ma, mb) = (mean(&a), mean(&b));
                let d = (0..3).map(|k| (ma[k] - mb[k]).abs()).fold(0.0, f32::max);
                let outliers = a
                    .iter()
                    .zip(&b)
                    .filter(|(p, q)| (0..3).any(|k| (p[k] as i32 - q[k] as i32).abs() > 16))
                    .count() as f64
                    / a.len() as f64;
                let (pa, pb) = (pbr_grid::highlight(&a).0, pbr_grid::highlight(&b).0);
                let what = format!(
                    "specular only {specular_only}, metalness {metalness}, roughness {roughness}"
                );
                eprintln!(
                    "{what}: mean {ma:?} vs {mb:?}, outliers {outliers:.4}, peak {pa} vs {pb}"
                );
                assert!(d <= MAX_MEAN_DIFF, "{what}: mean colour {ma:?} vs {mb:?}");
                assert!(outliers <= MAX_OUTLIERS, "{what}: outliers {outliers}");
                // Peaks from a handful of pixels: sub-pixel highlights sample differently.
                if col > 0 {
                    assert!((pa - pb).abs() <= 12.0, "{what}: peak {pa} vs {pb}");
                }
            }
        }
    }
}
