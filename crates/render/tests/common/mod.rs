//! Shared helpers of the GPU tests: context creation (failing under CI when no adapter
//! exists), reference-image comparison and small scenes.
#![allow(dead_code)]

pub mod pbr_grid;
pub mod raycast;

use ferromol_data::scene::*;
use ferromol_render::{read_png, write_png, RenderContext, RgbaImage};
use std::path::PathBuf;

/// A Vulkan context (lavapipe in CI); see [`RenderContext::for_tests`].
pub fn context() -> Option<RenderContext> {
    RenderContext::for_tests("render")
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

/// The pixel `(x, y)` where world point `p` lands in a `w × h` image.
pub fn project(cam: &Camera, w: u32, h: u32, p: [f32; 3]) -> (u32, u32) {
    let vp = math::mul(
        &cam.projection_matrix(w as f32 / h as f32),
        &cam.view_matrix(),
    );
    let c = math::transform_vec4(&vp, [p[0], p[1], p[2], 1.0]);
    let (nx, ny) = (c[0] / c[3], c[1] / c[3]);
    (
        ((nx + 1.0) * 0.5 * w as f32) as u32,
        ((1.0 - ny) * 0.5 * h as f32) as u32,
    )
}

/// A scene with every primitive kind (used by tiles and reference tests).
pub fn showcase_scene() -> Scene {
    let atoms = vec![
        [-3.0, 0.0, 0.0],
        [-1.5, 1.0, 0.5],
        [0.0, 0.0, 0.0],
        [1.5, 1.0, -0.5],
    ];
    let colors = vec![
        [0.9, 0.2, 0.2, 1.0],
        [0.2, 0.4, 0.9, 1.0],
        [0.9, 0.9, 0.9, 1.0],
        [0.2, 0.8, 0.3, 1.0],
    ];
    let balls = RenderObject::new(Primitive::Spheres {
        centers: atoms.clone(),
        radii: vec![0.45],
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(colors.clone()),
        ..Style::default()
    });
    let sticks = RenderObject::new(Primitive::Cylinders {
        starts: atoms[..3].to_vec(),
        ends: atoms[1..].to_vec(),
        radii: vec![0.18],
        caps: CylinderCaps::Flat,
        groups: Some(vec![[0, 1], [1, 2], [2, 3]]),
    })
    .with_style(Style {
        color: ColorSource::PerGroup(colors),
        ..Style::default()
    });
    let capsules = RenderObject::new(Primitive::Cylinders {
        starts: vec![[-3.5, -1.0, 1.0]],
        ends: vec![[-1.0, -1.2, -0.5]],
        radii: vec![0.3],
        caps: CylinderCaps::Round,
        groups: None,
    })
    .with_style(Style::uniform([0.9, 0.5, 0.1, 1.0]));
    let mesh = RenderObject::new(Primitive::Mesh {
        positions: vec![
            [-4.0, -2.0, -2.0],
            [4.0, -2.0, -2.0],
            [4.0, -2.0, 2.0],
            [-4.0, -2.0, 2.0],
            [0.0, -0.5, -2.5],
        ],
        normals: None,
        indices: vec![0, 1, 2, 0, 2, 3, 0, 4, 1],
        groups: Some(vec![0, 0, 0, 0, 1]),
    })
    .with_style(Style {
        color: ColorSource::PerGroup(vec![[0.95, 0.8, 0.4, 1.0], [0.3, 0.8, 0.9, 1.0]]),
        ..Style::default()
    });
    let points = RenderObject::new(Primitive::Points {
        positions: (0..20).map(|i| [-4.0 + i as f32 * 0.4, 2.5, 0.0]).collect(),
        size_px: 5.0,
        groups: None,
    })
    .with_style(Style::uniform([0.5, 0.0, 0.5, 1.0]));
    let lines = RenderObject::new(Primitive::Lines {
        starts: vec![[-4.0, -1.5, 0.0], [-4.0, -1.0, 0.0]],
        ends: vec![[4.0, -1.5, 0.0], [4.0, 2.0, 0.0]],
        width_px: 3.0,
        groups: None,
    })
    .with_style(Style::uniform([0.1, 0.1, 0.1, 1.0]));
    let mut glass = RenderObject::new(Primitive::Spheres {
        centers: vec![[3.0, 0.0, 0.0]],
        radii: vec![1.0],
        groups: None,
    })
    .with_style(Style {
        alpha: 0.4,
        ..Style::uniform([0.2, 0.6, 1.0, 1.0])
    });
    glass.instances = vec![math::IDENTITY, math::translation([0.0, 0.0, -3.0])];
    let mut s = Scene {
        objects: vec![mesh, balls, sticks, capsules, points, lines, glass],
        ..Scene::default()
    };
    s.camera = Camera::look_at([1.0, 2.0, 10.0], [0.0; 3], [0.0, 1.0, 0.0]);
    s.fit_camera(4.0 / 3.0);
    s
}
