//! `ferromol render` effect flags end to end: backdrops on both engines, every post effect
//! on the GPU engine (lavapipe in CI), and clear errors for bad backdrop files.
//!
//! In CI (`CI` set) a missing adapter fails the GPU tests; elsewhere they say so and pass.

use std::path::PathBuf;
use std::process::Command;

#[path = "support/run.rs"]
mod run;
use run::{ferromol, repo};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "ferromol-effects-cli-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Renders or reports why not; `false` means no adapter outside CI.
fn render(args: &[&str]) -> bool {
    let (code, err) = ferromol(args);
    if code != 0 && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return false;
    }
    assert_eq!(code, 0, "{args:?}: {err}");
    true
}

const PDB: &str = "testdata/structures/1hvr.pdb";
const SKY: &str = "crates/render/tests/references/background_equirect.png";

#[test]
fn gradient_backdrop_is_the_same_on_both_engines() {
    let dir = scratch("gradient");
    let mut corners = Vec::new();
    for engine in ["gpu", "cpu"] {
        let out = dir.join(format!("{engine}.png"));
        let o = out.to_str().unwrap();
        let args = [
            "render",
            PDB,
            "-o",
            o,
            "--width",
            "80",
            "--height",
            "60",
            "--engine",
            engine,
            "--background",
            "#ff0000",
            "--background-gradient",
            "vertical",
            "--background2",
            "#0000ff",
        ];
        if !render(&args) {
            return;
        }
        let img = ferromol_render::read_png(&out).unwrap();
        let project = ferromol_render::read_png_project(&out).unwrap();
        assert!(project.contains("background::kind"), "{project}");
        corners.push((img.pixel(0, 0), img.pixel(0, 59)));
    }
    for (top, bottom) in &corners {
        assert!(top[0] > 240 && top[2] < 15, "top {top:?}");
        assert!(bottom[2] > 240 && bottom[0] < 15, "bottom {bottom:?}");
    }
    let d = |a: [u8; 4], b: [u8; 4]| a.iter().zip(b).map(|(x, y)| x.abs_diff(y)).max().unwrap();
    assert!(d(corners[0].0, corners[1].0) <= 2 && d(corners[0].1, corners[1].1) <= 2);
}

#[test]
fn every_effect_flag_renders() {
    let dir = scratch("flags");
    let sets: [&[&str]; 6] = [
        &["--fxaa", "--outline"],
        &[
            "--smaa",
            "--ssao-multi-scale",
            "--shadows-ss",
            "--shadow-distance",
            "5",
        ],
        &[
            "--no-antialias",
            "--bloom",
            "luminance",
            "--bloom-threshold",
            "0.5",
        ],
        &["--dof", "sphere", "--dof-blur", "4", "--bloom"],
        &["--skybox", SKY],
        &["--background-image", SKY, "--samples", "2"],
    ];
    for (i, flags) in sets.iter().enumerate() {
        let out = dir.join(format!("{i}.png"));
        let mut args = vec![
            "render",
            PDB,
            "-o",
            out.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "48",
            "--engine",
            "gpu",
        ];
        args.extend_from_slice(flags);
        if !render(&args) {
            return;
        }
        assert!(ferromol_render::read_png(&out).is_ok());
    }
}

#[test]
fn bad_backdrop_files_are_named() {
    let dir = scratch("bad");
    let out = dir.join("x.png");
    let o = out.to_str().unwrap();
    let (code, err) = ferromol(&[
        "render",
        PDB,
        "-o",
        o,
        "--engine",
        "cpu",
        "--width",
        "8",
        "--height",
        "8",
        "--background-image",
        "/nonexistent/backdrop.png",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("/nonexistent/backdrop.png"), "{err}");
    let (code, err) = ferromol(&[
        "render",
        PDB,
        "-o",
        o,
        "--engine",
        "cpu",
        "--width",
        "8",
        "--height",
        "8",
        "--skybox",
        "a.png,b.png",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("2 faces"), "{err}");
    // Conflicting antialiasing flags are refused by the parser.
    let (code, err) = ferromol(&["render", PDB, "-o", o, "--fxaa", "--no-antialias"]);
    assert!(code != 0 && err.contains("--no-antialias"), "{err}");
}

/// Lua sets the same view parameters the flags do: a radial backdrop and FXAA from a project.
#[test]
fn lua_project_sets_effect_parameters() {
    let dir = scratch("lua");
    let project = dir.join("fx.lua");
    std::fs::write(
        &project,
        format!(
            r##"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("SpacefillRenderer", "::repr")
mmCreateCall("StructureCall", "::repr::input", "::loader::output")
mmCreateCall("SceneCall", "::view::objects", "::repr::objects")
mmSetParamValue("::loader::filename", "{}")
mmSetParamValue("::view::post::antialias", "fxaa")
mmSetParamValue("::view::post::shadows", "true")
mmSetParamValue("::view::background", "#000000")
mmSetParamValue("::view::background::kind", "radial")
mmSetParamValue("::view::background::color2", "#ffffff")
mmSetFramebufferSize(90, 60)
mmRenderNextFrame()
mmScreenshot("fx.png")
"##,
            repo().join(PDB).display()
        ),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .args(["run", project.to_str().unwrap()])
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return;
    }
    assert!(out.status.success(), "{err}");
    let shot = dir.join("fx.png");
    let img = ferromol_render::read_png(&shot).unwrap();
    // The radial backdrop: white corners.
    assert!(img.pixel(0, 0)[0] > 240, "{:?}", img.pixel(0, 0));
    let project = ferromol_render::read_png_project(&shot).unwrap();
    assert!(
        project.contains("post::antialias") && project.contains("fxaa"),
        "{project}"
    );
}
