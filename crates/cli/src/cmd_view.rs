//! `ferromol view FILE|PROJECT.lua|IMAGE.png`: the interactive viewer, opening files with the
//! same default preset and project runner as `ferromol render`.

use crate::failure::{CmdResult, Failure};
use crate::frontend::HeadlessFrontend;
use anyhow::anyhow;
use ferromol_core::Graph;
use ferromol_script::{ScriptHost, ScriptOptions};
use ferromol_viewer::{Opener, ViewerOptions};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Arguments of `ferromol view`.
#[derive(clap::Args)]
pub struct ViewArgs {
    /// A structure or particle file (any supported format), a Lua project, or a PNG ferromol
    /// wrote (its embedded project is restored). More can be opened or dropped later.
    input: Option<PathBuf>,
    /// The folder F2 screenshots are written to.
    #[arg(long, value_name = "DIR", default_value = ".")]
    screenshot_dir: PathBuf,
    /// Lift the Lua sandbox for projects and console code.
    #[arg(long)]
    allow_unsafe_lua: bool,
    /// Accept `ferromol console --connect ws://ADDR/ws` here: Lua runs between frames in the
    /// viewer's sandbox. Anything but loopback requires --token.
    #[arg(long, value_name = "ADDR")]
    console: Option<std::net::SocketAddr>,
    /// Secret every console connection must present (a Bearer header or `?token=`).
    #[arg(long, env = "FERROMOL_TOKEN", requires = "console")]
    token: Option<String>,
}

/// The graph for a file the viewer opens: a project runs (Lua or embedded in a PNG), any other
/// file gets the default preset (Mol*'s: cartoon, ligands as ball-and-stick, no water).
fn open_graph(path: &Path, allow_unsafe: bool) -> anyhow::Result<Graph> {
    if crate::project::is_project(path) {
        let g = Graph::new(Arc::new(ferromol_modules::registry()));
        let host = ScriptHost::new(g, ScriptOptions { allow_unsafe })?;
        host.set_frontend(Box::new(HeadlessFrontend::default()));
        crate::project::run_project(&host, path)?;
        Ok(host.with_graph(|g| std::mem::replace(g, Graph::new(Arc::clone(g.registry())))))
    } else {
        crate::cmd_render::graph_for_file(&crate::cmd_render::defaults_for(path, allow_unsafe))
    }
}

/// Opens the window and runs until it is closed.
pub fn run(args: ViewArgs) -> CmdResult {
    if let Some(p) = &args.input {
        if !p.exists() {
            return Err(Failure::User(anyhow!("{}: no such file", p.display())));
        }
    }
    let console = args.console.map(|bind| ferromol_web::ServeConfig {
        bind,
        token: args.token.clone(),
        ..ferromol_web::ServeConfig::default()
    });
    if let Some(cfg) = &console {
        // Refuse an unauthenticated public console before opening a window.
        ferromol_web::server::check_config(cfg).map_err(|e| Failure::User(anyhow!(e)))?;
    }
    let allow = args.allow_unsafe_lua;
    let opener: Opener =
        Arc::new(move |path: &Path| open_graph(path, allow).map_err(|e| format!("{e:#}")));
    let mut options = ViewerOptions::new(opener);
    options.open = args.input;
    options.screenshot_dir = args.screenshot_dir;
    options.recent_file = ferromol_viewer::recent::default_file();
    options.allow_unsafe_lua = allow;
    options.console = console;
    ferromol_viewer::run(options).map_err(|e| Failure::User(anyhow!(e)))
}
