//! `ferromol console`: sends Lua to a running `ferromol serve` and prints the answers
//! (MegaMol's remote console, over the authenticated WebSocket).

use crate::failure::{CmdResult, Failure};
use anyhow::{anyhow, Context as _};
use std::io::BufRead;
use std::path::PathBuf;

/// Arguments of `ferromol console`.
#[derive(clap::Args)]
pub struct ConsoleArgs {
    /// The server's WebSocket URL.
    #[arg(long, default_value = "ws://127.0.0.1:8080/ws")]
    connect: String,
    /// The server's token.
    #[arg(long, env = "FERROMOL_TOKEN")]
    token: Option<String>,
    /// Lua code to run (repeatable, run in order).
    #[arg(short = 'e', long = "exec", value_name = "CODE")]
    exec: Vec<String>,
    /// Lua script to run (repeatable, after every -e).
    #[arg(short = 's', long = "script", value_name = "FILE")]
    scripts: Vec<PathBuf>,
}

/// Runs each chunk; without -e or -s, reads chunks line by line from stdin.
pub fn run(args: ConsoleArgs) -> CmdResult {
    let runtime = tokio::runtime::Runtime::new().context("cannot start the async runtime")?;
    let send = |code: &str| -> Result<String, Failure> {
        runtime
            .block_on(ferromol_web::run_console(
                &args.connect,
                args.token.as_deref(),
                code,
            ))
            .map_err(|e| Failure::User(anyhow!(e)))
    };
    let mut chunks: Vec<String> = args.exec.clone();
    for s in &args.scripts {
        chunks.push(std::fs::read_to_string(s).with_context(|| format!("{}", s.display()))?);
    }
    if chunks.is_empty() {
        for line in std::io::stdin().lock().lines() {
            let line = line.context("reading stdin")?;
            if line.trim().is_empty() {
                continue;
            }
            // Interactive use: report the error and go on with the next line.
            match send(&line) {
                Ok(out) if !out.is_empty() => println!("{out}"),
                Ok(_) => {}
                Err(Failure::User(e)) | Err(Failure::Internal(e)) => eprintln!("error: {e:#}"),
            }
        }
        return Ok(());
    }
    for code in chunks {
        let out = send(&code)?;
        if !out.is_empty() {
            println!("{out}");
        }
    }
    Ok(())
}
