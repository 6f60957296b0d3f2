//! Impostor-sphere throughput: frames per second for 1 M and 10 M spheres at 1920×1080.
//!
//! `cargo bench -p ferromol-render --bench spheres -- [counts, e.g. 1000000,10000000] [frames]`

use ferromol_data::scene::*;
use ferromol_render::{RenderContext, Renderer};
use std::time::Instant;

/// Uniform random spheres in a cube with 3 Å spacing and 1.5 Å radii, like atoms.
fn sphere_scene(n: usize) -> Scene {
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
    let colors: Vec<[f32; 4]> = (0..256)
        .map(|i| [i as f32 / 255.0, 0.5, 1.0 - i as f32 / 255.0, 1.0])
        .collect();
    let o = RenderObject::new(Primitive::Spheres {
        centers,
        radii: vec![1.5],
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(colors),
        ..Style::default()
    });
    let mut s = Scene {
        objects: vec![o],
        ..Scene::default()
    };
    s.fit_camera(1920.0 / 1080.0);
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // `cargo bench` passes `--bench`; skip flags.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let counts: Vec<usize> = args
        .first()
        .map_or("1000000,10000000".into(), |s| s.clone())
        .split(',')
        .map(|c| c.trim().parse())
        .collect::<Result<_, _>>()?;
    let frames: u32 = args.get(1).map_or(Ok(5), |f| f.parse())?;
    let ctx = RenderContext::new_headless()?;
    println!(
        "adapter: {} ({:?}, {:?})",
        ctx.adapter_name(),
        ctx.adapter_info().device_type,
        ctx.adapter_info().backend
    );
    let (w, h) = match std::env::var("BENCH_SIZE") {
        Ok(s) => {
            let (a, b) = s.split_once('x').ok_or("BENCH_SIZE=WxH")?;
            (a.parse()?, b.parse()?)
        }
        Err(_) => (1920, 1080),
    };
    for n in counts {
        let scene = sphere_scene(n);
        let mut r = Renderer::new(&ctx)?;
        let t = Instant::now();
        r.set_scene(&scene)?;
        let upload = t.elapsed();
        let bytes = r.stats().geometry_bytes;
        // Warm-up frame (pipeline and driver caches).
        r.draw_frame(w, h)?;
        let t = Instant::now();
        for _ in 0..frames {
            r.draw_frame(w, h)?;
        }
        let dt = t.elapsed().as_secs_f64() / frames as f64;
        println!(
            "{n:>10} spheres @ {w}x{h}: {:8.2} ms/frame, {:7.2} fps, {:.1} GPU geometry bytes/sphere, upload {:.0} ms",
            dt * 1e3,
            1.0 / dt,
            bytes as f64 / n as f64,
            upload.as_secs_f64() * 1e3
        );
    }
    Ok(())
}
