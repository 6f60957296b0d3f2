//! `serve-bench`: how fast a ~1 M-atom spacefill scene reaches a WebSocket client over
//! loopback, and how many bytes per atom each quantization level puts on the wire.
//!
//! The scene is 6ZU5 (a 165 k-atom ribosome from ../shared/data) tiled 6 times side by side
//! into one MMPLD file (991 k particles with per-atom vdW radii and CPK colours), served by
//! the real session and server (ParticleLoader → ParticleSphereRenderer → View3D).
//! Run: `cargo run --release -p ferromol-web --bin serve-bench [COPIES]`.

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

async fn one(file: &Path, n: usize, opts: EncodeOptions) -> anyhow::Result<()> {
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
    let cfg = ferromol_web::ServeConfig {
        bind: ([127, 0, 0, 1], 0).into(),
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
    loop {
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
            let dt = t1.elapsed();
            println!(
                "{:>8?} {:>5?}: {:>10} bytes = {:5.2} bytes/atom; connect → decoded scene {:6.3} s (scene composed once in {:.2} s)",
                opts.quantization,
                opts.compression,
                bytes,
                bytes as f64 / n as f64,
                dt.as_secs_f64(),
                compose.as_secs_f64()
            );
            break;
        }
    }
    server.abort();
    Ok(())
}

#[tokio::main]
async fn main() -> anyhow::Result<()> {
    let copies = std::env::args()
        .nth(1)
        .map(|a| a.parse())
        .transpose()?
        .unwrap_or(6);
    let (file, n) = particles(copies)?;
    println!("{n} spheres ({copies} × 6ZU5) from {}", file.display());
    for q in [
        Quantization::Float32,
        Quantization::Bits16,
        Quantization::Bits8,
    ] {
        for c in [Compression::None, Compression::Lz4] {
            one(
                &file,
                n,
                EncodeOptions {
                    quantization: q,
                    compression: c,
                },
            )
            .await?;
        }
    }
    Ok(())
}
