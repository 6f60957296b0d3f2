//! `ferromol serve [INPUT]`: runs the graph of a file or project and streams its scene to
//! browsers over a WebSocket (`ferromol-web`).

use crate::failure::CmdResult;
use anyhow::{anyhow, Context as _};
use ferromol_protocol::{Compression, EncodeOptions, Quantization};
use std::net::SocketAddr;
use std::path::PathBuf;

/// Arguments of `ferromol serve`.
#[derive(clap::Args)]
pub struct ServeArgs {
    /// A structure or particle file, a Lua project, or a ferromol PNG.
    input: PathBuf,
    /// Address to listen on. Anything but loopback requires --token.
    #[arg(long, default_value = "127.0.0.1:8080")]
    bind: SocketAddr,
    /// Secret every client must present (`?token=` in the page URL, or a Bearer header).
    #[arg(long, env = "FERROMOL_TOKEN")]
    token: Option<String>,
    /// Bits per axis for positions on the wire (32 = exact floats).
    #[arg(long, default_value = "16", value_parser = ["32", "16", "8"])]
    quantization: String,
    /// Send frames uncompressed (lz4 by default).
    #[arg(long)]
    no_compression: bool,
    /// Folder of the browser client build (`ferromol_webclient.js` and `.wasm`, made by
    /// `crates/webclient/build.sh`); default: `target/webclient/pkg` beside this binary.
    #[arg(long, value_name = "DIR", env = "FERROMOL_WEB_ASSETS")]
    assets: Option<PathBuf>,
    /// Largest message a client may send, in bytes.
    #[arg(long, default_value_t = 1 << 20)]
    max_client_message: usize,
    /// Lift the Lua sandbox for the project and for console code.
    #[arg(long)]
    allow_unsafe_lua: bool,
}

/// Serves until interrupted.
pub fn run(args: ServeArgs) -> CmdResult {
    let quantization = match args.quantization.as_str() {
        "32" => Quantization::Float32,
        "8" => Quantization::Bits8,
        _ => Quantization::Bits16,
    };
    let options = EncodeOptions {
        quantization,
        compression: if args.no_compression {
            Compression::None
        } else {
            Compression::Lz4
        },
    };
    let cfg = ferromol_web::ServeConfig {
        bind: args.bind,
        token: args.token.clone(),
        max_client_message: args.max_client_message,
        assets: args.assets.clone().or_else(default_assets),
    };
    if cfg.assets.is_none() {
        tracing::warn!(
            "no browser client build found (run crates/webclient/build.sh or pass --assets); \
             the page will only report the stream"
        );
    }
    // Refuse an unauthenticated public bind before loading anything.
    ferromol_web::server::check_config(&cfg)?;
    let render_args = crate::cmd_render::defaults_for(&args.input, args.allow_unsafe_lua);
    let input = args.input.clone();
    let session = ferromol_web::start(
        Box::new(move || crate::cmd_render::host_for(&render_args).map_err(|e| format!("{e:#}"))),
        options,
    )
    .map_err(|e| anyhow!(e))
    .with_context(|| format!("{}", input.display()))?;
    let runtime = tokio::runtime::Runtime::new().context("cannot start the async runtime")?;
    runtime.block_on(ferromol_web::serve(session, cfg, |addr| {
        let token = args
            .token
            .as_deref()
            .map(|t| format!("?token={t}"))
            .unwrap_or_default();
        eprintln!(
            "ferromol: serving {} on http://{addr}/{token}",
            args.input.display()
        );
    }))?;
    Ok(())
}

/// `target/webclient/pkg` when this binary runs from `target/<profile>/`.
fn default_assets() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?.parent()?.join("webclient/pkg");
    dir.join("ferromol_webclient.js").is_file().then_some(dir)
}
