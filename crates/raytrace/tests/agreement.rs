//! The CPU tracer against the wgpu raster engine on a real protein (1HVR): foreground
//! masks (IoU), colours on the common foreground, and picking (groups and window depth)
//! on a pixel grid. Runs on lavapipe in CI; there a missing adapter fails the test.

use ferromol_compute::repr::{ball_and_stick, spacefill, BallAndStickParams, SpacefillParams};
use ferromol_data::scene::{
    math, Camera, ColorSource, CylinderCaps, Fog, Primitive, Projection, RenderObject, Scene, Style,
};
use ferromol_raytrace::{RenderOptions, Tracer};
use ferromol_render::{RenderContext, Renderer};
use std::path::Path;

const W: u32 = 400;
const H: u32 = 300;
/// Smallest accepted foreground intersection-over-union.
const MIN_IOU: f64 = 0.98;
/// Largest accepted mean absolute channel difference (0–255) on the common foreground.
const MAX_MEAN_DIFF: f64 = 2.0;
/// Largest accepted fraction of common-foreground pixels differing by more than 16.
const MAX_OUTLIERS: f64 = 0.02;
/// Smallest accepted fraction of grid pixels picking the same object and group.
const MIN_PICK_AGREEMENT: f64 = 0.98;
/// Largest accepted window-depth difference where both pick the same group.
const MAX_DEPTH_DIFF: f32 = 1e-3;

fn context() -> Option<RenderContext> {
    RenderContext::for_tests("agreement")
}

fn structure() -> ferromol_data::Structure {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures/1hvr.pdb"
    );
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("missing {path}: {e}"));
    ferromol_io::pdb::read(&bytes, Path::new(path)).expect("1hvr.pdb parses")
}

fn scenes() -> Vec<(&'static str, Scene)> {
    let mut s = structure();
    let mut spacefill_scene = Scene {
        objects: vec![spacefill(&s, &SpacefillParams::default())],
        ..Scene::default()
    };
    spacefill_scene.fit_camera(W as f32 / H as f32);
    s.bonds = ferromol_compute::compute_bonds(&s);
    assert!(s.bonds.len() > 1000, "bonds: {}", s.bonds.len());
    let mut bas = Scene {
        objects: ball_and_stick(&s, &BallAndStickParams::default()),
        background: [0.1, 0.1, 0.15, 1.0],
        ..Scene::default()
    };
    bas.fit_camera(W as f32 / H as f32);
    bas.fog = Some(Fog::for_scene(&bas.camera, &bas.bounds()));
    let mut ortho = spacefill_scene.clone();
    ortho.camera.projection = Projection::Orthographic;
    ortho.camera.orbit(0.7, 0.4);
    ortho.fit_camera(W as f32 / H as f32);
    vec![
        ("spacefill", spacefill_scene),
        ("ball-and-stick", bas),
        ("spacefill-ortho", ortho),
        ("instanced-mesh-and-capsules", instanced()),
        ("points-and-lines", points_and_lines()),
    ]
}

/// Pixel-sized points and lines (a helix and its axis spokes), two instances each.
fn points_and_lines() -> Scene {
    let helix: Vec<[f32; 3]> = (0..120)
        .map(|i| {
            let a = i as f32 * 0.2;
            [a.cos() * 3.0, i as f32 * 0.06 - 3.6, a.sin() * 3.0]
        })
        .collect();
    let mut points = RenderObject::new(Primitive::Points {
        positions: helix.clone(),
        size_px: 6.0,
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerInstance(vec![[0.9, 0.3, 0.1, 1.0], [0.1, 0.6, 0.9, 1.0]]),
        ..Style::default()
    });
    let shift = |x: f32| {
        vec![
            math::translation([-x, 0.0, 0.0]),
            math::translation([x, 0.0, 0.0]),
        ]
    };
    points.instances = shift(3.5);
    let mut lines = RenderObject::new(Primitive::Lines {
        starts: helix.iter().step_by(3).map(|p| [0.0, p[1], 0.0]).collect(),
        ends: helix.iter().step_by(3).copied().collect(),
        width_px: 3.0,
        groups: None,
    })
    .with_style(Style::uniform([0.2, 0.8, 0.3, 1.0]));
    lines.instances = shift(3.5);
    let mut scene = Scene {
        objects: vec![points, lines],
        camera: Camera::look_at([1.0, 4.0, 12.0], [0.0; 3], [0.0, 1.0, 0.0]),
        ..Scene::default()
    };
    scene.fit_camera(W as f32 / H as f32);
    scene
}

/// A smooth UV-sphere mesh and round-capped cylinders, each placed three times by rotated,
/// scaled instance transforms, with per-instance and per-group colours.
fn instanced() -> Scene {
    let (rings, segs) = (16u32, 24u32);
    let mut positions = Vec::new();
    for i in 0..=rings {
        let th = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..segs {
            let ph = 2.0 * std::f32::consts::PI * j as f32 / segs as f32;
            positions.push([th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()]);
        }
    }
    let mut indices = Vec::new();
    for i in 0..rings {
        for j in 0..segs {
            let a = i * segs + j;
            let b = i * segs + (j + 1) % segs;
            indices.extend([a, a + segs, b, b, a + segs, b + segs]);
        }
    }
    let groups = (0..positions.len() as u32).map(|v| v / segs).collect();
    let transforms = |k: f32| {
        (0..3)
            .map(|i| {
                let t = math::translation([i as f32 * 3.0 - 3.0, k, 0.0]);
                let r = math::rotation([1.0, 1.0, 0.3], 0.6 * i as f32);
                math::mul(
                    &t,
                    &math::mul(&r, &math::uniform_scale(0.8 + 0.2 * i as f32)),
                )
            })
            .collect::<Vec<_>>()
    };
    let mut mesh = RenderObject::new(Primitive::Mesh {
        normals: Some(positions.clone()),
        positions,
        indices,
        groups: Some(groups),
    })
    .with_style(Style {
        color: ColorSource::PerGroup(
            (0..=rings)
                .map(|i| [0.2 + 0.04 * i as f32, 0.5, 0.9 - 0.04 * i as f32, 1.0])
                .collect(),
        ),
        ..Style::default()
    });
    mesh.instances = transforms(1.2);
    let mut caps = RenderObject::new(Primitive::Cylinders {
        starts: vec![[-1.0, 0.0, 0.0], [0.0, -0.5, -0.5]],
        ends: vec![[1.0, 0.0, 0.0], [0.0, 0.5, 0.5]],
        radii: vec![0.3, 0.2],
        caps: CylinderCaps::Round,
        groups: None,
    })
    .with_style(Style {
        // Each copy colours its two cylinders its own way (per instance and group).
        color: ColorSource::PerInstanceGroup {
            groups: 2,
            colors: vec![
                [0.9, 0.2, 0.2, 1.0],
                [0.2, 0.2, 0.9, 1.0],
                [0.2, 0.9, 0.2, 1.0],
                [0.9, 0.5, 0.1, 1.0],
                [0.9, 0.9, 0.2, 1.0],
                [0.6, 0.2, 0.9, 1.0],
            ],
        },
        ..Style::default()
    });
    caps.instances = transforms(-1.2);
    let mut scene = Scene {
        objects: vec![mesh, caps],
        camera: Camera::look_at([2.0, 3.0, 9.0], [0.0; 3], [0.0, 1.0, 0.0]),
        background: [0.0, 0.0, 0.0, 1.0],
        ..Scene::default()
    };
    scene.fit_camera(W as f32 / H as f32);
    scene
}

fn is_fg(p: &[u8], bg: [u8; 3]) -> bool {
    p[..3] != bg
}

#[test]
fn raster_and_ray_traced_images_agree() {
    let Some(ctx) = context() else { return };
    let mut gpu = Renderer::new(&ctx).expect("renderer");
    // Both engines' plain shading: screen-space effects (SSAO, FXAA) have no CPU twin here.
    gpu.set_post(ferromol_render::PostSettings::off());
    for (name, scene) in scenes() {
        let raster = gpu.render_scene(&scene, W, H).expect("raster render");
        let tracer = Tracer::new(&scene);
        let traced = tracer.render(W, H, &RenderOptions::default(), None);
        let bg = ferromol_raytrace::render::to_u8;
        let bgc = [
            bg(scene.background[0]),
            bg(scene.background[1]),
            bg(scene.background[2]),
        ];
        let (mut inter, mut union, mut diff_sum, mut outliers) = (0usize, 0usize, 0f64, 0usize);
        for (a, b) in raster.pixels.chunks(4).zip(traced.pixels.chunks(4)) {
            let (fa, fb) = (is_fg(a, bgc), is_fg(b, bgc));
            union += (fa || fb) as usize;
            if fa && fb {
                inter += 1;
                let d: i32 = (0..3)
                    .map(|k| (a[k] as i32 - b[k] as i32).abs())
                    .max()
                    .unwrap();
                diff_sum += (0..3)
                    .map(|k| (a[k] as f64 - b[k] as f64).abs())
                    .sum::<f64>()
                    / 3.0;
                outliers += (d > 16) as usize;
            }
        }
        let iou = inter as f64 / union.max(1) as f64;
        let mean = diff_sum / inter.max(1) as f64;
        let out_frac = outliers as f64 / inter.max(1) as f64;
        // Picking on a grid: same object and group, same window depth.
        let (mut both, mut same, mut depth_max, mut only_one) = (0usize, 0usize, 0f32, 0usize);
        for y in (3..H).step_by(6) {
            for x in (5..W).step_by(6) {
                let a = gpu.pick_at(x, y, W, H).expect("pick");
                let b = tracer.pick(x, y, W, H);
                match (a, b) {
                    (Some(a), Some(b)) => {
                        both += 1;
                        if (a.object, a.group) == (b.object, b.group) {
                            same += 1;
                            depth_max = depth_max.max((a.depth - b.depth).abs());
                        }
                    }
                    (None, None) => {}
                    _ => only_one += 1,
                }
            }
        }
        let agreement = same as f64 / both.max(1) as f64;
        eprintln!(
            "{name}: IoU {iou:.4} ({inter}/{union}), mean |Δ| {mean:.3}/255, >16: {:.3}%, \
             picks {same}/{both} = {:.2}% same, {only_one} hit by one engine only, max Δdepth {depth_max:.2e}",
            out_frac * 100.0,
            agreement * 100.0
        );
        if iou < MIN_IOU || mean > MAX_MEAN_DIFF || out_frac > MAX_OUTLIERS {
            let dir = Path::new(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../target/raytrace-agreement"
            ));
            std::fs::create_dir_all(dir).unwrap();
            ferromol_render::write_png(&dir.join(format!("{name}.raster.png")), &raster, None)
                .unwrap();
            let img = ferromol_render::RgbaImage {
                width: traced.width,
                height: traced.height,
                pixels: traced.pixels.clone(),
            };
            ferromol_render::write_png(&dir.join(format!("{name}.traced.png")), &img, None)
                .unwrap();
        }
        assert!(iou >= MIN_IOU, "{name}: IoU {iou}");
        assert!(
            mean <= MAX_MEAN_DIFF,
            "{name}: mean colour difference {mean}"
        );
        assert!(out_frac <= MAX_OUTLIERS, "{name}: outliers {out_frac}");
        assert!(both > 200, "{name}: only {both} grid pixels hit");
        assert!(
            agreement >= MIN_PICK_AGREEMENT,
            "{name}: pick agreement {agreement}"
        );
        assert!(
            depth_max <= MAX_DEPTH_DIFF,
            "{name}: depth difference {depth_max}"
        );
    }
}

#[test]
fn both_engines_colour_per_instance_and_group() {
    // Two spheres (groups 0 and 1), drawn twice; each copy colours them its own way.
    let mut o = RenderObject::new(Primitive::Spheres {
        centers: vec![[-2.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        radii: vec![0.8],
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerInstanceGroup {
            groups: 2,
            colors: vec![
                [0.9, 0.1, 0.1, 1.0],
                [0.1, 0.9, 0.1, 1.0],
                [0.1, 0.1, 0.9, 1.0],
                [0.9, 0.1, 0.1, 1.0],
            ],
        },
        ..Style::default()
    });
    o.instances = vec![
        math::translation([0.0, 2.0, 0.0]),
        math::translation([0.0, -2.0, 0.0]),
    ];
    let mut scene = Scene {
        objects: vec![o],
        ..Scene::default()
    };
    scene.fit_camera(1.0);
    let (w, h) = (64, 64);
    let tracer = Tracer::new(&scene);
    let mut images = vec![(
        "ray traced",
        tracer.render(w, h, &RenderOptions::default(), None).pixels,
    )];
    if let Some(ctx) = context() {
        let mut gpu = Renderer::new(&ctx).expect("renderer");
        gpu.set_post(ferromol_render::PostSettings::off());
        images.push((
            "raster",
            gpu.render_scene(&scene, w, h).expect("render").pixels,
        ));
    }
    // (instance, group) → red, green / blue, red: each pixel's strongest channel.
    let want = [[0usize, 1], [2, 0]];
    for (engine, pixels) in images {
        let mut seen = [[0usize; 2]; 2];
        for y in 0..h {
            for x in 0..w {
                let Some(p) = tracer.pick(x, y, w, h) else {
                    continue;
                };
                let px = &pixels[4 * (y * w + x) as usize..][..3];
                let strongest = (0..3).max_by_key(|&k| px[k]).unwrap();
                let (i, g) = (p.instance as usize, p.group as usize);
                seen[i][g] += (strongest == want[i][g]) as usize;
            }
        }
        // Every copy's every sphere shows its colour (edge pixels may blend).
        assert!(seen.iter().flatten().all(|&n| n > 20), "{engine}: {seen:?}");
    }
}
