//! The CPU engine's ambient occlusion and the GPU's SSAO darken the same cavities of a real
//! protein comparably: HIV-1 protease (1HVR, spacefill) from the same camera; the cavity
//! region is the tenth of the protein's pixels the CPU's AO darkens most, the open region
//! the half it darkens least, and the ratio of their mean luminances must agree between the
//! engines within [`TOLERANCE`]. Runs on lavapipe in CI; there a missing adapter fails.

use ferromol_compute::repr::{spacefill, SpacefillParams};
use ferromol_data::scene::Scene;
use ferromol_raytrace::{Mode, RenderOptions, Tracer};
use ferromol_render::{Antialias, PostSettings, RenderContext, Renderer, SsaoSettings};
use std::path::Path;

const W: u32 = 320;
const H: u32 = 240;
/// Largest accepted difference of the cavity/open luminance ratios (CPU vs GPU).
const TOLERANCE: f64 = 0.10;
/// The occlusion radius both engines use (Å): SSAO's default.
const RADIUS: f32 = 8.0;

fn context() -> Option<RenderContext> {
    RenderContext::for_tests("cavity")
}

fn protein() -> Scene {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures/1hvr.pdb"
    );
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("missing {path}: {e}"));
    let s = ferromol_io::pdb::read(&bytes, Path::new(path)).expect("1hvr.pdb parses");
    let mut scene = Scene {
        objects: vec![spacefill(&s, &SpacefillParams::default())],
        ..Scene::default()
    };
    scene.fit_camera(W as f32 / H as f32);
    scene
}

fn luma(p: &[u8]) -> f64 {
    0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64
}

fn lumas(pixels: &[u8]) -> Vec<f64> {
    pixels.chunks(4).map(luma).collect()
}

fn mean(v: &[f64], idx: &[usize]) -> f64 {
    idx.iter().map(|&i| v[i]).sum::<f64>() / idx.len() as f64
}

#[test]
fn cpu_ao_and_gpu_ssao_darken_the_same_cavities_alike() {
    let Some(ctx) = context() else { return };
    let scene = protein();
    let tracer = Tracer::new(&scene);
    let cpu = |mode| {
        let o = RenderOptions {
            mode,
            ..RenderOptions::default()
        };
        lumas(&tracer.render(W, H, &o, None).pixels)
    };
    let cpu_plain = cpu(Mode::Shaded);
    let cpu_ao = cpu(Mode::AmbientOcclusion {
        samples: 256,
        distance: RADIUS,
    });
    let mut r = Renderer::new(&ctx).unwrap();
    r.set_scene(&scene).unwrap();
    let mut gpu = |post| {
        r.set_post(post);
        lumas(&r.render(W, H).unwrap().pixels)
    };
    let gpu_plain = gpu(PostSettings::off());
    let gpu_ao = gpu(PostSettings {
        ssao: Some(SsaoSettings {
            radius: RADIUS,
            ..SsaoSettings::default()
        }),
        antialias: Antialias::Off,
        ..PostSettings::off()
    });
    // The protein's pixels in both engines, ranked by how much the CPU's AO darkens them.
    let fg: Vec<usize> = (0..(W * H) as usize)
        .filter(|&i| cpu_plain[i] < 250.0 && gpu_plain[i] < 250.0 && cpu_plain[i] > 5.0)
        .collect();
    assert!(fg.len() > 5_000, "{} protein pixels", fg.len());
    // Ranked on the CPU's darkening averaged over 5 × 5 pixels, so the cavity is a region
    // and not the CPU's sampling noise.
    let darkening: Vec<f64> = (0..(W * H) as usize)
        .map(|i| {
            let (x, y) = ((i as u32 % W) as i64, (i as u32 / W) as i64);
            let (mut ao, mut plain) = (0.0, 0.0);
            for j in (y - 2).max(0)..=(y + 2).min(H as i64 - 1) {
                for k in (x - 2).max(0)..=(x + 2).min(W as i64 - 1) {
                    let q = (j * W as i64 + k) as usize;
                    ao += cpu_ao[q];
                    plain += cpu_plain[q];
                }
            }
            ao / plain.max(1e-6)
        })
        .collect();
    let mut ranked = fg.clone();
    ranked.sort_by(|&a, &b| darkening[a].total_cmp(&darkening[b]));
    let cavity = &ranked[..ranked.len() / 10];
    let open = &ranked[ranked.len() / 2..];
    let ratio = |img: &[f64]| mean(img, cavity) / mean(img, open);
    let (rc, rg) = (ratio(&cpu_ao), ratio(&gpu_ao));
    // Without occlusion the two regions are lit alike in both engines (same shading).
    let (pc, pg) = (ratio(&cpu_plain), ratio(&gpu_plain));
    let f = |ao: &[f64], plain: &[f64], idx: &[usize]| mean(ao, idx) / mean(plain, idx);
    eprintln!(
        "AO factor cavity: CPU {:.3} GPU {:.3}; open: CPU {:.3} GPU {:.3}",
        f(&cpu_ao, &cpu_plain, cavity),
        f(&gpu_ao, &gpu_plain, cavity),
        f(&cpu_ao, &cpu_plain, open),
        f(&gpu_ao, &gpu_plain, open)
    );
    eprintln!(
        "cavity/open luminance: CPU AO {rc:.3}, GPU SSAO {rg:.3} (unoccluded: CPU {pc:.3}, GPU {pg:.3})"
    );
    assert!(
        (pc - pg).abs() < 0.03,
        "unoccluded ratios differ: {pc:.3} vs {pg:.3}"
    );
    // Both engines really darken the cavity.
    assert!(
        rc < pc - 0.1 && rg < pg - 0.1,
        "cavity not darkened: {rc:.3}/{rg:.3}"
    );
    assert!(
        (rc - rg).abs() <= TOLERANCE,
        "cavity/open ratio: CPU {rc:.3} vs GPU {rg:.3} (tolerance {TOLERANCE})"
    );
}
