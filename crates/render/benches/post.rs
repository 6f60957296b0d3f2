//! Cost of each post-processing effect at 1920×1080: wall time per frame of the colour pass
//! plus the effect, minus the colour pass alone, on the adapter present.
//!
//! `cargo bench -p ferromol-render --bench post -- [spheres, default 100000] [frames, default 3]`
//! (`BENCH_SIZE=WxH` changes the size.)

use ferromol_data::scene::*;
use ferromol_render::{
    Antialias, BloomSettings, BloomSource, DofSettings, OutlineSettings, PostSettings,
    RenderContext, Renderer, ShadowSettings, SsaoSettings,
};
use std::time::Instant;

/// Random 1.5 Å spheres in a cube with 3 Å spacing, like atoms.
fn sphere_scene(n: usize, aspect: f32) -> Scene {
    let side = (n as f32).cbrt() * 3.0;
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let centers: Vec<[f32; 3]> = (0..n)
        .map(|_| [next() * side, next() * side, next() * side])
        .collect();
    let o = RenderObject::new(Primitive::Spheres {
        centers,
        radii: vec![1.5],
        groups: None,
    })
    .with_style(Style::uniform([0.8, 0.5, 0.3, 1.0]));
    // A few emissive spheres, so emissive bloom has something to draw again.
    let lamps = RenderObject::new(Primitive::Spheres {
        centers: vec![[0.0; 3], [side; 3], [side * 0.5; 3]],
        radii: vec![3.0],
        groups: None,
    })
    .with_style(Style {
        emissive: 1.0,
        ..Style::uniform([1.0, 0.9, 0.4, 1.0])
    });
    let mut s = Scene {
        objects: vec![o, lamps],
        ..Scene::default()
    };
    s.fit_camera(aspect);
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let n: usize = args.first().map_or(Ok(100_000), |s| s.parse())?;
    let frames: u32 = args.get(1).map_or(Ok(3), |f| f.parse())?;
    let (w, h) = match std::env::var("BENCH_SIZE") {
        Ok(s) => {
            let (a, b) = s.split_once('x').ok_or("BENCH_SIZE=WxH")?;
            (a.parse()?, b.parse()?)
        }
        Err(_) => (1920u32, 1080u32),
    };
    let ctx = RenderContext::new_headless()?;
    println!(
        "adapter: {} ({:?}, {:?}), {n} spheres @ {w}x{h}, {frames} frames each",
        ctx.adapter_name(),
        ctx.adapter_info().device_type,
        ctx.adapter_info().backend
    );
    let mut r = Renderer::new(&ctx)?;
    let timed = r.set_gpu_timing(true);
    println!(
        "GPU timestamps: {}",
        if timed {
            "yes (per pass, last frame)"
        } else {
            "not supported (wall time only)"
        }
    );
    r.set_scene(&sphere_scene(n, w as f32 / h as f32))?;
    let only = |f: &dyn Fn(&mut PostSettings)| {
        let mut p = PostSettings::off();
        f(&mut p);
        p
    };
    let cases: Vec<(&str, PostSettings)> = vec![
        ("none (colour pass)", PostSettings::off()),
        (
            "SSAO 32 samples, blur 15",
            only(&|p| p.ssao = Some(SsaoSettings::default())),
        ),
        (
            "SSAO multi-scale (4 radii)",
            only(&|p| p.ssao = Some(SsaoSettings::multi_scale())),
        ),
        (
            "outlines",
            only(&|p| p.outline = Some(OutlineSettings::default())),
        ),
        (
            "screen-space shadows (16 steps)",
            only(&|p| p.shadows = Some(ShadowSettings::default())),
        ),
        (
            "depth of field (9 px)",
            only(&|p| p.dof = Some(DofSettings::default())),
        ),
        (
            "bloom, luminance (5 levels)",
            only(&|p| {
                p.bloom = Some(BloomSettings {
                    source: BloomSource::Luminance,
                    threshold: 0.5,
                    ..BloomSettings::default()
                })
            }),
        ),
        (
            "bloom, emissive (redraw + 5 levels)",
            only(&|p| p.bloom = Some(BloomSettings::default())),
        ),
        ("FXAA", only(&|p| p.antialias = Antialias::Fxaa)),
        ("SMAA", only(&|p| p.antialias = Antialias::Smaa)),
        ("defaults (SSAO + SMAA)", PostSettings::default()),
        (
            "temporal samples 4 (no other effect)",
            only(&|p| p.samples = 4),
        ),
    ];
    let mut base = None;
    for (name, post) in cases {
        r.set_post(post);
        r.draw_frame(w, h)?;
        let t = Instant::now();
        for _ in 0..frames {
            r.draw_frame(w, h)?;
        }
        let ms = t.elapsed().as_secs_f64() * 1e3 / frames as f64;
        let b = *base.get_or_insert(ms);
        println!(
            "{name:<38} {ms:9.2} ms/frame  (+{:8.2} ms over the colour pass)",
            ms - b
        );
        if let Some(t) = r.post_gpu_times() {
            let parts: Vec<String> = ferromol_render::post::TIMED_PASSES
                .iter()
                .zip(t)
                .filter(|(_, ms)| *ms > 0.0)
                .map(|(p, ms)| format!("{p} {ms:.2}"))
                .collect();
            if !parts.is_empty() {
                println!("{:<38} GPU ms: {}", "", parts.join(", "));
            }
        }
    }
    Ok(())
}
