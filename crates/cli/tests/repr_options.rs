//! `ferromol render` with `--preset`, repeated `--repr KIND[:SEL]`, `--color` and `--size`.
//!
//! In CI (`CI` set) a missing adapter fails these tests; elsewhere they say so and pass.

use std::path::PathBuf;

#[path = "support/run.rs"]
mod run;
use run::ferromol;

fn out_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferromol-repr-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Renders; `None` means no adapter outside CI.
fn render(args: &[&str]) -> Option<()> {
    let (code, err) = ferromol(args);
    if code != 0 && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return None;
    }
    assert_eq!(code, 0, "{err}");
    Some(())
}

#[test]
fn repeated_reprs_with_selections_and_themes_end_up_in_the_project() {
    let out = out_path("two.png");
    let o = out.to_str().unwrap();
    let Some(()) = render(&[
        "render",
        "testdata/structures/1hvr.pdb",
        "-o",
        o,
        "--width",
        "160",
        "--height",
        "120",
        "--repr",
        "cartoon:protein",
        "--repr",
        "ball-and-stick:hetero and not water",
        "--color",
        "secondary-structure",
        "--size",
        "b-factor",
    ]) else {
        return;
    };
    let project = ferromol_render::read_png_project(&out).unwrap();
    for needle in [
        r#"mmCreateModule("CartoonRenderer", "::repr")"#,
        r#"mmCreateModule("BallAndStickRenderer", "::repr2")"#,
        r#""::repr::selection", "protein""#,
        r#""::repr2::selection", "hetero and not water""#,
        r#""::repr::color::theme", "secondary-structure""#,
        r#""::repr2::size::theme", "b-factor""#,
        r#"mmCreateCall("SceneCall", "::repr::chain", "::repr2::objects")"#,
    ] {
        assert!(project.contains(needle), "{needle} in\n{project}");
    }
}

#[test]
fn presets_build_their_representations() {
    for (preset, want) in [
        ("default", &["CartoonRenderer", "BallAndStickRenderer"][..]),
        (
            "surface",
            &[
                "GaussianSurfaceRenderer",
                r#""::repr::selection", "protein or nucleic""#,
            ][..],
        ),
        ("spacefill", &["SpacefillRenderer"][..]),
    ] {
        let out = out_path(&format!("{preset}.png"));
        let Some(()) = render(&[
            "render",
            "testdata/structures/5i55.cif",
            "-o",
            out.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "96",
            "--preset",
            preset,
        ]) else {
            return;
        };
        let project = ferromol_render::read_png_project(&out).unwrap();
        for w in want {
            assert!(project.contains(w), "{preset}: {w} in\n{project}");
        }
    }
}

#[test]
fn bad_repr_options_are_user_errors() {
    let o = out_path("bad.png");
    let o = o.to_str().unwrap();
    let file = "testdata/structures/1hvr.pdb";
    let (code, err) = ferromol(&["render", file, "-o", o, "--repr", "ribbon:protein"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("unknown representation `ribbon`"), "{err}");
    let (code, err) = ferromol(&["render", file, "-o", o, "--color", "rainbowish"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("hydrophobicity"), "lists the themes: {err}");
    let (code, err) = ferromol(&[
        "render", file, "-o", o, "--preset", "cartoon", "--repr", "lines",
    ]);
    assert_eq!(code, 1, "{err}");
    let (code, err) = ferromol(&[
        "render",
        "examples/representations.lua",
        "-o",
        o,
        "--color",
        "chain",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("apply to structure files"), "{err}");
    let (code, err) = ferromol(&["render", file, "-o", o, "--repr", "lines:resname ("]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("selection `resname (`"), "{err}");
}

#[test]
fn the_representations_example_project_renders() {
    let out = out_path("example.png");
    let Some(()) = render(&[
        "render",
        "examples/representations.lua",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "120",
        "--height",
        "90",
    ]) else {
        return;
    };
    let project = ferromol_render::read_png_project(&out).unwrap();
    assert!(project.contains("LinesRenderer") && project.contains("hydrophobicity"));
}
