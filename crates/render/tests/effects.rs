//! The effects added to the chain on lavapipe: SMAA, screen-space shadows, depth of field,
//! bloom and backdrops, each with a behaviour test and a reference image.

mod common;

use common::*;
use ferromol_data::scene::*;
use ferromol_render::{
    Antialias, BloomSettings, BloomSource, DofSettings, FocusShape, PostSettings, Renderer,
    RgbaImage, ShadowSettings,
};
use std::sync::Arc;

fn luma(p: [u8; 4]) -> f64 {
    0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64
}

fn mean_luma(img: &RgbaImage, (x, y): (u32, u32), half: u32) -> f64 {
    let mut sum = 0.0;
    let mut n = 0.0;
    for j in y.saturating_sub(half)..=(y + half).min(img.height - 1) {
        for i in x.saturating_sub(half)..=(x + half).min(img.width - 1) {
            sum += luma(img.pixel(i, j));
            n += 1.0;
        }
    }
    sum / n
}

fn render_with(r: &mut Renderer, s: &Scene, post: PostSettings, w: u32, h: u32) -> RgbaImage {
    r.set_post(post);
    r.render_scene(s, w, h).unwrap()
}

fn only(f: impl FnOnce(&mut PostSettings)) -> PostSettings {
    let mut p = PostSettings::off();
    f(&mut p);
    p
}

/// Pixels with a luminance strictly between black and white.
fn intermediate(img: &RgbaImage) -> usize {
    img.pixels
        .chunks(4)
        .filter(|p| {
            let l = luma([p[0], p[1], p[2], 255]);
            l > 15.0 && l < 240.0
        })
        .count()
}

fn mean(img: &RgbaImage) -> f64 {
    img.pixels
        .chunks(4)
        .map(|p| luma([p[0], p[1], p[2], 255]))
        .sum::<f64>()
        / (img.width * img.height) as f64
}

/// An unlit black disc on white: without antialiasing every pixel is one or the other.
fn disc_scene() -> Scene {
    let cam = front_camera(10.0, Projection::Perspective);
    let mut disc = spheres(vec![[0.0; 3]], 1.5, [0.0, 0.0, 0.0, 1.0]);
    disc.style.emissive = 1.0;
    scene(vec![disc], cam)
}

#[test]
fn smaa_smooths_edges_and_keeps_area() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let s = disc_scene();
    let (w, h) = (160, 160);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let smaa = render_with(&mut r, &s, only(|p| p.antialias = Antialias::Smaa), w, h);
    let left = (0..w)
        .find(|&x| !is_background(off.pixel(x, h / 2)))
        .unwrap();
    let perimeter = 2.0 * std::f64::consts::PI * (w / 2 - left) as f64;
    let n = intermediate(&smaa);
    assert!(intermediate(&off) < 10);
    assert!(
        n as f64 > 0.3 * perimeter,
        "SMAA: {n} intermediate pixels along a {perimeter:.0} px edge"
    );
    // Blending moves coverage across the edge, it does not add or remove ink: within 1 %.
    assert!(
        (mean(&off) - mean(&smaa)).abs() < 0.01 * mean(&off),
        "mean {:.2} vs {:.2}",
        mean(&smaa),
        mean(&off)
    );
    // Flat regions are untouched.
    assert_eq!(smaa.pixel(w / 2, h / 2), off.pixel(w / 2, h / 2));
    assert_eq!(smaa.pixel(2, 2), off.pixel(2, 2));
}

/// A ball hovering in front of a wall facing the camera; Mol*'s light comes from the upper
/// left front, so the ball's shadow falls on the wall to its lower right.
fn ball_and_wall() -> (Scene, Camera) {
    let cam = front_camera(20.0, Projection::Perspective);
    let wall = RenderObject::new(Primitive::Mesh {
        positions: vec![
            [-8.0, -8.0, 0.0],
            [8.0, -8.0, 0.0],
            [8.0, 8.0, 0.0],
            [-8.0, 8.0, 0.0],
        ],
        normals: Some(vec![[0.0, 0.0, 1.0]; 4]),
        indices: vec![0, 1, 2, 0, 2, 3],
        groups: None,
    })
    .with_style(Style::uniform([0.8, 0.8, 0.8, 1.0]));
    let ball = spheres(vec![[0.0, 0.0, 3.0]], 1.0, [0.9, 0.4, 0.2, 1.0]);
    (scene(vec![wall, ball], cam.clone()), cam)
}

#[test]
fn screen_space_shadows_fall_away_from_the_light() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let (s, cam) = ball_and_wall();
    let (w, h) = (200, 200);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let on = render_with(
        &mut r,
        &s,
        only(|p| {
            p.shadows = Some(ShadowSettings {
                distance: 8.0,
                ..ShadowSettings::default()
            })
        }),
        w,
        h,
    );
    ferromol_render::write_png(&output_dir().join("shadows.png"), &on, None).unwrap();
    // The light travels along `direction`; the shadow of the ball centre lands where that
    // ray from the centre meets the wall (z = 0). Light directions are in view space, and
    // this camera's view space is world space shifted along z.
    let d = s.lights.directional[0].direction;
    let t = 3.0 / -d[2];
    let spot = project(&cam, w, h, [d[0] * t, d[1] * t, 0.0]);
    let (s_off, s_on) = (mean_luma(&off, spot, 2), mean_luma(&on, spot, 2));
    assert!(
        s_on < 0.75 * s_off,
        "shadow spot {spot:?}: {s_on:.1} with shadows vs {s_off:.1} without"
    );
    // The wall on the light's side of the ball stays lit.
    let lit = project(&cam, w, h, [-d[0] * t, -d[1] * t, 0.0]);
    let (l_off, l_on) = (mean_luma(&off, lit, 2), mean_luma(&on, lit, 2));
    assert!(
        (l_off - l_on).abs() < 0.02 * l_off,
        "lit side {l_on:.1} vs {l_off:.1}"
    );
}

#[test]
fn depth_of_field_blurs_away_from_the_focus() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let cam = front_camera(20.0, Projection::Perspective);
    // Two unlit black discs: one on the focus plane (the camera target), one far behind.
    let mut near = spheres(vec![[-2.0, 0.0, 0.0]], 1.2, [0.0, 0.0, 0.0, 1.0]);
    let mut far = spheres(vec![[6.0, 0.0, -15.0]], 2.4, [0.0, 0.0, 0.0, 1.0]);
    near.style.emissive = 1.0;
    far.style.emissive = 1.0;
    let mut cam2 = cam.clone();
    cam2.far = 60.0;
    let s = scene(vec![near, far], cam2);
    let (w, h) = (240, 160);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let dof = DofSettings {
        in_focus: 2.0,
        spread: 5.0,
        blur_px: 6.0,
        ..DofSettings::default()
    };
    let on = render_with(&mut r, &s, only(|p| p.dof = Some(dof.clone())), w, h);
    // Grey pixels (a blurred edge) around each disc.
    let grey = |img: &RgbaImage, x0: u32, x1: u32| {
        (0..h)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let l = luma(img.pixel(x, y));
                l > 20.0 && l < 235.0
            })
            .count()
    };
    let split = project(&s.camera, w, h, [1.0, 0.0, 0.0]).0;
    let (near_off, near_on) = (grey(&off, 0, split), grey(&on, 0, split));
    let (far_off, far_on) = (grey(&off, split, w), grey(&on, split, w));
    assert!(
        near_on <= near_off + 4,
        "the focused disc blurred: {near_on} grey pixels vs {near_off}"
    );
    assert!(
        far_on > far_off + 100,
        "the far disc stayed sharp: {far_on} grey pixels vs {far_off}"
    );
    // Sphere focus on the same distance keeps the near disc sharp too.
    let sphere = DofSettings {
        shape: FocusShape::Sphere,
        ..dof
    };
    let on2 = render_with(&mut r, &s, only(|p| p.dof = Some(sphere.clone())), w, h);
    assert!(grey(&on2, 0, split) <= near_off + 4);
    assert!(grey(&on2, split, w) > far_off + 100);
}

#[test]
fn bloom_glows_around_emissive_objects_only() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let cam = front_camera(10.0, Projection::Perspective);
    let mut lamp = spheres(vec![[-1.5, 0.0, 0.0]], 0.8, [1.0, 0.8, 0.2, 1.0]);
    lamp.style.emissive = 1.0;
    let plain = spheres(vec![[1.5, 0.0, 0.0]], 0.8, [1.0, 0.8, 0.2, 1.0]);
    let mut s = scene(vec![lamp, plain], cam.clone());
    s.background = [0.0, 0.0, 0.0, 1.0];
    let (w, h) = (240, 160);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let on = render_with(
        &mut r,
        &s,
        only(|p| p.bloom = Some(BloomSettings::default())),
        w,
        h,
    );
    ferromol_render::write_png(&output_dir().join("bloom.png"), &on, None).unwrap();
    // Just outside each sphere's rim, on the black background.
    let beside_lamp = project(&cam, w, h, [-1.5, 1.05, 0.0]);
    let beside_plain = project(&cam, w, h, [2.35, 0.0, 0.0]);
    let glow = mean_luma(&on, beside_lamp, 1) - mean_luma(&off, beside_lamp, 1);
    let none = mean_luma(&on, beside_plain, 1) - mean_luma(&off, beside_plain, 1);
    assert!(glow > 8.0, "no glow beside the emissive sphere: +{glow:.1}");
    // Beside the plain sphere, only the lamp's far tail of glow arrives.
    assert!(
        none < 0.25 * glow,
        "the plain sphere glows: +{none:.1} (lamp +{glow:.1})"
    );
    // Luminance bloom: everything brighter than the threshold glows.
    let lum = BloomSettings {
        source: BloomSource::Luminance,
        threshold: 0.3,
        ..BloomSettings::default()
    };
    let on2 = render_with(&mut r, &s, only(|p| p.bloom = Some(lum.clone())), w, h);
    let none2 = mean_luma(&on2, beside_plain, 1) - mean_luma(&off, beside_plain, 1);
    assert!(
        none2 > 8.0,
        "no luminance glow beside the lit sphere: +{none2:.1}"
    );
}

fn reference(name: &str, post: PostSettings) {
    reference_on(name, showcase_scene(), post);
}

fn reference_on(name: &str, s: Scene, post: PostSettings) {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let img = render_with(&mut r, &s, post, 320, 240);
    check_reference(name, &img, 8, 0.005);
}

#[test]
fn reference_smaa() {
    reference("post_smaa", only(|p| p.antialias = Antialias::Smaa));
}

#[test]
fn reference_shadows() {
    reference(
        "post_shadows",
        only(|p| p.shadows = Some(ShadowSettings::default())),
    );
}

#[test]
fn reference_dof() {
    reference(
        "post_dof",
        only(|p| {
            p.dof = Some(DofSettings {
                in_focus: 1.0,
                spread: 3.0,
                ..DofSettings::default()
            })
        }),
    );
}

#[test]
fn reference_bloom() {
    // On black, so only the lit highlights pass the threshold.
    let mut s = showcase_scene();
    s.background = [0.0, 0.0, 0.0, 1.0];
    reference_on(
        "post_bloom",
        s,
        only(|p| {
            p.bloom = Some(BloomSettings {
                source: BloomSource::Luminance,
                threshold: 0.6,
                radius: 0.5,
                ..BloomSettings::default()
            })
        }),
    );
}

#[test]
fn reference_defaults() {
    reference("post_defaults", PostSettings::default());
}

/// A 4 × 4 image of distinct colours, for image and skybox backdrops.
fn test_image(seed: u8) -> BackgroundImage {
    let pixels = (0..16u8)
        .flat_map(|i| {
            [
                i * 16,
                255 - i * 16,
                seed.wrapping_mul(40).wrapping_add(i * 5),
                255,
            ]
        })
        .collect();
    BackgroundImage {
        width: 4,
        height: 4,
        pixels,
    }
}

/// Every backdrop kind, named.
pub fn backdrops() -> Vec<(&'static str, Background)> {
    let faces: [BackgroundImage; 6] = std::array::from_fn(|i| test_image(i as u8));
    vec![
        (
            "vertical",
            Background::Gradient {
                from: [0.1, 0.2, 0.6, 1.0],
                to: [0.9, 0.9, 1.0, 1.0],
                direction: GradientDirection::Vertical,
            },
        ),
        (
            "horizontal",
            Background::Gradient {
                from: [0.9, 0.3, 0.1, 1.0],
                to: [0.1, 0.6, 0.2, 1.0],
                direction: GradientDirection::Horizontal,
            },
        ),
        (
            "radial",
            Background::Radial {
                center: [1.0, 1.0, 1.0, 1.0],
                edge: [0.2, 0.2, 0.3, 1.0],
            },
        ),
        ("image", Background::Image(Arc::new(test_image(3)))),
        ("cube", Background::Skybox(Skybox::Cube(Arc::new(faces)))),
        (
            "equirect",
            Background::Skybox(Skybox::Equirect(Arc::new(test_image(7)))),
        ),
    ]
}

/// The raster backdrop equals `Background::color_at` (what the CPU engine evaluates) at
/// every background pixel, within 2 levels, in one shot and in tiles.
#[test]
fn backdrops_match_the_shared_formula() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let (w, h) = (96, 64);
    let mut cam = Camera::look_at([3.0, 2.0, 8.0], [0.0; 3], [0.0, 1.0, 0.0]);
    cam.near = 1.0;
    cam.far = 30.0;
    let ball = spheres(vec![[0.0; 3]], 1.0, [0.8, 0.8, 0.8, 1.0]);
    for (name, b) in backdrops() {
        let mut s = scene(vec![ball.clone()], cam.clone());
        s.backdrop = Some(b.clone());
        r.set_tile_size(None);
        let img = render_with(&mut r, &s, PostSettings::off(), w, h);
        r.set_tile_size(Some(40));
        let tiled = r.render(w, h).unwrap();
        let vp = math::mul(
            &cam.projection_matrix(w as f32 / h as f32),
            &cam.view_matrix(),
        );
        let inv = math::invert(&vp).unwrap();
        let mut worst = 0u8;
        let mut n = 0;
        for y in 0..h {
            for x in 0..w {
                let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                let ndc = [px / w as f32 * 2.0 - 1.0, 1.0 - py / h as f32 * 2.0];
                let p0 = math::transform_vec4(&inv, [ndc[0], ndc[1], 0.0, 1.0]);
                let p1 = math::transform_vec4(&inv, [ndc[0], ndc[1], 1.0, 1.0]);
                let a = [p0[0] / p0[3], p0[1] / p0[3], p0[2] / p0[3]];
                let bpt = [p1[0] / p1[3], p1[1] / p1[3], p1[2] / p1[3]];
                let dir = math::normalize(math::sub(bpt, a));
                let want = b.color_at(px, py, w as f32, h as f32, dir);
                let want: [u8; 4] = want.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
                if ray_hits_ball(a, dir) {
                    continue;
                }
                for im in [&img, &tiled] {
                    let got = im.pixel(x, y);
                    let d = got
                        .iter()
                        .zip(want)
                        .map(|(g, w)| g.abs_diff(w))
                        .max()
                        .unwrap();
                    worst = worst.max(d);
                    n += 1;
                }
            }
        }
        assert!(n > 1000, "{name}: {n} background pixels");
        assert!(
            worst <= 3,
            "{name}: backdrop differs by {worst} levels from color_at"
        );
    }
}

/// Whether the ray from `o` along unit `d` passes within 1.05 of the origin (the ball).
fn ray_hits_ball(o: [f32; 3], d: [f32; 3]) -> bool {
    let t = -math::dot(o, d);
    let c = math::add(o, math::scale(d, t));
    math::length(c) < 1.05
}

#[test]
fn reference_backdrops() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    for (name, b) in backdrops() {
        let mut s = showcase_scene();
        s.backdrop = Some(b);
        let img = render_with(&mut r, &s, PostSettings::off(), 160, 120);
        check_reference(&format!("background_{name}"), &img, 8, 0.005);
    }
}

/// Multi-pass effects (bloom's chain) are timed as one entry, the first pass to the last.
#[test]
fn gpu_timing_covers_multi_pass_effects() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    if !r.set_gpu_timing(true) {
        eprintln!("adapter has no timestamp queries; timing not checked");
        return;
    }
    r.set_post(PostSettings {
        bloom: Some(BloomSettings::default()),
        dof: Some(DofSettings::default()),
        shadows: Some(ShadowSettings::default()),
        ..PostSettings::default()
    });
    r.render_scene(&showcase_scene(), 96, 64).unwrap();
    let t = r.post_gpu_times().expect("timing on");
    let names = ferromol_render::post::TIMED_PASSES;
    let ms = |n: &str| t[names.iter().position(|p| *p == n).expect("a pass")];
    for p in [
        "bloom",
        "dof",
        "composite",
        "smaa_edges",
        "smaa_weights",
        "smaa_blend",
    ] {
        assert!(ms(p) > 0.0, "{p}: {t:?}");
    }
    assert_eq!(ms("fxaa"), 0.0);
}

/// Tiles carry a guard band wide enough for the new effects too: shadows, depth of field,
/// bloom and SMAA match the one-shot render, backdrop included. (The image is large enough
/// that the guarded tiles really split it: 640 × 480 in tiles of at most 512.)
#[test]
fn new_effects_match_in_tiles() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let mut s = showcase_scene();
    s.background = [0.0, 0.0, 0.0, 1.0];
    s.backdrop = Some(backdrops().remove(2).1);
    let chains = [
        PostSettings {
            shadows: Some(ShadowSettings::default()),
            dof: Some(DofSettings {
                in_focus: 1.0,
                spread: 3.0,
                ..DofSettings::default()
            }),
            antialias: Antialias::Smaa,
            ..PostSettings::off()
        },
        PostSettings {
            bloom: Some(BloomSettings {
                source: BloomSource::Luminance,
                threshold: 0.6,
                ..BloomSettings::default()
            }),
            antialias: Antialias::Smaa,
            ..PostSettings::off()
        },
    ];
    let (w, h) = (640, 480);
    for (i, post) in chains.into_iter().enumerate() {
        assert!(2 * post.guard_px() + 32 < 512, "guard {}", post.guard_px());
        r.set_post(post);
        r.set_tile_size(None);
        let whole = r.render_scene(&s, w, h).unwrap();
        r.set_tile_size(Some(512));
        let tiled = r.render(w, h).unwrap();
        // As in the SSAO tile test: allow 0.5 % of pixels off by more than 2 levels
        // (off-centre tile projections round a few depths differently).
        let (count, diff) = diff_images(&whole, &tiled, 2);
        eprintln!("chain {i}: {count} pixels differ by more than 2 levels");
        if count > (w * h / 200) as usize {
            let out = output_dir().join(format!("effects_tiles_{i}.diff.png"));
            ferromol_render::write_png(&out, &diff, None).unwrap();
            panic!("chain {i}: {count} pixels differ between tiled and one-shot renders");
        }
    }
}

/// Emissive bloom scales each object's glow by its `Style::emissive`.
#[test]
fn bloom_follows_emissive_strength() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let cam = front_camera(10.0, Projection::Perspective);
    let (w, h) = (160, 120);
    let glow_at = |r: &mut Renderer, e: f32| {
        let mut lamp = spheres(vec![[0.0; 3]], 0.8, [1.0, 0.9, 0.3, 1.0]);
        lamp.style.emissive = e;
        let mut s = scene(vec![lamp], cam.clone());
        s.background = [0.0, 0.0, 0.0, 1.0];
        let off = render_with(r, &s, PostSettings::off(), w, h);
        let on = render_with(
            r,
            &s,
            only(|p| p.bloom = Some(BloomSettings::default())),
            w,
            h,
        );
        let beside = project(&cam, w, h, [0.0, 1.05, 0.0]);
        mean_luma(&on, beside, 1) - mean_luma(&off, beside, 1)
    };
    let (full, half) = (glow_at(&mut r, 1.0), glow_at(&mut r, 0.5));
    let k = half / full;
    assert!(
        full > 8.0 && (0.3..0.7).contains(&k),
        "glow {full:.1} at 1, {half:.1} at 0.5"
    );
}
