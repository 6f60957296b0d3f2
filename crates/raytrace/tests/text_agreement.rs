//! Text labels: the CPU tracer against the wgpu raster engine (lavapipe in CI, where a
//! missing adapter fails the test): foreground and ink masks (IoU), colours on the common
//! foreground and picking on a grid, for world- and pixel-sized labels, with and without
//! boxes, in perspective and orthographic views, two instances.

use ferromol_data::scene::{
    math, Camera, ColorSource, Label, Primitive, Projection, RenderObject, Scene, Style, TextSize,
};
use ferromol_raytrace::{RenderOptions, Tracer};
use ferromol_render::{RenderContext, Renderer};
use std::path::Path;

const W: u32 = 320;
const H: u32 = 240;

fn context() -> Option<RenderContext> {
    RenderContext::for_tests("text agreement")
}

fn labels_scene(projection: Projection) -> Scene {
    let centers = vec![[-3.0, 1.5, 0.0], [3.0, 1.5, 0.0], [0.0, -1.5, 0.0]];
    let mut balls = RenderObject::new(Primitive::Spheres {
        centers: centers.clone(),
        radii: vec![1.2],
        groups: None,
    })
    .with_style(Style::uniform([0.3, 0.5, 0.9, 1.0]));
    balls.instances = vec![math::IDENTITY, math::translation([0.0, 0.0, -6.0])];
    let label = |i: usize, t: &str| Label {
        position: centers[i],
        text: t.to_string(),
    };
    let mut world = RenderObject::new(Primitive::Text {
        labels: vec![label(0, "ALA 12"), label(1, "Cα N")],
        size: TextSize::World(1.0),
        offset: [0.0, 0.0, 1.5],
        background: None,
        padding: 0.0,
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(vec![[0.9, 0.1, 0.1, 1.0], [0.1, 0.6, 0.1, 1.0]]),
        ..Style::default()
    });
    world.instances = balls.instances.clone();
    let boxed = RenderObject::new(Primitive::Text {
        labels: vec![label(2, "chain B")],
        size: TextSize::Pixels(28.0),
        offset: [0.0, 0.3, 1.5],
        background: Some([1.0, 0.95, 0.6, 1.0]),
        padding: 0.2,
        groups: Some(vec![7]),
    })
    .with_style(Style::uniform([0.05, 0.05, 0.05, 1.0]));
    Scene {
        objects: vec![balls, world, boxed],
        camera: Camera {
            position: [2.0, 1.0, 14.0],
            target: [0.0, 0.0, -2.0],
            near: 1.0,
            far: 40.0,
            projection,
            ..Camera::default()
        },
        ..Scene::default()
    }
}

/// Dark or saturated red/green pixels: label ink rather than spheres, boxes or background.
fn is_ink(p: &[u8]) -> bool {
    let (r, g, b) = (p[0] as i32, p[1] as i32, p[2] as i32);
    (r < 60 && g < 60 && b < 60) || (r > 150 && g < 90 && b < 90) || (g > 100 && r < 60 && b < 60)
}

#[test]
fn raster_and_ray_traced_labels_agree() {
    let Some(ctx) = context() else { return };
    let mut gpu = Renderer::new(&ctx).expect("renderer");
    gpu.set_post(ferromol_render::PostSettings::off());
    for (name, projection) in [
        ("labels-perspective", Projection::Perspective),
        ("labels-orthographic", Projection::Orthographic),
    ] {
        let scene = labels_scene(projection);
        let raster = gpu.render_scene(&scene, W, H).expect("raster render");
        let tracer = Tracer::new(&scene);
        let traced = tracer.render(W, H, &RenderOptions::default(), None);
        let (mut fg_i, mut fg_u, mut ink_i, mut ink_u) = (0usize, 0usize, 0usize, 0usize);
        let (mut diff_sum, mut outliers) = (0f64, 0usize);
        for (a, b) in raster.pixels.chunks(4).zip(traced.pixels.chunks(4)) {
            let (fa, fb) = (a[..3] != [255; 3], b[..3] != [255; 3]);
            fg_u += (fa || fb) as usize;
            if fa && fb {
                fg_i += 1;
                let d = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap();
                diff_sum += (0..3).map(|k| a[k].abs_diff(b[k]) as f64).sum::<f64>() / 3.0;
                outliers += (d > 32) as usize;
            }
            let (ia, ib) = (is_ink(a), is_ink(b));
            ink_u += (ia || ib) as usize;
            ink_i += (ia && ib) as usize;
        }
        let fg_iou = fg_i as f64 / fg_u.max(1) as f64;
        let ink_iou = ink_i as f64 / ink_u.max(1) as f64;
        let mean = diff_sum / fg_i.max(1) as f64;
        let out_frac = outliers as f64 / fg_i.max(1) as f64;
        let (mut both, mut same) = (0usize, 0usize);
        for y in (2..H).step_by(4) {
            for x in (3..W).step_by(4) {
                let a = gpu.pick_at(x, y, W, H).expect("pick");
                let b = tracer.pick(x, y, W, H);
                if let (Some(a), Some(b)) = (a, b) {
                    both += 1;
                    same += ((a.object, a.instance, a.group) == (b.object, b.instance, b.group))
                        as usize;
                }
            }
        }
        let picks = same as f64 / both.max(1) as f64;
        eprintln!(
            "{name}: foreground IoU {fg_iou:.4}, ink IoU {ink_iou:.4} ({ink_i}/{ink_u}), \
             mean |Δ| {mean:.2}, >32: {:.2}%, picks {same}/{both}",
            out_frac * 100.0
        );
        let ok = fg_iou > 0.98 && ink_iou > 0.9 && mean < 3.0 && out_frac < 0.03 && picks > 0.98;
        if !ok || std::env::var_os("FERROMOL_DUMP_AGREEMENT").is_some() {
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
        assert!(ink_u > 500, "{name}: only {ink_u} ink pixels");
        assert!(
            ok,
            "{name}: images or picks disagree (see target/raytrace-agreement)"
        );
    }
}
