//! `ferromol render --assembly 1 --color-by-operator --labels chain` on 3JQH (a 24-meric
//! filament): a reference image on the GPU engine (lavapipe in CI; there a missing adapter
//! fails), the CPU engine against it, and the embedded project reproducing the image.

use std::path::{Path, PathBuf};

#[path = "support/run.rs"]
mod run;
use run::{ferromol, repo};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferromol-asm-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn foreground(img: &ferromol_render::RgbaImage) -> Vec<bool> {
    img.pixels
        .chunks(4)
        .map(|p| p[..3].iter().any(|&c| c < 235))
        .collect()
}

/// Compares with `tests/references/<name>.png` (rewritten with FERROMOL_UPDATE_REFERENCES=1);
/// writes the actual image beside the failure.
fn check_reference(name: &str, img: &ferromol_render::RgbaImage, tolerance: u8, max_fraction: f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/references")
        .join(format!("{name}.png"));
    if std::env::var_os("FERROMOL_UPDATE_REFERENCES").is_some() {
        ferromol_render::write_png(&path, img, None).unwrap();
        return;
    }
    let reference = ferromol_render::read_png(&path)
        .unwrap_or_else(|e| panic!("missing reference {}: {e}", path.display()));
    assert_eq!((reference.width, reference.height), (img.width, img.height));
    let mut diff = ferromol_render::RgbaImage::new(img.width, img.height);
    let mut count = 0;
    for (i, (a, b)) in reference
        .pixels
        .chunks(4)
        .zip(img.pixels.chunks(4))
        .enumerate()
    {
        let d = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
        if d > tolerance {
            count += 1;
            diff.pixels[i * 4..i * 4 + 4].copy_from_slice(&[255, 0, 0, 255]);
        } else {
            diff.pixels[i * 4..i * 4 + 4].copy_from_slice(&[a[0] / 3, a[1] / 3, a[2] / 3, 255]);
        }
    }
    let fraction = count as f64 / (img.width * img.height) as f64;
    if fraction > max_fraction {
        let out = repo().join("target/render-test-output");
        std::fs::create_dir_all(&out).unwrap();
        ferromol_render::write_png(&out.join(format!("{name}.actual.png")), img, None).unwrap();
        ferromol_render::write_png(&out.join(format!("{name}.diff.png")), &diff, None).unwrap();
        panic!(
            "{name}: {:.3} % of pixels differ; see {}",
            fraction * 100.0,
            out.display()
        );
    }
}

#[test]
fn assembly_coloured_by_operator_with_chain_labels() {
    let dir = scratch("3jqh");
    let gpu = dir.join("gpu.png");
    let cpu = dir.join("cpu.png");
    let file = format!(
        "{}/../../../shared/data/structures/3JQH.cif",
        env!("CARGO_MANIFEST_DIR")
    );
    let common = [
        "render",
        file.as_str(),
        "--width",
        "480",
        "--height",
        "360",
        "--repr",
        "spacefill",
        "--assembly",
        "1",
        "--color-by-operator",
        "--labels",
        "chain",
        "--label-size",
        "18",
        "--no-ssao",
        "--no-antialias",
    ];
    let run = |out: &Path, extra: &[&str]| {
        let mut args: Vec<&str> = common.to_vec();
        args.extend_from_slice(&["-o", out.to_str().unwrap()]);
        args.extend_from_slice(extra);
        ferromol(&args)
    };
    let (code, err) = run(&gpu, &[]);
    if code != 0 && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return;
    }
    assert_eq!(code, 0, "{err}");
    let img = ferromol_render::read_png(&gpu).unwrap();
    check_reference("assembly_3jqh_labels", &img, 8, 0.005);
    // 24 copies in operator colours: many distinct saturated hues.
    let mut hues = std::collections::HashSet::new();
    for p in img.pixels.chunks(4) {
        let (mx, mn) = (p[..3].iter().max().unwrap(), p[..3].iter().min().unwrap());
        if mx - mn > 60 {
            hues.insert((p[0] / 64, p[1] / 64, p[2] / 64));
        }
    }
    assert!(hues.len() >= 8, "{} hue bins", hues.len());
    let project = ferromol_render::read_png_project(&gpu).unwrap();
    assert!(
        project.contains("Assembly") && project.contains("Labels"),
        "{project}"
    );
    // The CPU engine draws the same instances and labels.
    let (code, err) = run(&cpu, &["--engine", "cpu"]);
    assert_eq!(code, 0, "{err}");
    let traced = ferromol_render::read_png(&cpu).unwrap();
    let (a, b) = (foreground(&img), foreground(&traced));
    let inter = a.iter().zip(&b).filter(|(x, y)| **x && **y).count();
    let union = a.iter().zip(&b).filter(|(x, y)| **x || **y).count();
    let iou = inter as f64 / union.max(1) as f64;
    assert!(iou > 0.95, "GPU/CPU foreground IoU {iou}");
}

#[test]
fn operator_colour_theme_matches_colour_by_operator() {
    let dir = scratch("3jqh-theme");
    let file = format!(
        "{}/../../../shared/data/structures/3JQH.cif",
        env!("CARGO_MANIFEST_DIR")
    );
    let render = |out: &Path, colouring: &[&str]| {
        let mut args = vec![
            "render",
            file.as_str(),
            "--width",
            "240",
            "--height",
            "180",
            "--repr",
            "spacefill",
            "--assembly",
            "1",
            "--no-ssao",
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(colouring);
        ferromol(&args)
    };
    let (theme, flag) = (dir.join("theme.png"), dir.join("flag.png"));
    let (code, err) = render(&theme, &["--color", "operator"]);
    if code != 0 && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return;
    }
    assert_eq!(code, 0, "{err}");
    let (code, err) = render(&flag, &["--color-by-operator"]);
    assert_eq!(code, 0, "{err}");
    let (a, b) = (
        ferromol_render::read_png(&theme).unwrap(),
        ferromol_render::read_png(&flag).unwrap(),
    );
    let differing = a
        .pixels
        .chunks(4)
        .zip(b.pixels.chunks(4))
        .filter(|(x, y)| x.iter().zip(*y).any(|(p, q)| p.abs_diff(*q) > 2))
        .count();
    assert_eq!(differing, 0, "the theme and the Assembly flag colour alike");
    let project = ferromol_render::read_png_project(&theme).unwrap();
    assert!(
        project.contains(r#""::repr::color::theme", "operator""#),
        "{project}"
    );
    // Without the operator colouring the copies share their chain colour.
    let plain = dir.join("plain.png");
    let (code, err) = render(&plain, &[]);
    assert_eq!(code, 0, "{err}");
    let c = ferromol_render::read_png(&plain).unwrap();
    let hue_bins = |img: &ferromol_render::RgbaImage| {
        let mut hues = std::collections::HashSet::new();
        for p in img.pixels.chunks(4) {
            let (mx, mn) = (p[..3].iter().max().unwrap(), p[..3].iter().min().unwrap());
            if mx - mn > 60 {
                hues.insert((p[0] / 64, p[1] / 64, p[2] / 64));
            }
        }
        hues.len()
    };
    assert!(
        hue_bins(&a) > hue_bins(&c) + 3,
        "{} vs {}",
        hue_bins(&a),
        hue_bins(&c)
    );
}
