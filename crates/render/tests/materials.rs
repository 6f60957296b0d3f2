//! Physically based materials on the raster engine: the metalness × roughness sphere grid
//! against its reference image, and the highlights' expected behaviour (rougher → wider and
//! dimmer, metal → tinted by the base colour).

mod common;

use common::pbr_grid::{self, BASE, ROUGHNESS, SIZE};
use common::*;
use ferromol_render::{Renderer, RgbaImage};

fn render(s: &ferromol_data::scene::Scene) -> Option<RgbaImage> {
    let ctx = context()?;
    let mut r = Renderer::new(&ctx).unwrap();
    Some(r.render_scene(s, SIZE.0, SIZE.1).unwrap())
}

#[test]
fn metalness_roughness_grid_matches_reference() {
    if let Some(img) = render(&pbr_grid::scene(false)) {
        check_reference("materials_pbr", &img, 8, 0.005);
    }
}

#[test]
fn rougher_highlights_are_wider_and_dimmer() {
    let s = pbr_grid::scene(true);
    let Some(img) = render(&s) else { return };
    // Kept for inspection next to the failure output of the other image tests.
    ferromol_render::write_png(&output_dir().join("materials_pbr_specular.png"), &img, None)
        .unwrap();
    for row in 0..3 {
        let h: Vec<(f32, usize)> = (0..ROUGHNESS.len())
            .map(|col| pbr_grid::highlight(&pbr_grid::disc_pixels(&s, &img.pixels, row, col)))
            .collect();
        // Roughness 0 is clamped to Mol*'s floor: a highlight of a few pixels.
        for col in 1..ROUGHNESS.len() - 1 {
            let (peak_a, area_a) = h[col];
            let (peak_b, area_b) = h[col + 1];
            assert!(
                peak_b < peak_a && area_b > area_a,
                "row {row}: roughness {} -> {}: peak {peak_a} -> {peak_b}, area {area_a} -> {area_b}",
                ROUGHNESS[col],
                ROUGHNESS[col + 1]
            );
        }
        assert!(h[0].1 < h[2].1, "row {row}: {h:?}");
    }
}

#[test]
fn metal_highlights_take_the_base_colour_and_dielectric_ones_stay_white() {
    let s = pbr_grid::scene(true);
    let Some(img) = render(&s) else { return };
    // Blue over red of the brightest highlight pixel (the base colour has 0.17). Metal
    // highlights are compared at roughness 0.75, where they do not clip to white.
    let ratio = |row, col| {
        let p = pbr_grid::brightest(&pbr_grid::disc_pixels(&s, &img.pixels, row, col));
        p[2] as f32 / p[0].max(1) as f32
    };
    let base_ratio = BASE[2] / BASE[0];
    let (dielectric, metal, half) = (ratio(0, 1), ratio(2, 3), ratio(1, 3));
    assert!(
        dielectric > 0.9,
        "dielectric highlight not white: {dielectric}"
    );
    assert!(
        (metal - base_ratio).abs() < 0.05,
        "metal highlight {metal} vs base {base_ratio}"
    );
    // Half metal: 4 % white reflectance mixed in.
    assert!(
        metal < half && half < dielectric,
        "{metal} {half} {dielectric}"
    );
}
