//! Transparency: each compositing mode against an exact per-pixel reference on overlapping
//! transparent spheres (sorted layers composited on the CPU), and an image test per mode,
//! backface mode and x-ray.
//! Regenerate the images with `FERROMOL_UPDATE_REFERENCES=1 cargo test -p ferromol-render
//! --test transparency`.

mod common;

use common::raycast::pixel_ray;
use common::*;
use ferromol_data::scene::*;
use ferromol_render::{PostSettings, Renderer, RgbaImage, TransparencyMode, TransparencySettings};

const W: u32 = 160;
const H: u32 = 120;
const BACKGROUND: [f32; 4] = [0.95, 0.95, 0.95, 1.0];

/// Three overlapping unlit spheres of different colours and opacities, each its own object.
fn glass_spheres() -> Vec<([f32; 3], f32, [f32; 4])> {
    vec![
        ([-0.8, 0.1, 0.6], 1.3, [0.9, 0.1, 0.1, 0.5]),
        ([0.6, 0.4, 0.0], 1.4, [0.1, 0.8, 0.2, 0.4]),
        ([0.0, -0.6, -0.9], 1.5, [0.1, 0.2, 0.9, 0.6]),
    ]
}

fn glass_scene(backfaces: Backfaces) -> Scene {
    let objects = glass_spheres()
        .into_iter()
        .map(|(c, r, rgba)| {
            RenderObject::new(Primitive::Spheres {
                centers: vec![c],
                radii: vec![r],
                groups: None,
            })
            .with_style(Style {
                alpha: rgba[3],
                ..Style::uniform([rgba[0], rgba[1], rgba[2], 1.0])
            })
            .with_flags(ObjectFlags {
                unlit: true,
                backfaces,
                ..ObjectFlags::default()
            })
        })
        .collect();
    let mut s = scene(objects, front_camera(10.0, Projection::Orthographic));
    s.camera.fov_y_deg = 30.0;
    s.background = BACKGROUND;
    s
}

/// The exact image: every sphere surface the ray crosses (entries, and exits when back
/// faces show), sorted by distance and composited front to back over the background.
fn reference(s: &Scene, backfaces: Backfaces) -> Vec<[f64; 3]> {
    let spheres = glass_spheres();
    let mut out = Vec::with_capacity((W * H) as usize);
    for y in 0..H {
        for x in 0..W {
            let (o, d) = pixel_ray(&s.camera, W, H, x, y);
            let mut layers: Vec<(f64, [f32; 4])> = Vec::new();
            for (c, r, rgba) in &spheres {
                let oc = [0, 1, 2].map(|k| o[k] - c[k] as f64);
                let b = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
                let k = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - (*r as f64).powi(2);
                let h = b * b - k;
                if h < 0.0 {
                    continue;
                }
                layers.push((-b - h.sqrt(), *rgba));
                if backfaces == Backfaces::On {
                    layers.push((-b + h.sqrt(), *rgba));
                }
            }
            layers.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut acc = [0.0f64; 3];
            let mut t = 1.0f64;
            for (_, c) in layers {
                let a = c[3] as f64;
                for k in 0..3 {
                    acc[k] += t * a * c[k] as f64;
                }
                t *= 1.0 - a;
            }
            out.push([0, 1, 2].map(|k| acc[k] + t * BACKGROUND[k] as f64));
        }
    }
    out
}

/// Mean absolute error (8-bit levels, over channels) on pixels some sphere covers.
fn error(img: &RgbaImage, reference: &[[f64; 3]]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (i, r) in reference.iter().enumerate() {
        if r.iter()
            .zip(BACKGROUND)
            .all(|(a, b)| (a - b as f64).abs() < 1e-9)
        {
            continue;
        }
        for (k, v) in r.iter().enumerate() {
            sum += (img.pixels[i * 4 + k] as f64 - v * 255.0).abs();
        }
        n += 3;
    }
    assert!(n > 3000, "the spheres cover the image");
    sum / n as f64
}

fn render(r: &mut Renderer, s: &Scene, mode: TransparencyMode, iterations: u32) -> RgbaImage {
    r.set_post(PostSettings::off());
    r.set_transparency(TransparencySettings {
        mode,
        dpoit_iterations: iterations,
    });
    r.render_scene(s, W, H).unwrap()
}

#[test]
fn modes_against_sorted_reference() {
    let Some(ctx) = context() else { return };
    assert!(
        ctx.device
            .features()
            .contains(wgpu::Features::FLOAT32_BLENDABLE),
        "lavapipe blends float32 targets, so depth peeling really runs"
    );
    let mut r = Renderer::new(&ctx).unwrap();
    for backfaces in [Backfaces::On, Backfaces::Off] {
        let s = glass_scene(backfaces);
        let exact = reference(&s, backfaces);
        let wboit = error(&render(&mut r, &s, TransparencyMode::Wboit, 2), &exact);
        let dpoit = error(&render(&mut r, &s, TransparencyMode::Dpoit, 2), &exact);
        let dpoit_many = error(&render(&mut r, &s, TransparencyMode::Dpoit, 4), &exact);
        let blended = error(&render(&mut r, &s, TransparencyMode::Blended, 2), &exact);
        eprintln!(
            "backfaces {backfaces:?}: mean error in levels vs sorted reference: \
             WBOIT {wboit:.2}, DPOIT(2) {dpoit:.2}, DPOIT(4) {dpoit_many:.2}, blended {blended:.2}"
        );
        assert!(
            dpoit < wboit,
            "{backfaces:?}: DPOIT ({dpoit:.2}) must beat WBOIT ({wboit:.2})"
        );
        // Four peels take ten layers: only rounding (RGBA16F, RGBA8) and silhouette pixels
        // remain.
        assert!(
            dpoit_many < 1.0,
            "{backfaces:?}: DPOIT(4) error {dpoit_many:.2}"
        );
        assert!(
            dpoit_many <= dpoit + 1e-9,
            "more peels never hurt: {dpoit_many:.2} vs {dpoit:.2}"
        );
        // Sorting whole objects goes wrong where the spheres interpenetrate, so blending
        // is only stated; it must still show every sphere over the background.
        assert!(blended < 3.0 * wboit, "{backfaces:?}: blended {blended:.2}");
    }
}

/// A lit scene with every impostor kind and a mesh, transparent, over opaque spheres.
fn mixed_scene(backfaces: Backfaces, xray: Xray) -> Scene {
    let mut s = showcase_scene();
    for o in &mut s.objects {
        if matches!(
            o.primitive,
            Primitive::Spheres { .. } | Primitive::Cylinders { .. } | Primitive::Mesh { .. }
        ) && o.style.alpha >= 1.0
        {
            o.style.alpha = 0.55;
        }
        o.flags.backfaces = backfaces;
        o.flags.xray = xray;
    }
    // Something opaque behind, so the composite over it shows.
    s.objects.push(spheres(
        vec![[-1.0, 0.5, -3.0], [1.5, -0.5, -3.5]],
        1.2,
        [0.9, 0.6, 0.1, 1.0],
    ));
    s
}

const TOLERANCE: u8 = 8;
const MAX_FRACTION: f64 = 0.005;

fn check(name: &str, s: &Scene, mode: TransparencyMode) {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_post(PostSettings::off());
    r.set_transparency(TransparencySettings {
        mode,
        dpoit_iterations: 2,
    });
    let img = r.render_scene(s, 320, 240).unwrap();
    check_reference(name, &img, TOLERANCE, MAX_FRACTION);
}

#[test]
fn reference_wboit() {
    check(
        "transparency_wboit",
        &mixed_scene(Backfaces::On, Xray::Off),
        TransparencyMode::Wboit,
    );
}

#[test]
fn reference_dpoit() {
    check(
        "transparency_dpoit",
        &mixed_scene(Backfaces::On, Xray::Off),
        TransparencyMode::Dpoit,
    );
}

#[test]
fn reference_blended() {
    check(
        "transparency_blended",
        &mixed_scene(Backfaces::On, Xray::Off),
        TransparencyMode::Blended,
    );
}

#[test]
fn reference_backfaces_off() {
    check(
        "transparency_backfaces_off",
        &mixed_scene(Backfaces::Off, Xray::Off),
        TransparencyMode::Dpoit,
    );
}

#[test]
fn reference_backfaces_opaque() {
    check(
        "transparency_backfaces_opaque",
        &mixed_scene(Backfaces::Opaque, Xray::Off),
        TransparencyMode::Dpoit,
    );
}

#[test]
fn reference_xray() {
    check(
        "transparency_xray",
        &mixed_scene(Backfaces::Off, Xray::On),
        TransparencyMode::Wboit,
    );
}

/// An opaque wall facing the camera with a unit sphere of opacity `alpha` just in front.
fn sphere_on_wall(alpha: Option<f32>) -> Scene {
    let wall = RenderObject::new(Primitive::Mesh {
        positions: vec![
            [-6.0, -6.0, 0.0],
            [6.0, -6.0, 0.0],
            [6.0, 6.0, 0.0],
            [-6.0, 6.0, 0.0],
        ],
        normals: None,
        indices: vec![0, 1, 2, 0, 2, 3],
        groups: None,
    })
    .with_style(Style::uniform([0.9, 0.9, 0.9, 1.0]));
    let mut objects = vec![wall];
    if let Some(a) = alpha {
        objects.push(
            spheres(vec![[0.0, 0.0, 1.1]], 1.0, [0.9, 0.3, 0.2, 1.0]).with_style(Style {
                alpha: a,
                ..Style::uniform([0.9, 0.3, 0.2, 1.0])
            }),
        );
    }
    scene(objects, front_camera(10.0, Projection::Orthographic))
}

#[test]
fn transparent_objects_occlude_by_opacity() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_post(PostSettings {
        ssao: Some(ferromol_render::SsaoSettings::default()),
        ..PostSettings::off()
    });
    // Brightness of the wall just outside the sphere's disc.
    let wall_at_rim = |r: &mut Renderer, alpha: Option<f32>| {
        let s = sphere_on_wall(alpha);
        let img = r.render_scene(&s, 120, 120).unwrap();
        let (x, y) = project(&s.camera, 120, 120, [1.25, 0.0, 0.0]);
        let p = img.pixel(x, y);
        p[0] as u32 + p[1] as u32 + p[2] as u32
    };
    let none = wall_at_rim(&mut r, None);
    let faint = wall_at_rim(&mut r, Some(0.2));
    let dense = wall_at_rim(&mut r, Some(0.8));
    let opaque = wall_at_rim(&mut r, Some(1.0));
    eprintln!(
        "wall brightness by the sphere: none {none}, α 0.2 {faint}, α 0.8 {dense}, opaque {opaque}"
    );
    assert!(
        none > faint && faint > dense && dense >= opaque,
        "occlusion grows with opacity: {none} > {faint} > {dense} >= {opaque}"
    );
}

#[test]
fn outlines_include_transparent_layers() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let s = scene(
        vec![RenderObject::new(Primitive::Spheres {
            centers: vec![[0.0; 3]],
            radii: vec![1.0],
            groups: None,
        })
        .with_style(Style {
            alpha: 0.3,
            ..Style::uniform([0.9, 0.9, 0.2, 1.0])
        })],
        front_camera(10.0, Projection::Orthographic),
    );
    let darkest_on_rim = |r: &mut Renderer, outline: bool| {
        r.set_post(PostSettings {
            outline: outline.then(ferromol_render::OutlineSettings::default),
            ..PostSettings::off()
        });
        let img = r.render_scene(&s, 100, 100).unwrap();
        let (cx, _) = project(&s.camera, 100, 100, [0.0; 3]);
        let (ex, _) = project(&s.camera, 100, 100, [1.0, 0.0, 0.0]);
        // Along the row through the centre, around the silhouette.
        (ex.saturating_sub(3)..(ex + 3).min(99))
            .map(|x| {
                let p = img.pixel(x, cx);
                p[0] as u32 + p[1] as u32 + p[2] as u32
            })
            .min()
            .unwrap()
    };
    let plain = darkest_on_rim(&mut r, false);
    let lined = darkest_on_rim(&mut r, true);
    assert!(
        lined < 100 && plain > 300,
        "a black outline at the transparent sphere's edge: {lined} (without outlines {plain})"
    );
}

#[test]
fn every_mode_matches_in_tiles() {
    let Some(ctx) = context() else { return };
    let s = mixed_scene(Backfaces::On, Xray::Off);
    for mode in [
        TransparencyMode::Wboit,
        TransparencyMode::Dpoit,
        TransparencyMode::Blended,
    ] {
        let mut r = Renderer::new(&ctx).unwrap();
        r.set_post(PostSettings::off());
        r.set_transparency(TransparencySettings {
            mode,
            dpoit_iterations: 2,
        });
        let one = r.render_scene(&s, 240, 180).unwrap();
        r.set_tile_size(Some(64));
        let tiled = r.render(240, 180).unwrap();
        let (count, _) = diff_images(&one, &tiled, 2);
        assert!(
            count * 1000 <= (240 * 180),
            "{mode:?}: {count} pixels differ between tiled and one-shot renders"
        );
    }
}
