//! Post-processing effects on lavapipe: occlusion, outlines, FXAA, temporal samples and
//! their behaviour in tiles, plus a reference image per effect.

mod common;

use common::*;
use ferromol_data::scene::*;
use ferromol_render::{
    Antialias, OutlineSettings, PostSettings, Renderer, RgbaImage, SsaoSettings,
};

fn luma(p: [u8; 4]) -> f64 {
    0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64
}

/// Mean luminance of the pixels within `half` pixels of `(x, y)`.
fn mean_luma(img: &RgbaImage, (x, y): (u32, u32), half: u32) -> f64 {
    let mut sum = 0.0;
    let mut n = 0.0;
    for j in y - half..=y + half {
        for i in x - half..=x + half {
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

/// Two touching unit spheres (contact at the origin) seen from the front.
fn touching_spheres() -> (Scene, Camera) {
    let cam = front_camera(10.0, Projection::Perspective);
    let s = scene(
        vec![spheres(
            vec![[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
            1.0,
            [0.8, 0.8, 0.8, 1.0],
        )],
        cam.clone(),
    );
    (s, cam)
}

fn ssao_only() -> PostSettings {
    PostSettings {
        ssao: Some(SsaoSettings::default()),
        ..PostSettings::off()
    }
}

#[test]
fn ssao_darkens_the_crevice_not_the_exposed_front() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let (s, cam) = touching_spheres();
    let (w, h) = (240, 160);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let on = render_with(&mut r, &s, ssao_only(), w, h);
    ferromol_render::write_png(&output_dir().join("ssao_crevice.png"), &on, None).unwrap();
    // The groove: sphere surface points beside the contact point, facing the other sphere.
    // (A groove 0.2 Å from the contact of unit spheres is 10-15 % darker, within 0.1 Å 30 %.)
    for x in [-0.2f32, 0.2] {
        let z = (1.0 - (1.0 - x.abs()).powi(2)).sqrt();
        let crevice = project(&cam, w, h, [x, 0.0, z]);
        let (c_off, c_on) = (mean_luma(&off, crevice, 1), mean_luma(&on, crevice, 1));
        assert!(
            c_on < 0.9 * c_off,
            "crevice luminance {c_on:.1} with SSAO vs {c_off:.1} without: expected ≥ 10 % darker"
        );
    }
    // The front of each sphere faces open space.
    for x in [-1.0, 1.0] {
        let front = project(&cam, w, h, [x, 0.0, 1.0]);
        let (f_off, f_on) = (mean_luma(&off, front, 2), mean_luma(&on, front, 2));
        assert!(
            (f_off - f_on).abs() <= 0.05 * f_off,
            "exposed front changed from {f_off:.1} to {f_on:.1} (allowed 5 %)"
        );
    }
    // The background is untouched.
    assert_eq!(on.pixel(2, 2), off.pixel(2, 2));
    assert!(is_background(on.pixel(2, 2)));
}

#[test]
fn multi_scale_ssao_occludes_at_least_as_much() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let (s, cam) = touching_spheres();
    let (w, h) = (240, 160);
    let single = render_with(&mut r, &s, ssao_only(), w, h);
    let multi = render_with(
        &mut r,
        &s,
        PostSettings {
            ssao: Some(SsaoSettings::multi_scale()),
            ..PostSettings::off()
        },
        w,
        h,
    );
    let crevice = project(&cam, w, h, [0.2, 0.0, 0.6]);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let (m, o) = (mean_luma(&multi, crevice, 1), mean_luma(&off, crevice, 1));
    assert!(
        m < 0.9 * o,
        "multi-scale crevice {m:.1} vs {o:.1} without SSAO"
    );
    // The maximum over radii: never much lighter than the single 4 Å radius.
    let sg = mean_luma(&single, crevice, 1);
    assert!(
        m <= sg + 8.0,
        "multi-scale {m:.1} lighter than single radius {sg:.1}"
    );
}

#[test]
fn outlines_darken_the_silhouette() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let cam = front_camera(10.0, Projection::Perspective);
    let s = scene(
        vec![spheres(vec![[0.0; 3]], 1.5, [0.9, 0.6, 0.2, 1.0])],
        cam,
    );
    let (w, h) = (160, 160);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let on = render_with(
        &mut r,
        &s,
        PostSettings {
            outline: Some(OutlineSettings::default()),
            ..PostSettings::off()
        },
        w,
        h,
    );
    // Along the middle row, the first sphere pixel from each side is black in the outlined image.
    let y = h / 2;
    let left = (0..w).find(|&x| !is_background(off.pixel(x, y))).unwrap();
    let right = (0..w)
        .rev()
        .find(|&x| !is_background(off.pixel(x, y)))
        .unwrap();
    for x in [left, right] {
        assert!(
            luma(on.pixel(x, y)) < 30.0,
            "silhouette pixel {x} is {:?}",
            on.pixel(x, y)
        );
    }
    // The rim is outlined all round: dark pixels at least the silhouette's circumference.
    let dark = on
        .pixels
        .chunks(4)
        .filter(|p| luma([p[0], p[1], p[2], 255]) < 30.0)
        .count();
    let radius_px = (right - left) as f64 / 2.0;
    assert!(
        dark as f64 > 0.9 * 2.0 * std::f64::consts::PI * radius_px,
        "{dark} dark pixels for a {radius_px:.0} px radius"
    );
    // The interior and the background far from the edge are untouched.
    assert_eq!(on.pixel(w / 2, h / 2), off.pixel(w / 2, h / 2));
    assert_eq!(on.pixel(3, 3), off.pixel(3, 3));
}

/// Pixels with a luminance strictly between the flat disc's and the background's.
fn intermediate(img: &RgbaImage) -> usize {
    img.pixels
        .chunks(4)
        .filter(|p| {
            let l = luma([p[0], p[1], p[2], 255]);
            l > 15.0 && l < 240.0
        })
        .count()
}

#[test]
fn fxaa_and_temporal_samples_smooth_edges() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let cam = front_camera(10.0, Projection::Perspective);
    // An unlit black disc on white: without antialiasing every pixel is one or the other.
    let mut disc = spheres(vec![[0.0; 3]], 1.5, [0.0, 0.0, 0.0, 1.0]);
    disc.style.emissive = 1.0;
    let s = scene(vec![disc], cam);
    let (w, h) = (160, 160);
    let off = render_with(&mut r, &s, PostSettings::off(), w, h);
    let fxaa = render_with(
        &mut r,
        &s,
        PostSettings {
            antialias: Antialias::Fxaa,
            ..PostSettings::off()
        },
        w,
        h,
    );
    let temporal = render_with(
        &mut r,
        &s,
        PostSettings {
            samples: 8,
            ..PostSettings::off()
        },
        w,
        h,
    );
    let (n_off, n_fxaa, n_t) = (
        intermediate(&off),
        intermediate(&fxaa),
        intermediate(&temporal),
    );
    let left = (0..w)
        .find(|&x| !is_background(off.pixel(x, h / 2)))
        .unwrap();
    let perimeter = 2.0 * std::f64::consts::PI * (w / 2 - left) as f64;
    assert!(
        n_off < 10,
        "{n_off} intermediate pixels without antialiasing"
    );
    assert!(
        n_fxaa as f64 > 0.3 * perimeter,
        "FXAA: {n_fxaa} intermediate pixels along a {perimeter:.0} px edge"
    );
    assert!(
        n_t as f64 > 0.8 * perimeter,
        "8 samples: {n_t} intermediate pixels along a {perimeter:.0} px edge"
    );
    // Averaging keeps the disc's area: mean luminance within 1 % of the aliased image's.
    let mean = |i: &RgbaImage| {
        i.pixels
            .chunks(4)
            .map(|p| luma([p[0], p[1], p[2], 255]))
            .sum::<f64>()
            / (w * h) as f64
    };
    assert!((mean(&off) - mean(&temporal)).abs() < 0.01 * mean(&off));
}

#[test]
fn halton_jitter_is_centred_and_distinct() {
    let p = PostSettings {
        samples: 8,
        ..PostSettings::off()
    };
    let js: Vec<[f32; 2]> = (0..8).map(|i| p.jitter(i)).collect();
    for (i, a) in js.iter().enumerate() {
        assert!(a[0].abs() < 0.5 && a[1].abs() < 0.5);
        for b in &js[..i] {
            assert_ne!(a, b);
        }
    }
    assert_eq!(PostSettings::off().jitter(3), [0.0, 0.0]);
    assert!((ferromol_render::post::halton(3, 2) - 0.75).abs() < 1e-6);
}

/// Tiles are drawn with a guard band: every effect matches the one-shot render.
#[test]
fn every_effect_matches_in_tiles() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let s = showcase_scene();
    r.set_post(PostSettings {
        ssao: Some(SsaoSettings::default()),
        outline: Some(OutlineSettings::default()),
        antialias: Antialias::Fxaa,
        samples: 3,
        ..PostSettings::off()
    });
    let whole = r.render_scene(&s, 200, 150).unwrap();
    r.set_tile_size(Some(64));
    let tiled = r.render(200, 150).unwrap();
    // Off-centre tile projections round a few depths differently; allow 0.5 % of pixels
    // off by more than 2 levels.
    let (count, diff) = diff_images(&whole, &tiled, 2);
    if count > 150 {
        ferromol_render::write_png(&output_dir().join("post_tiles.diff.png"), &diff, None).unwrap();
        panic!("{count} pixels differ between tiled and one-shot post-processed renders");
    }
}

fn reference(name: &str, post: PostSettings) {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    let img = render_with(&mut r, &showcase_scene(), post, 320, 240);
    check_reference(name, &img, 8, 0.005);
}

#[test]
fn reference_ssao() {
    reference("post_ssao", ssao_only());
}

#[test]
fn reference_outline() {
    reference(
        "post_outline",
        PostSettings {
            outline: Some(OutlineSettings::default()),
            ..PostSettings::off()
        },
    );
}

#[test]
fn reference_fxaa() {
    reference(
        "post_fxaa",
        PostSettings {
            antialias: Antialias::Fxaa,
            ..PostSettings::off()
        },
    );
}

#[test]
fn reference_samples() {
    reference(
        "post_samples8",
        PostSettings {
            samples: 8,
            ..PostSettings::off()
        },
    );
}

#[test]
fn gpu_timing_reports_the_passes_that_ran() {
    let Some(ctx) = context() else { return };
    let mut r = Renderer::new(&ctx).unwrap();
    if !r.set_gpu_timing(true) {
        eprintln!("adapter has no timestamp queries; timing not checked");
        return;
    }
    r.set_post(PostSettings::default());
    r.render_scene(&showcase_scene(), 96, 64).unwrap();
    let t = r.post_gpu_times().expect("timing on");
    // SSAO, both blurs, the composite and SMAA ran; FXAA and accumulation did not.
    let names = ferromol_render::post::TIMED_PASSES;
    let ms = |n: &str| t[names.iter().position(|p| *p == n).expect("a pass")];
    assert!(t.iter().all(|&ms| ms >= 0.0) && ms("ssao") > 0.0, "{t:?}");
    assert!(ms("smaa_blend") > 0.0 && ms("fxaa") == 0.0 && ms("accumulate") == 0.0);
    r.set_gpu_timing(false);
    assert!(r.post_gpu_times().is_none());
}
