//! Benchmark: BVH build, memory per sphere and 1920×1080 frame times (shaded, AO 8) for
//! random sphere clouds. Run
//! `cargo run --release -p ferromol-raytrace --bin raytrace-bench -- [N...]`
//! (default 1 000 000 and 10 000 000 spheres). A binary rather than a bench target so the
//! GPU dev-dependencies of the agreement test stay out of release builds.

use ferromol_data::scene::{ColorSource, Primitive, RenderObject, Scene, Style};
use ferromol_raytrace::{Mode, RenderOptions, Tracer};
use std::time::Instant;

fn cloud(n: usize) -> Scene {
    // A cube with about one sphere per 8 Å^3 (protein-like packing) of radii 0.8–1.6.
    let side = (n as f32 * 8.0).cbrt();
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut centers = Vec::with_capacity(n);
    let mut radii = Vec::with_capacity(n);
    for _ in 0..n {
        centers.push([rnd() * side, rnd() * side, rnd() * side]);
        radii.push(0.8 + 0.8 * rnd());
    }
    let colors = (0..64)
        .map(|i| {
            [
                0.3 + (i % 4) as f32 * 0.2,
                0.3 + (i / 4 % 4) as f32 * 0.2,
                0.4,
                1.0,
            ]
        })
        .collect();
    let obj = RenderObject::new(Primitive::Spheres {
        centers,
        radii,
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(colors),
        ..Style::default()
    });
    let mut scene = Scene {
        objects: vec![obj],
        ..Scene::default()
    };
    scene.fit_camera(1920.0 / 1080.0);
    scene
}

/// CPU seconds (user + system) this process has used so far (Linux), so timings can be
/// judged on a machine shared with other work.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // Fields after the parenthesised command name; utime and stime are 14 and 15.
            let rest = &s[s.rfind(')')? + 2..];
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
        })
        .unwrap_or(0.0)
}

/// Peak resident memory of this process in MiB (Linux), for the framebuffer-free check.
fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(0.0, |kib| kib / 1024.0)
}

/// `raytrace-bench png EDGE [N]`: an AO render of a cloud of N (2000) spheres streamed to
/// a PNG.
fn png_run(edge: u32, n: usize) {
    let scene = cloud(n);
    let tracer = Tracer::new(&scene);
    let opts = RenderOptions {
        mode: Mode::AmbientOcclusion {
            samples: 8,
            distance: 0.0,
        },
        ..RenderOptions::default()
    };
    let path = std::env::temp_dir().join(format!("ferromol-raytrace-{edge}.png"));
    let before = peak_rss_mib();
    let (t, c) = (Instant::now(), cpu_seconds());
    ferromol_raytrace::render_to_png(&tracer, edge, edge, &opts, &path, Some("bench"), None)
        .expect("write png");
    let dt = t.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - c;
    let size = std::fs::metadata(&path).map_or(0, |m| m.len());
    println!(
        "{edge}x{edge} AO 8 streamed to {}: {dt:.1} s wall, {cpu:.1} CPU s, {:.1} MiB file, peak RSS {before:.0} -> {:.0} MiB (an RGBA8 framebuffer would be {:.0} MiB)",
        path.display(),
        size as f64 / (1 << 20) as f64,
        peak_rss_mib(),
        edge as f64 * edge as f64 * 4.0 / (1 << 20) as f64
    );
    std::fs::remove_file(&path).ok();
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("png") {
        png_run(
            args.get(2).and_then(|a| a.parse().ok()).unwrap_or(16384),
            args.get(3).and_then(|a| a.parse().ok()).unwrap_or(2000),
        );
        return;
    }
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.replace('_', "").parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![1_000_000, 10_000_000]
    } else {
        sizes
    };
    let (w, h) = (1920u32, 1080u32);
    println!("threads: {}", rayon::current_num_threads());
    for n in sizes {
        let scene = cloud(n);
        let (t0, c0) = (Instant::now(), cpu_seconds());
        let tracer = Tracer::new(&scene);
        let build = t0.elapsed().as_secs_f64();
        let build_cpu = cpu_seconds() - c0;
        let bytes = tracer.bytes();
        let nodes = match &tracer.geometry[0] {
            ferromol_raytrace::geom::Geometry::Spheres(s) => s.bvh.nodes.len(),
            _ => 0,
        };
        println!(
            "{n} spheres: BVH build {build:.2} s wall, {build_cpu:.2} CPU s ({:.1} M spheres/s), {nodes} nodes, {:.1} bytes/sphere (BVH + data)",
            n as f64 / build / 1e6,
            bytes as f64 / n as f64
        );
        for (name, mode, rays_per_px) in [
            ("shaded", Mode::Shaded, 1.0),
            (
                "AO 8",
                Mode::AmbientOcclusion {
                    samples: 8,
                    distance: 0.0,
                },
                9.0,
            ),
        ] {
            let opts = RenderOptions {
                mode,
                ..RenderOptions::default()
            };
            let (t, c) = (Instant::now(), cpu_seconds());
            let img = tracer.render(w, h, &opts, None);
            let dt = t.elapsed().as_secs_f64();
            let cpu = cpu_seconds() - c;
            let fg = img
                .pixels
                .chunks(4)
                .filter(|p| p[..3] != [255, 255, 255])
                .count();
            println!(
                "  {w}x{h} {name}: {:.3} s/frame wall, {cpu:.2} CPU s, {:.2} M rays/s wall, {:.2} M rays/CPU-s (≤ {rays_per_px} rays/px), {:.0}% foreground",
                dt,
                w as f64 * h as f64 * rays_per_px / dt / 1e6,
                w as f64 * h as f64 * rays_per_px / cpu.max(1e-9) / 1e6,
                100.0 * fg as f64 / (w * h) as f64
            );
        }
    }
}
