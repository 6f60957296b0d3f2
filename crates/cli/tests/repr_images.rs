//! Image tests: every representation and every colour theme on real structures, rendered on
//! the GPU engine (lavapipe in CI) at 192×192 with post-processing off, against committed
//! references. One renderer serves all images. Regenerate the references with
//! `FERROMOL_UPDATE_REFERENCES=1 cargo test -p ferromol-cli --test repr_images`; failures write
//! `<name>.actual.png` and `<name>.diff.png` to `target/repr-image-output/`.
//!
//! In CI (`CI` set) a missing adapter fails the test; elsewhere it says so loudly and passes.

#[path = "support/repr_scenes.rs"]
mod repr_scenes;

use ferromol_render::{read_png, write_png, PostSettings, RenderContext, Renderer, RgbaImage};
use repr_scenes::{default_preset, scene, structure, Repr};
use std::path::PathBuf;

/// Image edge in pixels.
const SIZE: u32 = 192;
/// Per-channel tolerance in levels, and the largest fraction of pixels allowed beyond it.
const TOLERANCE: u8 = 10;
const MAX_FRACTION: f64 = 0.01;

/// The cases: name, structure file, representations.
fn cases() -> Vec<(&'static str, &'static str, Vec<Repr>)> {
    let all = |m| vec![Repr::new(m, "all")];
    let cartoon = |theme| vec![Repr::new("CartoonRenderer", "protein or nucleic").theme(theme)];
    let spacefill = |theme| vec![Repr::new("SpacefillRenderer", "not water").theme(theme)];
    vec![
        // One per representation.
        ("repr_spacefill", "1hvr.pdb", all("SpacefillRenderer")),
        (
            "repr_ball_and_stick",
            "1hvr.pdb",
            vec![Repr::new(
                "BallAndStickRenderer",
                "resname XK2 or (protein and within 5 of resname XK2)",
            )],
        ),
        ("repr_licorice", "1hvr.pdb", all("LicoriceRenderer")),
        ("repr_lines", "1hvr.pdb", all("LinesRenderer")),
        ("repr_points", "1hvr.pdb", all("PointsRenderer")),
        ("repr_backbone", "pdb3mht.pdb", all("BackboneRenderer")),
        (
            "repr_cartoon_protein",
            "adk_open.pdb",
            all("CartoonRenderer"),
        ),
        (
            "repr_cartoon_nucleic",
            "pdb3mht.pdb",
            vec![Repr::new("CartoonRenderer", "nucleic")],
        ),
        (
            "repr_gaussian_surface",
            "1hvr.pdb",
            vec![Repr::new("GaussianSurfaceRenderer", "protein")],
        ),
        ("preset_default", "1hvr.pdb", default_preset()),
        // Per-representation overrides: flat-shaded cartoon, unlit glowing ligand, overpaint.
        (
            "style_overrides",
            "1hvr.pdb",
            vec![
                Repr {
                    params: vec![
                        ("style::flat_shaded", "true".into()),
                        ("overpaint::selection", "resid 43 to 58".into()),
                        ("overpaint::color", "#00A0FF".into()),
                    ],
                    ..Repr::new("CartoonRenderer", "protein")
                },
                Repr {
                    params: vec![
                        ("style::ignore_light", "true".into()),
                        ("style::emissive", "0.5".into()),
                    ],
                    ..Repr::new("BallAndStickRenderer", "resname XK2")
                },
            ],
        ),
        // One per colour theme.
        ("theme_element", "1hvr.pdb", spacefill("element")),
        ("theme_chain", "pdb3mht.pdb", cartoon("chain")),
        (
            "theme_entity",
            "1GBT.cif",
            vec![Repr::new("BallAndStickRenderer", "all").theme("entity")],
        ),
        ("theme_residue_name", "1hvr.pdb", spacefill("residue-name")),
        (
            "theme_secondary_structure",
            "adk_open.pdb",
            cartoon("secondary-structure"),
        ),
        ("theme_b_factor", "1hvr.pdb", spacefill("b-factor")),
        ("theme_occupancy", "pdb1ejg.pdb", spacefill("occupancy")),
        (
            "theme_hydrophobicity",
            "adk_open.pdb",
            spacefill("hydrophobicity"),
        ),
        ("theme_sequence_id", "adk_open.pdb", cartoon("sequence-id")),
        (
            "theme_molecule_type",
            "pdb3mht.pdb",
            spacefill("molecule-type"),
        ),
        (
            "theme_model_index",
            "nmr_neopetrosiamide.pdb",
            vec![Repr::new("LinesRenderer", "all").theme("model-index")],
        ),
        ("theme_uniform", "1hvr.pdb", cartoon("uniform")),
    ]
}

fn references() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/references"))
}

fn output_dir() -> PathBuf {
    let d = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../target/repr-image-output"
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Pixels differing by more than `tolerance` in a channel, and a diff image marking them red.
fn diff(a: &RgbaImage, b: &RgbaImage) -> (usize, RgbaImage) {
    let mut out = RgbaImage::new(a.width, a.height);
    let mut count = 0;
    for (i, (pa, pb)) in a.pixels.chunks(4).zip(b.pixels.chunks(4)).enumerate() {
        let d = pa
            .iter()
            .zip(pb)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        let px = if d > TOLERANCE {
            count += 1;
            [255, 0, 0, 255]
        } else {
            let g = pa[0] / 4 + pa[1] / 4 + pa[2] / 4;
            [g, g, g, 255]
        };
        out.pixels[i * 4..i * 4 + 4].copy_from_slice(&px);
    }
    (count, out)
}

/// Compares with the reference; `Err` says how it differs (and where the images went).
fn check(name: &str, img: &RgbaImage) -> Result<(), String> {
    let path = references().join(format!("{name}.png"));
    if std::env::var_os("FERROMOL_UPDATE_REFERENCES").is_some() {
        write_png(&path, img, None).map_err(|e| e.to_string())?;
        eprintln!("wrote reference {}", path.display());
        return Ok(());
    }
    let reference = read_png(&path).map_err(|e| format!("{name}: missing reference: {e}"))?;
    if (reference.width, reference.height) != (img.width, img.height) {
        return Err(format!("{name}: size differs"));
    }
    let (count, d) = diff(&reference, img);
    let fraction = count as f64 / (img.width * img.height) as f64;
    if fraction > MAX_FRACTION {
        let out = output_dir();
        write_png(&out.join(format!("{name}.actual.png")), img, None).unwrap();
        write_png(&out.join(format!("{name}.diff.png")), &d, None).unwrap();
        return Err(format!(
            "{name}: {:.2} % of pixels differ by more than {TOLERANCE} (allowed {:.2} %); see {}",
            fraction * 100.0,
            MAX_FRACTION * 100.0,
            out.display()
        ));
    }
    Ok(())
}

/// The share of pixels that are not the white background.
fn coverage(img: &RgbaImage) -> f64 {
    let fg = img
        .pixels
        .chunks(4)
        .filter(|p| p[..3].iter().any(|&c| c < 240))
        .count();
    fg as f64 / (img.width * img.height) as f64
}

#[test]
fn every_representation_and_theme_matches_its_reference() {
    let Some(ctx) = RenderContext::for_tests("representation images") else {
        return;
    };
    let mut renderer = Renderer::new(&ctx).unwrap();
    renderer.set_post(PostSettings::off());
    let mut failures = Vec::new();
    for (name, file, reprs) in cases() {
        let s = scene(&structure(file), &reprs, SIZE).unwrap_or_else(|e| panic!("{name}: {e}"));
        let img = renderer.render_scene(&s, SIZE, SIZE).unwrap();
        let c = coverage(&img);
        if !(0.03..0.95).contains(&c) {
            failures.push(format!("{name}: {:.1} % of the image covered", c * 100.0));
        }
        if let Err(e) = check(name, &img) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
