//! ferromol's side of the ray-tracing comparison (`bench/raytrace/run.sh`): loads a sphere
//! set written by `sphere-set`, builds the BVH, renders the cases named on the command line
//! at the set's shared camera and prints one JSON line per case.
//!
//! `rt-compare SET.sph OUTDIR CASE...`, cases: `plain` (1 spp, direct lighting, no shadows),
//! `ao12` (1 spp, 12 AO samples, hard shadows), `tachyon` (12 spp × 12 AO samples, hard
//! shadows: OVITO Tachyon's defaults), `aoN` (1 spp, N AO samples, hard shadows) and `sSaoN`
//! (S spp of that). Timings exclude PNG encoding. `RT_AO_DISTANCE`
//! sets the AO occluder distance (default 0: ferromol's own, a quarter of the scene radius).

use ferromol_data::scene::{ColorSource, Primitive, RenderObject, Scene, Style};
use ferromol_raytrace::{Mode, RenderOptions, Shadows, Tracer};
use std::time::Instant;

/// The first number array (or number) after `"key":` in the set's small JSON side file.
fn json_numbers(json: &str, key: &str) -> Vec<f32> {
    let pat = format!("\"{key}\":");
    let Some(at) = json.find(&pat) else {
        return Vec::new();
    };
    let rest = json[at + pat.len()..].trim_start();
    let end = if rest.starts_with('[') {
        rest.find(']').map_or(rest.len(), |e| e + 1)
    } else {
        rest.find([',', '}']).unwrap_or(rest.len())
    };
    rest[..end]
        .trim_matches(|c| c == '[' || c == ']')
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect()
}

fn load(path: &str) -> (Scene, usize) {
    let bytes = std::fs::read(path).expect("read sphere set");
    assert!(
        bytes.len() >= 16 && &bytes[..8] == b"FMSPHERE",
        "not a sphere set"
    );
    let n = u64::from_le_bytes(bytes[8..16].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 16 + n * 20, "sphere set size");
    let f = |i: usize| f32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let mut centers = Vec::with_capacity(n);
    let mut radii = Vec::with_capacity(n);
    let mut groups = Vec::with_capacity(n);
    for k in 0..n {
        let o = 16 + k * 20;
        centers.push([f(o), f(o + 4), f(o + 8)]);
        radii.push(f(o + 12));
        groups.push(f(o + 16) as u32);
    }
    let json = std::fs::read_to_string(std::path::Path::new(path).with_extension("json"))
        .expect("read camera json");
    // The palette is a nested array (the last key): every number after its key.
    let pal_nums: Vec<f32> = json[json.find("\"palette\"").unwrap() + 10..]
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .filter_map(|s| s.parse().ok())
        .collect();
    let colors = pal_nums
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2], 1.0])
        .collect();
    let obj = RenderObject::new(Primitive::Spheres {
        centers,
        radii,
        groups: Some(groups),
    })
    .with_style(Style {
        color: ColorSource::PerGroup(colors),
        ..Style::default()
    });
    let mut scene = Scene {
        objects: vec![obj],
        ..Scene::default()
    };
    let v3 = |k| {
        let v = json_numbers(&json, k);
        [v[0], v[1], v[2]]
    };
    scene.camera.position = v3("eye");
    scene.camera.target = v3("target");
    scene.camera.up = v3("up");
    scene.camera.fov_y_deg = json_numbers(&json, "fov_y_deg")[0];
    let dist = {
        let (e, t) = (scene.camera.position, scene.camera.target);
        ((e[0] - t[0]).powi(2) + (e[1] - t[1]).powi(2) + (e[2] - t[2]).powi(2)).sqrt()
    };
    let edge = json_numbers(&json, "edge")[0];
    scene.camera.near = (dist - edge).max(0.1);
    scene.camera.far = dist + 2.0 * edge;
    (scene, n)
}

/// CPU seconds (user + system) this process has used so far (Linux; 0 elsewhere): on a
/// shared machine the rate per CPU-second is steadier than the wall-clock one.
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

fn write_png(path: &std::path::Path, img: &ferromol_raytrace::Image) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).expect("create png"));
    let mut enc = png::Encoder::new(file, img.width, img.height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().expect("png header");
    w.write_image_data(&img.pixels).expect("png data");
}

/// `aoN` → (1, N); `sSaoN` → (S, N).
fn parse_ao_case(c: &str) -> Option<(u32, u32)> {
    let (spp, rest) = match c.strip_prefix('s') {
        Some(r) => {
            let at = r.find("ao")?;
            (r[..at].parse().ok()?, &r[at..])
        }
        None => (1, c),
    };
    Some((spp, rest.strip_prefix("ao")?.parse().ok()?))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        eprintln!("usage: rt-compare SET.sph OUTDIR CASE...  (plain, ao12, tachyon)");
        std::process::exit(2);
    }
    let (scene, n) = load(&args[1]);
    let out = std::path::Path::new(&args[2]);
    std::fs::create_dir_all(out).expect("outdir");
    let threads = rayon::current_num_threads();
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let tracer = Tracer::new(&scene);
    let build = t0.elapsed().as_secs_f64();
    let build_cpu = cpu_seconds() - c0;
    println!(
        "{{\"renderer\": \"ferromol\", \"case\": \"bvh\", \"n\": {n}, \"seconds\": {build:.3}, \"cpu_seconds\": {build_cpu:.2}, \"bytes_per_sphere\": {:.1}, \"threads\": {threads}}}",
        tracer.bytes() as f64 / n as f64
    );
    let (w, h) = (1920u32, 1080u32);
    let lights = scene.lights.directional.len() as f64;
    // AO occluder distance; 0 keeps ferromol's default (a quarter of the scene radius).
    let ao_distance: f32 = std::env::var("RT_AO_DISTANCE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.0);
    for case in &args[3..] {
        let (mode, spp, shadows, ao) = match case.as_str() {
            "plain" => (Mode::Shaded, 1, Shadows::Off, 0),
            "ao12" => (
                Mode::AmbientOcclusion {
                    samples: 12,
                    distance: ao_distance,
                },
                1,
                Shadows::Hard,
                12,
            ),
            "tachyon" => (
                Mode::AmbientOcclusion {
                    samples: 12,
                    distance: ao_distance,
                },
                12,
                Shadows::Hard,
                12,
            ),
            // `aoN`: 1 spp, N AO samples, hard shadows; `sSaoN`: S spp of that.
            other => match parse_ao_case(other) {
                Some((spp, ao)) => (
                    Mode::AmbientOcclusion {
                        samples: ao,
                        distance: ao_distance,
                    },
                    spp,
                    Shadows::Hard,
                    ao,
                ),
                None => {
                    eprintln!("unknown case {other}");
                    continue;
                }
            },
        };
        let opts = RenderOptions {
            mode,
            shadows,
            samples_per_pixel: spp,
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
            .count() as f64;
        let shadow_rays = if shadows == Shadows::Off { 0.0 } else { lights };
        // Primary rays for every sample; AO and shadow rays only where a sample hit.
        let rays = spp as f64 * ((w * h) as f64 + fg * (ao as f64 + shadow_rays));
        write_png(&out.join(format!("ferromol-{case}-{n}.png")), &img);
        println!(
            "{{\"renderer\": \"ferromol\", \"case\": \"{case}\", \"n\": {n}, \"spp\": {spp}, \"ao_samples\": {ao}, \"seconds\": {dt:.3}, \"cpu_seconds\": {cpu:.2}, \"mrays_per_s_per_core\": {:.3}, \"mrays_per_cpu_s\": {:.3}, \"threads\": {threads}, \"foreground\": {:.3}}}",
            rays / dt / threads as f64 / 1e6,
            rays / cpu.max(1e-9) / 1e6,
            fg / (w * h) as f64
        );
    }
}
