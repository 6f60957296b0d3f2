//! Cost of each transparency mode at 1920×1080: wall time per frame with every sphere
//! transparent, minus the same scene drawn opaque, and the transparent stage's GPU time
//! from timestamp queries where the adapter has them.
//!
//! `cargo bench -p ferromol-render --bench transparency -- [spheres, default 100000]
//! [frames, default 3]` (`BENCH_SIZE=WxH` changes the size.)

use ferromol_data::scene::*;
use ferromol_render::{
    PostSettings, RenderContext, Renderer, SsaoSettings, TransparencyMode, TransparencySettings,
};
use std::time::Instant;

/// Random 1.5 Å spheres in a cube with 3 Å spacing, like atoms, at opacity `alpha`.
fn sphere_scene(n: usize, aspect: f32, alpha: f32, backfaces: Backfaces) -> Scene {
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
    .with_style(Style {
        alpha,
        ..Style::uniform([0.8, 0.5, 0.3, 1.0])
    })
    .with_flags(ObjectFlags {
        backfaces,
        ..ObjectFlags::default()
    });
    let mut s = Scene {
        objects: vec![o],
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
    let timed = r.set_transparency_timing(true);
    println!(
        "GPU timestamps: {}",
        if timed {
            "yes (transparent stage, last frame)"
        } else {
            "not supported (wall time only)"
        }
    );
    let aspect = w as f32 / h as f32;
    let mode = |mode, dpoit_iterations| TransparencySettings {
        mode,
        dpoit_iterations,
    };
    let ssao = PostSettings {
        ssao: Some(SsaoSettings::default()),
        ..PostSettings::off()
    };
    use Backfaces::{Off, On};
    use TransparencyMode::{Blended, Dpoit, Wboit};
    // (name, opacity, backfaces, mode, post); opacity 1 rows are the baselines.
    let cases: Vec<(&str, f32, Backfaces, TransparencySettings, PostSettings)> = vec![
        (
            "opaque (baseline)",
            1.0,
            Off,
            mode(Wboit, 2),
            PostSettings::off(),
        ),
        ("WBOIT", 0.5, Off, mode(Wboit, 2), PostSettings::off()),
        (
            "WBOIT, back faces on",
            0.5,
            On,
            mode(Wboit, 2),
            PostSettings::off(),
        ),
        (
            "DPOIT 2 iterations",
            0.5,
            Off,
            mode(Dpoit, 2),
            PostSettings::off(),
        ),
        (
            "DPOIT 4 iterations",
            0.5,
            Off,
            mode(Dpoit, 4),
            PostSettings::off(),
        ),
        (
            "DPOIT 2, back faces on",
            0.5,
            On,
            mode(Dpoit, 2),
            PostSettings::off(),
        ),
        ("blended", 0.5, Off, mode(Blended, 2), PostSettings::off()),
        (
            "blended, back faces on",
            0.5,
            On,
            mode(Blended, 2),
            PostSettings::off(),
        ),
        (
            "opaque + SSAO (baseline)",
            1.0,
            Off,
            mode(Wboit, 2),
            ssao.clone(),
        ),
        (
            "WBOIT + SSAO (transparent layer)",
            0.5,
            Off,
            mode(Wboit, 2),
            ssao,
        ),
    ];
    let mut base = 0.0;
    for (name, alpha, backfaces, t, post) in cases {
        r.set_scene(&sphere_scene(n, aspect, alpha, backfaces))?;
        r.set_transparency(t);
        r.set_post(post);
        r.draw_frame(w, h)?;
        let start = Instant::now();
        for _ in 0..frames {
            r.draw_frame(w, h)?;
        }
        let ms = start.elapsed().as_secs_f64() * 1e3 / frames as f64;
        if alpha >= 1.0 {
            base = ms;
        }
        let gpu = match r.transparency_gpu_ms() {
            Some(g) if alpha < 1.0 => format!("  GPU transparent stage {g:8.2} ms"),
            _ => String::new(),
        };
        println!(
            "{name:<34} {ms:9.2} ms/frame  (+{:8.2} ms over its opaque baseline){gpu}",
            ms - base
        );
    }
    Ok(())
}
