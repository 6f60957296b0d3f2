//! Frame cost of the 3D view's two paths on this machine's adapter: read back to the CPU
//! and turned into an egui image (the old path; egui's texture upload comes on top), versus
//! drawn into a display texture on the same device (the shared-texture path).
//!
//! `cargo run --release -p ferromol-viewer --example frame_bench [-- WIDTH HEIGHT FRAMES]`

use ferromol_data::scene::{Camera, Primitive, RenderObject, Scene, Style};
use ferromol_modules::{load_structure, BondMode};
use ferromol_render::{display_texture, RenderContext, Renderer};
use std::path::Path;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (w, h, n) = (
        *args.first().unwrap_or(&1100),
        *args.get(1).unwrap_or(&700),
        *args.get(2).unwrap_or(&20),
    );
    let pdb = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/structures/1hvr.pdb");
    let s = load_structure(&pdb, BondMode::None)?.0;
    let atoms = RenderObject::new(Primitive::Spheres {
        centers: s.atoms.position.clone(),
        radii: vec![1.6],
        groups: None,
    })
    .with_style(Style::uniform([0.6, 0.7, 0.8, 1.0]));
    let mut scene = Scene {
        objects: vec![atoms],
        camera: Camera::default(),
        ..Scene::default()
    };
    scene.fit_camera(w as f32 / h as f32);
    let ctx = RenderContext::new_headless()?;
    let mut r = Renderer::new(&ctx)?;
    r.set_scene(&scene)?;
    println!(
        "adapter: {}; {w}×{h}, {n} frames each, 1hvr spacefill",
        ctx.adapter_name()
    );
    // Warm up both paths (pipelines, targets).
    r.render(w, h)?;
    let tex = display_texture(&ctx.device, w, h);
    r.render_to(&tex)?;
    let wait = || {
        ctx.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map(|_| ())
    };
    wait()?;
    // Interleaved, so both paths see the same machine load.
    let (mut readback, mut shared) = (0.0, 0.0);
    for _ in 0..n {
        let t = Instant::now();
        let img = r.render(w, h)?;
        let c = egui::ColorImage::from_rgba_unmultiplied(
            [img.width as usize, img.height as usize],
            &img.pixels,
        );
        std::hint::black_box(c);
        readback += t.elapsed().as_secs_f64() * 1e3 / n as f64;
        let t = Instant::now();
        r.render_to(&tex)?;
        wait()?;
        shared += t.elapsed().as_secs_f64() * 1e3 / n as f64;
    }
    println!("readback + egui image: {readback:8.1} ms/frame");
    println!("shared texture:        {shared:8.1} ms/frame");
    println!("saved:                 {:8.1} ms/frame", readback - shared);
    Ok(())
}
