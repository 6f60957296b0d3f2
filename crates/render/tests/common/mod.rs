//! Shared helpers of the GPU tests: context creation (failing under CI when no adapter
//! exists), reference-image comparison and small scenes.
#![allow(dead_code)]

pub mod raycast;

use ferromol_data::scene::*;
use ferromol_render::{read_png, write_png, RenderContext, RgbaImage};
use std::path::PathBuf;

/// A Vulkan context (lavapipe in CI). Under `CI` a missing adapter fails the test;
/// locally it prints a loud message and the test returns early.
pub fn context() -> Option<RenderContext> {
    match RenderContext::new_headless_with(wgpu::Backends::VULKAN) {
        Ok(c) => Some(c),
        Err(e) => {
            if std::env::var_os("CI").is_some() {
                panic!("CI is set but no GPU adapter is available: {e}");
            }
            eprintln!("\n!!!!!!!! SKIPPING GPU TEST: {e} !!!!!!!!\n");
            None
        }
    }
}

/// Where failing image tests write `<name>.actual.png` and `<name>.diff.png`.
pub fn output_dir() -> PathBuf {
    let d = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../target/render-test-output"
    ));
    std::fs::create_dir_all(&d).expect("create target/render-test-output");
    d
}

/// Compares `image` with `tests/references/<name>.png`: a pixel differs when any channel
/// differs by more than `tolerance`; the test fails when more than `max_fraction` differ.
/// With `FERROMOL_UPDATE_REFERENCES=1` the reference is (re)written instead.
pub fn check_reference(name: &str, image: &RgbaImage, tolerance: u8, max_fraction: f64) {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/references"))
        .join(format!("{name}.png"));
    if std::env::var_os("FERROMOL_UPDATE_REFERENCES").is_some() {
        write_png(&path, image, None).expect("write reference");
        eprintln!("wrote reference {}", path.display());
        return;
    }
    let reference =
        read_png(&path).unwrap_or_else(|e| panic!("missing reference {}: {e}", path.display()));
    assert_eq!(
        (reference.width, reference.height),
        (image.width, image.height),
        "{name}: size differs"
    );
    let (count, diff) = diff_images(&reference, image, tolerance);
    let fraction = count as f64 / (image.width as f64 * image.height as f64);
    if fraction > max_fraction {
        let out = output_dir();
        write_png(&out.join(format!("{name}.actual.png")), image, None).unwrap();
        write_png(&out.join(format!("{name}.diff.png")), &diff, None).unwrap();
        panic!(
            "{name}: {count} pixels ({:.3} %) differ by more than {tolerance} levels (allowed {:.3} %); see {}",
            fraction * 100.0,
            max_fraction * 100.0,
            out.display()
        );
    }
}

/// Counts pixels differing by more than `tolerance` in any channel; the diff image marks them red.
pub fn diff_images(a: &RgbaImage, b: &RgbaImage, tolerance: u8) -> (usize, RgbaImage) {
    let mut diff = RgbaImage::new(a.width, a.height);
    let mut count = 0;
    for (i, (pa, pb)) in a.pixels.chunks(4).zip(b.pixels.chunks(4)).enumerate() {
        let d = pa
            .iter()
            .zip(pb)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        let o = i * 4;
        if d > tolerance {
            count += 1;
            diff.pixels[o..o + 4].copy_from_slice(&[255, 0, 0, 255]);
        } else {
            let g = pa[0] / 4 + pa[1] / 4 + pa[2] / 4;
            diff.pixels[o..o + 4].copy_from_slice(&[g, g, g, 255]);
        }
    }
    (count, diff)
}

/// A camera at distance `d` on +z looking at the origin.
pub fn front_camera(d: f32, projection: Projection) -> Camera {
    Camera {
        position: [0.0, 0.0, d],
        target: [0.0; 3],
        near: 1.0,
        far: 2.0 * d,
        projection,
        ..Camera::default()
    }
}

/// A scene of the given objects with a white background and Mol*'s lights.
pub fn scene(objects: Vec<RenderObject>, camera: Camera) -> Scene {
    Scene {
        objects,
        camera,
        ..Scene::default()
    }
}

/// Unit-radius spheres at `centers` in one colour.
pub fn spheres(centers: Vec<[f32; 3]>, radius: f32, rgba: [f32; 4]) -> RenderObject {
    RenderObject::new(Primitive::Spheres {
        centers,
        radii: vec![radius],
        groups: None,
    })
    .with_style(Style::uniform(rgba))
}

/// True when the RGB of `p` is closest to `rgb` (dominant channel test for shaded colours).
pub fn dominant(p: [u8; 4]) -> usize {
    let mut best = 0;
    for c in 1..3 {
        if p[c] > p[best] {
            best = c;
        }
    }
    best
}

/// Is the pixel the background white?
pub fn is_background(p: [u8; 4]) -> bool {
    p[0] > 250 && p[1] > 250 && p[2] > 250
}
