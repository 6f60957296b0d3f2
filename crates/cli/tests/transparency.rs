//! `ferromol render` with the transparency flags, on the GPU (lavapipe in CI) and the CPU
//! engine: the flags reach the view's parameters (embedded in the PNG's project) and change
//! the picture.
//!
//! In CI (`CI` set) a missing adapter fails the GPU case; elsewhere it says so and passes.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// Renders 1HVR to `out` with `extra` flags; `None` when there is no adapter outside CI.
fn render(out: &Path, extra: &[&str]) -> Option<ferromol_render::RgbaImage> {
    let o = Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .args(["render", "testdata/structures/1hvr.pdb", "-o"])
        .arg(out)
        .args(["--width", "240", "--height", "160", "--repr", "spacefill"])
        .args(extra)
        .current_dir(repo())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    if !o.status.success() && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return None;
    }
    assert!(o.status.success(), "{extra:?}: {err}");
    Some(ferromol_render::read_png(out).unwrap())
}

fn mean_difference(a: &ferromol_render::RgbaImage, b: &ferromol_render::RgbaImage) -> f64 {
    let s: u64 = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(x, y)| x.abs_diff(*y) as u64)
        .sum();
    s as f64 / a.pixels.len() as f64
}

#[test]
fn transparency_flags_reach_the_view_and_the_image() {
    let dir = std::env::temp_dir().join(format!("ferromol-transp-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for engine in ["gpu", "cpu"] {
        let plain_png = dir.join(format!("plain-{engine}.png"));
        let xray_png = dir.join(format!("xray-{engine}.png"));
        let Some(plain) = render(&plain_png, &["--engine", engine]) else {
            continue;
        };
        let flags = [
            "--engine",
            engine,
            "--xray",
            "--transparency",
            "dpoit",
            "--dpoit-iterations",
            "3",
            "--backfaces",
            "opaque",
        ];
        let xray = render(&xray_png, &flags).expect("adapter found a moment ago");
        let project = ferromol_render::read_png_project(&xray_png).unwrap();
        for p in [
            "transparency::xray\", \"on\"",
            "transparency::mode\", \"dpoit\"",
            "transparency::dpoit_iterations\", \"3\"",
            "transparency::backfaces\", \"opaque\"",
        ] {
            assert!(project.contains(p), "{engine}: {p} missing from\n{project}");
        }
        let d = mean_difference(&plain, &xray);
        assert!(d > 5.0, "{engine}: x-ray changes the picture ({d:.2})");
    }
}
