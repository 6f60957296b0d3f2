//! `ferromol run PROJECT.lua`: a Lua project, headless.

use crate::failure::CmdResult;
use anyhow::Context as _;
use ferromol_core::Graph;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::path::PathBuf;
use std::sync::Arc;

/// Arguments of `ferromol run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The Lua project file (or a PNG that ferromol rendered: its embedded project).
    project: PathBuf,
    /// Lua code to run after the project (repeatable); results are printed.
    #[arg(short = 'e', long = "execute", value_name = "CODE")]
    execute: Vec<String>,
    /// Write the resulting graph as a Lua project file.
    #[arg(long, value_name = "OUT.lua")]
    save_project: Option<PathBuf>,
    /// Lift the Lua sandbox (os, io, native modules, files outside the project folder).
    #[arg(long)]
    allow_unsafe_lua: bool,
}

/// Runs the project, then the `-e` snippets, then saves the graph if asked.
pub fn run(args: RunArgs) -> CmdResult {
    let graph = Graph::new(Arc::new(ferromol_modules::registry()));
    let host = ScriptHost::new(
        graph,
        ScriptOptions {
            allow_unsafe: args.allow_unsafe_lua,
        },
    )?;
    host.set_frontend(Box::new(crate::frontend::HeadlessFrontend::default()));
    tracing::info!(project = %args.project.display(), "running project");
    crate::project::run_project(&host, &args.project)?;
    for (i, code) in args.execute.iter().enumerate() {
        if host.quit_requested() {
            break;
        }
        let out = host.run_code(code, &format!("-e #{}", i + 1))?;
        if !out.is_empty() {
            println!("{out}");
        }
    }
    if let Some(out) = &args.save_project {
        std::fs::write(out, host.project_text())
            .with_context(|| format!("writing {}", out.display()))?;
    }
    Ok(())
}
