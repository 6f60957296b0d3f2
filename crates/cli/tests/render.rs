//! `ferromol render` and `mmScreenshot` end to end on the GPU engine (lavapipe in CI).
//!
//! In CI (`CI` set) a missing adapter fails these tests; elsewhere they say so and pass.

use std::path::PathBuf;
use std::process::Command;

#[path = "support/run.rs"]
mod run;
use run::{ferromol, repo};

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("ferromol-render-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Renders or reports why not; `None` means no adapter outside CI.
fn render(args: &[&str]) -> Option<String> {
    let (code, err) = ferromol(args);
    if code != 0 && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return None;
    }
    assert_eq!(code, 0, "{err}");
    Some(err)
}

/// Fraction of pixels unlike the white background and the foreground's bounding box.
fn foreground(img: &ferromol_render::RgbaImage) -> (f64, [u32; 4]) {
    let (mut n, mut bb) = (0usize, [u32::MAX, u32::MAX, 0, 0]);
    for y in 0..img.height {
        for x in 0..img.width {
            let i = ((y * img.width + x) * 4) as usize;
            let p = &img.pixels[i..i + 3];
            if p.iter().any(|&c| c < 235) {
                n += 1;
                bb = [bb[0].min(x), bb[1].min(y), bb[2].max(x), bb[3].max(y)];
            }
        }
    }
    (n as f64 / (img.width * img.height) as f64, bb)
}

#[test]
fn render_a_real_structure_framed_at_the_requested_size() {
    let dir = scratch("framed");
    let out = dir.join("1hvr.png");
    let Some(_) = render(&[
        "render",
        "testdata/structures/1hvr.pdb",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "640",
        "--height",
        "360",
        "--repr",
        "spacefill",
    ]) else {
        return;
    };
    let img = ferromol_render::read_png(&out).unwrap();
    assert_eq!((img.width, img.height), (640, 360));
    let (fraction, bb) = foreground(&img);
    assert!(
        fraction > 0.2 && fraction < 0.8,
        "the molecule fills a good part: {fraction}"
    );
    // Framed: some background on every side, and the molecule spans most of the shorter side.
    assert!(
        bb[0] > 2 && bb[1] > 2 && bb[2] < 637 && bb[3] < 357,
        "margins: {bb:?}"
    );
    assert!(bb[3] - bb[1] > 360 / 2, "fills the height: {bb:?}");
    // The PNG embeds a project that reproduces the image.
    let project = ferromol_render::read_png_project(&out).expect("a tEXt chunk `ferromol project`");
    assert!(
        project.contains("mmCreateView(") && project.contains("SpacefillRenderer"),
        "{project}"
    );
    let again = dir.join("again.png");
    let lua = dir.join("embedded.lua");
    std::fs::write(&lua, &project).unwrap();
    render(&[
        "render",
        lua.to_str().unwrap(),
        "-o",
        again.to_str().unwrap(),
    ])
    .unwrap();
    let img2 = ferromol_render::read_png(&again).unwrap();
    assert_eq!(
        img.pixels, img2.pixels,
        "the embedded project renders the same image"
    );
}

#[test]
fn ball_and_stick_background_and_particles() {
    let dir = scratch("bas");
    let out = dir.join("bas.png");
    let Some(_) = render(&[
        "render",
        "testdata/structures/5i55.cif",
        "-o",
        out.to_str().unwrap(),
        "--repr",
        "ball-and-stick",
        "--width",
        "320",
        "--height",
        "240",
        "--background",
        "black",
    ]) else {
        return;
    };
    let img = ferromol_render::read_png(&out).unwrap();
    assert_eq!(&img.pixels[0..4], &[0, 0, 0, 255], "black corner");
    // MMPLD particles through the particle renderer.
    let mmpld = dir.join("p.mmpld");
    let (code, err) = ferromol(&[
        "convert",
        "testdata/structures/1hvr.pdb",
        mmpld.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let out = dir.join("particles.png");
    render(&[
        "render",
        mmpld.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "200",
        "--height",
        "200",
    ])
    .unwrap();
    let (fraction, _) = foreground(&ferromol_render::read_png(&out).unwrap());
    assert!(fraction > 0.2, "{fraction}");
}

#[test]
fn lua_project_ending_in_a_screenshot() {
    let dir = scratch("lua");
    let shot = dir.join("shot.png");
    let project = dir.join("shot.lua");
    std::fs::write(
        &project,
        format!(
            r#"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("SpacefillRenderer", "::repr")
mmCreateCall("StructureCall", "::repr::input", "::loader::output")
mmCreateCall("SceneCall", "::view::objects", "::repr::objects")
mmSetParamValue("::loader::filename", "{}")
mmSetFramebufferSize(300, 200)
mmRenderNextFrame()
mmScreenshot("shot.png")
"#,
            repo().join("testdata/structures/1hvr.pdb").display()
        ),
    )
    .unwrap();
    let (code, err) = Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .args(["run", project.to_str().unwrap()])
        .current_dir(&dir)
        .output()
        .map(|o| {
            (
                o.status.code().unwrap_or(-1),
                String::from_utf8_lossy(&o.stderr).into_owned(),
            )
        })
        .unwrap();
    if code != 0 && err.contains("no GPU adapter") && std::env::var_os("CI").is_none() {
        eprintln!("SKIPPING (no GPU adapter and not in CI): {err}");
        return;
    }
    assert_eq!(code, 0, "{err}");
    let img = ferromol_render::read_png(&shot).unwrap();
    assert_eq!((img.width, img.height), (300, 200));
    assert!(ferromol_render::read_png_project(&shot)
        .unwrap()
        .contains("StructureLoader"));
}

#[test]
fn cpu_engine_renders_without_a_gpu() {
    let dir = scratch("cpu");
    let out = dir.join("cpu.png");
    // No Vulkan driver at all: `--engine cpu` needs none, and `auto` falls back to it.
    for engine in ["cpu", "auto"] {
        let o = Command::new(env!("CARGO_BIN_EXE_ferromol"))
            .args([
                "-v",
                "render",
                "testdata/structures/1hvr.pdb",
                "-o",
                out.to_str().unwrap(),
            ])
            .args([
                "--width",
                "320",
                "--height",
                "180",
                "--engine",
                engine,
                "--ao",
                "4",
                "--shadows",
            ])
            .env("VK_ICD_FILENAMES", "/nonexistent.json")
            .env("VK_DRIVER_FILES", "/nonexistent.json")
            .current_dir(repo())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{engine}: {err}");
        let img = ferromol_render::read_png(&out).unwrap();
        assert_eq!((img.width, img.height), (320, 180));
        let (fraction, bb) = foreground(&img);
        assert!(
            fraction > 0.08 && bb[0] > 2 && bb[2] < 317,
            "{engine}: {fraction} {bb:?}"
        );
        let project = ferromol_render::read_png_project(&out).unwrap();
        assert!(
            project.contains("quality::ao_samples\", \"4\""),
            "{project}"
        );
    }
}

#[test]
fn gpu_engine_without_adapter_and_missing_views_are_clear_errors() {
    let dir = scratch("errors");
    let o = Command::new(env!("CARGO_BIN_EXE_ferromol"))
        .args([
            "render",
            "testdata/structures/1hvr.pdb",
            "-o",
            dir.join("x.png").to_str().unwrap(),
        ])
        .args(["--engine", "gpu"])
        .env("VK_ICD_FILENAMES", "/nonexistent.json")
        .env("VK_DRIVER_FILES", "/nonexistent.json")
        .current_dir(repo())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("mesa-vulkan-drivers") && err.contains("--engine cpu"),
        "{err}"
    );
    let p = dir.join("noview.lua");
    std::fs::write(&p, "mmCreateModule('StructureLoader', '::l')\n").unwrap();
    let (code, err) = ferromol(&[
        "render",
        p.to_str().unwrap(),
        "-o",
        dir.join("y.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("no view"), "{err}");
}
