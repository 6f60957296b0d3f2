//! Writes the deterministic sphere set that every renderer of the ray-tracing comparison
//! (`bench/raytrace/run.sh`) reads, so all of them draw the identical spheres:
//! `sphere-set N OUT.sph` writes `OUT.sph` and the shared camera as `OUT.json`.
//!
//! Spheres: N uniform random centres in a cube of edge (N·(4/3)π·0.5³/0.6)^(1/3)
//! (packing fraction 0.6, as OVITO's reference image), radius 0.5, colour index 0–3,
//! seed 42 (splitmix64). `.sph` layout: 8 bytes `FMSPHERE`, u64 LE count, then per
//! sphere five LE f32: x, y, z, radius, colour index.

use std::io::Write;

/// The four-colour palette (linear-ish sRGB in 0–1), indexed by a sphere's colour index.
const PALETTE: [[f32; 3]; 4] = [
    [0.90, 0.30, 0.25],
    [0.30, 0.55, 0.90],
    [0.95, 0.80, 0.30],
    [0.45, 0.80, 0.40],
];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(n), Some(out)) = (
        args.get(1)
            .and_then(|a| a.replace('_', "").parse::<u64>().ok()),
        args.get(2),
    ) else {
        eprintln!("usage: sphere-set N OUT.sph");
        std::process::exit(2);
    };
    let radius = 0.5f64;
    let edge = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) / 0.6).cbrt();
    let mut state = 42u64;
    let mut next = move || {
        // splitmix64: tiny, well-distributed, reproducible everywhere.
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let mut buf = Vec::with_capacity(16 + n as usize * 20);
    buf.extend_from_slice(b"FMSPHERE");
    buf.extend_from_slice(&n.to_le_bytes());
    for _ in 0..n {
        for _ in 0..3 {
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            buf.extend_from_slice(&((u * edge) as f32).to_le_bytes());
        }
        buf.extend_from_slice(&(radius as f32).to_le_bytes());
        buf.extend_from_slice(&((next() % 4) as f32).to_le_bytes());
    }
    std::fs::write(out, &buf).expect("write sphere set");
    // One camera for every renderer: looking at the cube centre from a fixed oblique
    // direction, far enough that the cube's bounding sphere fills the 35° vertical view.
    let c = edge / 2.0;
    let dir = {
        let d = [0.55f64, 0.45, 1.0];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        [d[0] / l, d[1] / l, d[2] / l]
    };
    let fov = 35.0f64;
    let dist = (edge * 3f64.sqrt() / 2.0 + radius) / (fov.to_radians() / 2.0).sin() * 0.82;
    let eye = [c + dir[0] * dist, c + dir[1] * dist, c + dir[2] * dist];
    let palette: Vec<String> = PALETTE
        .iter()
        .map(|p| format!("[{}, {}, {}]", p[0], p[1], p[2]))
        .collect();
    let json = format!(
        "{{\"n\": {n}, \"radius\": {radius}, \"edge\": {edge}, \"eye\": [{}, {}, {}], \"target\": [{c}, {c}, {c}], \"up\": [0, 1, 0], \"fov_y_deg\": {fov}, \"width\": 1920, \"height\": 1080, \"palette\": [{}]}}\n",
        eye[0],
        eye[1],
        eye[2],
        palette.join(", ")
    );
    let json_path = std::path::Path::new(out).with_extension("json");
    std::fs::File::create(&json_path)
        .and_then(|mut f| f.write_all(json.as_bytes()))
        .expect("write camera json");
    println!(
        "{n} spheres, edge {edge:.3} -> {out}, camera {}",
        json_path.display()
    );
}
