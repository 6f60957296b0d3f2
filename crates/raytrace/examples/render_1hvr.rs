//! Renders 1HVR as spacefill in every mode into PNGs:
//! `cargo run -p ferromol-raytrace --example render_1hvr -- OUT_DIR [WIDTH HEIGHT]`.

use ferromol_compute::repr::{spacefill, SpacefillParams};
use ferromol_data::scene::Scene;
use ferromol_raytrace::{render_to_png, Accumulator, Mode, RenderOptions, Shadows, Tracer};
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = PathBuf::from(args.get(1).map_or("raytrace-out", String::as_str));
    let w: u32 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(400);
    let h: u32 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(300);
    std::fs::create_dir_all(&out).expect("create output folder");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures/1hvr.pdb"
    );
    let bytes = std::fs::read(path).expect("read 1hvr.pdb");
    let s = ferromol_io::pdb::read(&bytes, std::path::Path::new(path)).expect("parse");
    let mut scene = Scene {
        objects: vec![spacefill(&s, &SpacefillParams::default())],
        ..Scene::default()
    };
    scene.fit_camera(w as f32 / h as f32);
    let tracer = Tracer::new(&scene);
    let modes = [
        ("shaded", Mode::Shaded, Shadows::Off),
        (
            "ao",
            Mode::AmbientOcclusion {
                samples: 16,
                distance: 0.0,
            },
            Shadows::Soft {
                angle_deg: 4.0,
                samples: 4,
            },
        ),
    ];
    for (name, mode, shadows) in modes {
        let opts = RenderOptions {
            mode,
            shadows,
            samples_per_pixel: 2,
            ..RenderOptions::default()
        };
        let file = out.join(format!("1hvr-{name}.png"));
        render_to_png(&tracer, w, h, &opts, &file, None, None).expect("write png");
        println!("wrote {}", file.display());
    }
    let opts = RenderOptions {
        mode: Mode::PathTrace {
            samples_per_pass: 4,
            max_bounces: 3,
        },
        ..RenderOptions::default()
    };
    let mut acc = Accumulator::new(w, h);
    for _ in 0..4 {
        acc.add_pass(&tracer, &opts);
    }
    let img = acc.image();
    let file = out.join("1hvr-path.png");
    let raster = ferromol_render::RgbaImage {
        width: img.width,
        height: img.height,
        pixels: img.pixels,
    };
    ferromol_render::write_png(&file, &raster, None).expect("write png");
    println!("wrote {}", file.display());
}
