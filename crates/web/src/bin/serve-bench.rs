//! `serve-bench`: how fast a ~1 M-atom spacefill scene reaches a WebSocket client over
//! loopback, and how many bytes per atom each quantization level puts on the wire.
//!
//! The scene is 6ZU5 (a 165 k-atom ribosome from ../shared/data) tiled 6 times side by side
//! into one MMPLD file (991 k particles with per-atom vdW radii and CPK colours), served by
//! the real session and server (ParticleLoader → ParticleSphereRenderer → View3D).
//! Run: `cargo run --release -p ferromol-web --bin serve-bench [COPIES] [--browser[=webgpu]]`
//! (`bench/web/run.sh` does it). `--browser` also loads the page in headless chromium
//! (`bench/web/first_frame.mjs`, for the lz4 rows) and times page load → first frame; it
//! needs the client build in `target/webclient/pkg`. Uncompressed frames are also piped
//! through the `zstd` command (when installed) to size a zstd codec the wire does not have.

use ferromol_core::Graph;
use ferromol_data::particles::{Colours, ParticleFrame, ParticleList, Radii};
use ferromol_protocol::{decode, Compression, EncodeOptions, Message, Quantization};
use ferromol_script::{ScriptHost, ScriptOptions};
use futures_util::StreamExt;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

fn particles(copies: usize) -> anyhow::Result<(PathBuf, usize)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let src = root.join("../shared/data/structures/mmcif_6zu5.cif");
    let s = ferromol_io::read_structure(&src)?;
    let (lo, hi) = s
        .atoms
        .position
        .iter()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(l, h), p| {
            (
                std::array::from_fn(|k| l[k].min(p[k])),
                std::array::from_fn(|k| h[k].max(p[k])),
            )
        });
    let width = hi[0] - lo[0] + 5.0;
    let mut list = ParticleList::default();
    let mut radii = Vec::new();
    let mut colours = Vec::new();
    for c in 0..copies {
        for (i, p) in s.atoms.position.iter().enumerate() {
            list.positions.push([p[0] + c as f32 * width, p[1], p[2]]);
            let e = s.atoms.element[i];
            radii.push(e.vdw_radius());
            let [r, g, b] = e.cpk_rgb();
            colours.push([r, g, b, 255]);
        }
    }
    let n = list.positions.len();
    list.radii = Radii::PerParticle(radii);
    list.colours = Colours::Rgba8(colours);
    let frame = ParticleFrame {
        lists: vec![list],
        ..ParticleFrame::default()
    };
    let bytes = ferromol_io::mmpld::write(&[frame], 103, &[])?;
    let dir = root.join("target/serve-bench");
    std::fs::create_dir_all(&dir)?;
    let out = dir.join(format!("6zu5-x{copies}.mmpld"));
    std::fs::write(&out, bytes)?;
    Ok((out, n))
}

/// What one quantization/codec configuration measured.
struct Row {
    opts: EncodeOptions,
    bytes: usize,
    decoded_s: f64,
    compose_s: f64,
    zstd: Option<usize>,
    browser: Option<serde_json::Value>,
}

/// Size of `data` after `zstd -3` (None without the command).
fn zstd_size(data: &[u8]) -> Option<usize> {
    use std::io::Write;
    let mut child = std::process::Command::new("zstd")
        .args(["-3", "-c", "-q"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .ok()?;
    let mut stdin = child.stdin.take()?;
    let data = data.to_vec();
    let writer = std::thread::spawn(move || stdin.write_all(&data));
    let out = child.wait_with_output().ok()?;
    writer.join().ok()?.ok()?;
    out.status.success().then_some(out.stdout.len())
}

/// Runs `bench/web/first_frame.mjs` against the page at `url`.
fn browser_load(url: &str, backend: &str, n: usize) -> anyhow::Result<serde_json::Value> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::process::Command::new("node")
        .arg(root.join("bench/web/first_frame.mjs"))
        .env("FERROMOL_URL", url)
        .env("FERROMOL_BACKEND", backend)
        .env("FERROMOL_SPHERES", n.to_string())
        .output()?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("FERROMOL_BENCH "))
        .ok_or_else(|| {
            anyhow::anyhow!(
                "the browser script printed no result: {}",
                String::from_utf8_lossy(&out.stderr)
            )
        })?;
    let v: serde_json::Value = serde_json::from_str(line)?;
    anyhow::ensure!(v["ok"] == true, "browser run failed: {v}");
    Ok(v)
}

async fn one(
    file: &Path,
    n: usize,
    opts: EncodeOptions,
    browser: Option<&str>,
) -> anyhow::Result<Row> {
    let project = format!(
        "mmCreateView('main', 'View3D', '::view')
         mmCreateModule('ParticleLoader', '::loader')
         mmCreateModule('ParticleSphereRenderer', '::repr')
         mmCreateCall('ParticleCall', '::repr::input', '::loader::output')
         mmCreateCall('SceneCall', '::view::objects', '::repr::objects')
         mmSetParamValue('::loader::filename', {:?})",
        file.to_str().unwrap()
    );
    let t0 = Instant::now();
    let session = ferromol_web::start(
        Box::new(move || {
            let g = Graph::new(Arc::new(ferromol_modules::registry()));
            let host = ScriptHost::new(g, ScriptOptions::default()).map_err(|e| e.to_string())?;
            host.run_code(&project, "bench")
                .map_err(|e| e.to_string())?;
            Ok(host)
        }),
        opts,
    )
    .map_err(anyhow::Error::msg)?;
    let compose = t0.elapsed();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let cfg = ferromol_web::ServeConfig {
        bind: ([127, 0, 0, 1], 0).into(),
        assets: Some(root.join("target/webclient/pkg")),
        ..Default::default()
    };
    let (tx, rx) = tokio::sync::oneshot::channel();
    let server = tokio::spawn(ferromol_web::serve(session, cfg, move |a| {
        let _ = tx.send(a);
    }));
    let addr = rx.await?;
    let t1 = Instant::now();
    let config = tokio_tungstenite::tungstenite::protocol::WebSocketConfig::default()
        .max_message_size(None)
        .max_frame_size(None);
    let (mut ws, _) = tokio_tungstenite::connect_async_with_config(
        format!("ws://{addr}/ws"),
        Some(config),
        false,
    )
    .await?;
    let mut bytes = 0usize;
    let (decoded, scene_frame) = loop {
        let m = ws.next().await.ok_or_else(|| anyhow::anyhow!("closed"))??;
        let data = m.into_data();
        bytes += data.len();
        if let Message::Scene(s) = decode(&data, 1 << 30)? {
            let spheres: usize = s
                .objects
                .iter()
                .map(|e| e.object.primitive.element_count())
                .sum();
            anyhow::ensure!(spheres == n, "got {spheres} of {n} spheres");
            break (t1.elapsed(), data);
        }
    };
    drop(ws);
    let zstd = (opts.compression == Compression::None)
        .then(|| zstd_size(&scene_frame))
        .flatten();
    // The page loads are slow on software rasterisers: one per quantization, with lz4.
    let browser = match browser.filter(|_| opts.compression == Compression::Lz4) {
        Some(backend) => {
            let url = format!("http://{addr}/");
            let backend = backend.to_string();
            Some(tokio::task::spawn_blocking(move || browser_load(&url, &backend, n)).await??)
        }
        None => None,
    };
    server.abort();
    let row = Row {
        opts,
        bytes,
        decoded_s: decoded.as_secs_f64(),
        compose_s: compose.as_secs_f64(),
        zstd,
        browser,
    };
    eprintln!(
        "{:?} {:?}: {:.2} bytes/atom, decoded in {:.3} s{}",
        opts.quantization,
        opts.compression,
        bytes as f64 / n as f64,
        row.decoded_s,
        row.browser
            .as_ref()
            .map(|b| format!(
                ", browser first frame {:.0} ms",
                b["load_ms"].as_f64().unwrap_or(0.0)
            ))
            .unwrap_or_default()
    );
    Ok(row)
}

fn ms(v: &serde_json::Value) -> String {
    v.as_f64().map(|x| format!("{x:.0}")).unwrap_or("–".into())
}

fn print_table(n: usize, rows: &[Row]) {
    println!("\n{n} spheres; bytes on the wire of the whole greeting (Hello, Params, Scene)\n");
    println!("| quantization | codec | bytes/atom | native client: connect → decoded | browser: load → first frame (ms) | of which: WebSocket open / scene received / wasm ready / client ready / scene applied | redraw (ms, median of 3) |");
    println!("|---|---|---|---|---|---|---|");
    for r in rows {
        let (load, steps, redraw) = match &r.browser {
            None => ("–".to_string(), "–".to_string(), "–".to_string()),
            Some(b) => {
                let t = &b["timing"];
                let mut f: Vec<f64> = b["frame_ms"]
                    .as_array()
                    .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
                    .unwrap_or_default();
                f.sort_by(f64::total_cmp);
                (
                    ms(&b["load_ms"]),
                    format!(
                        "{} / {} / {} / {} / {}",
                        ms(&t["ws_open"]),
                        ms(&t["scene_received"]),
                        ms(&t["wasm_ready"]),
                        ms(&t["client_ready"]),
                        ms(&t["scene_applied"])
                    ),
                    f.get(f.len() / 2)
                        .map(|x| format!("{x:.0}"))
                        .unwrap_or("–".into()),
                )
            }
        };
        println!(
            "| {:?} | {:?} | {:.2} | {:.3} s | {load} | {steps} | {redraw} |",
            r.opts.quantization,
            r.opts.compression,
            r.bytes as f64 / n as f64,
            r.decoded_s,
        );
    }
    println!("\nzstd -3 on the uncompressed Scene frame (not a wire codec; for comparison):\n");
    println!("| quantization | zstd bytes/atom |");
    println!("|---|---|");
    for r in rows
        .iter()
        .filter(|r| r.opts.compression == Compression::None)
    {
        match r.zstd {
            Some(z) => println!("| {:?} | {:.2} |", r.opts.quantization, z as f64 / n as f64),
            None => println!("| {:?} | (no zstd command) |", r.opts.quantization),
        }
    }
    if let Some(r) = rows.first() {
        println!(
            "\nScene composed once per run in about {:.2} s before clients connect.",
            r.compose_s
        );
    }
    if let Some(b) = rows.iter().find_map(|r| r.browser.as_ref()) {
        println!("Browser backend: {} on {}", b["backend"], b["adapter"]);
    }
}

#[tokio::main]
async fn main() -> anyhow::Result<()> {
    let mut copies = 6;
    let mut browser: Option<String> = None;
    for a in std::env::args().skip(1) {
        match a.as_str() {
            "--browser" => browser = Some("webgl2".into()),
            b if b.starts_with("--browser=") => browser = Some(b["--browser=".len()..].into()),
            n => copies = n.parse()?,
        }
    }
    let (file, n) = particles(copies)?;
    eprintln!("{n} spheres ({copies} × 6ZU5) from {}", file.display());
    let mut rows = Vec::new();
    for q in [
        Quantization::Float32,
        Quantization::Bits16,
        Quantization::Bits8,
    ] {
        for c in [Compression::None, Compression::Lz4] {
            let opts = EncodeOptions {
                quantization: q,
                compression: c,
            };
            rows.push(one(&file, n, opts, browser.as_deref()).await?);
        }
    }
    print_table(n, &rows);
    Ok(())
}
