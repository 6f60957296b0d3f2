//! `ferromol`: the command-line frontend. Every subcommand is a thin shell over the libraries.

mod args_effects;
mod args_transparency;
mod cmd_console;
mod cmd_convert;
mod cmd_info;
mod cmd_modules;
mod cmd_render;
mod cmd_run;
mod cmd_serve;
mod cmd_surface;
mod cmd_view;
mod failure;
mod frontend;
mod graph_edit;
mod project;
mod repr_args;
mod restyle;
mod scene_args;

use clap::{Parser, Subcommand};
use failure::Failure;
use std::process::ExitCode;

/// ferromol — interactive and headless visualization of large molecular and particle data.
#[derive(Parser)]
#[command(name = "ferromol", version, about, long_about = None, propagate_version = true)]
struct Cli {
    /// More log output on stderr (-v info, -vv debug, -vvv trace).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    /// Only errors on stderr.
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a structure, particle file or Lua project to a PNG (the project is embedded).
    Render(Box<cmd_render::RenderArgs>),
    /// Run a Lua project headless (graph edits, parameter changes, pulls, screenshots).
    Run(cmd_run::RunArgs),
    /// List every module and call type with slots and parameters.
    Modules(cmd_modules::ModulesArgs),
    /// Describe a file: format, atoms, residues, chains, models, frames, bonds, box, bounds.
    Info(cmd_info::InfoArgs),
    /// Convert between formats, optionally keeping a selection and a range of frames.
    Convert(cmd_convert::ConvertArgs),
    /// Compute a molecular surface and write it as a mesh (PLY, OBJ, STL, GLB).
    Surface(cmd_surface::SurfaceArgs),
    /// Serve a file or project to browsers over a WebSocket (scene streaming, shared camera).
    Serve(cmd_serve::ServeArgs),
    /// Send Lua to a running `ferromol serve` (remote console).
    Console(cmd_console::ConsoleArgs),
    /// Open the interactive viewer on a file, a Lua project or a ferromol PNG.
    View(cmd_view::ViewArgs),
}

fn init_logging(verbose: u8, quiet: bool) {
    let level = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        (false, 2) => "debug",
        _ => "trace",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_env("FERROMOL_LOG")
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .init();
}

/// Vulkan's window-system layers complain on stderr when `XDG_RUNTIME_DIR` is unset, as on
/// headless servers; give them a private directory so the output stays clean.
fn quiet_vulkan_loader() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir = std::env::temp_dir().join("ferromol-xdg-runtime");
        if std::fs::create_dir_all(&dir).is_ok() {
            // Set before any thread exists, so no other thread reads the environment meanwhile.
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
    }
}

fn main() -> ExitCode {
    quiet_vulkan_loader();
    // Usage errors are the user's to fix: exit 1 (clap's own default would be 2, our "bug" code).
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 1 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    init_logging(cli.verbose, cli.quiet);
    std::panic::set_hook(Box::new(|info| {
        eprintln!("ferromol: internal error: {info}");
        eprintln!("this is a bug in ferromol; please report it with the command that caused it");
    }));
    let outcome = std::panic::catch_unwind(|| match cli.command {
        Command::Render(args) => cmd_render::run(*args),
        Command::Run(args) => cmd_run::run(args),
        Command::Modules(args) => cmd_modules::run(args),
        Command::Info(args) => cmd_info::run(args),
        Command::Convert(args) => cmd_convert::run(args),
        Command::Surface(args) => cmd_surface::run(args),
        Command::Serve(args) => cmd_serve::run(args),
        Command::Console(args) => cmd_console::run(args),
        Command::View(args) => cmd_view::run(args),
    });
    match outcome {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(Failure::User(e))) => {
            eprintln!("ferromol: {}", one_line(&e));
            ExitCode::from(1)
        }
        Ok(Err(Failure::Internal(e))) => {
            eprintln!("ferromol: internal error: {e:#}");
            ExitCode::from(2)
        }
        Err(_) => ExitCode::from(2),
    }
}

/// The error and its causes on one line, as users of command-line tools expect.
fn one_line(e: &anyhow::Error) -> String {
    format!("{e:#}").replace('\n', " ")
}
