//! Lua project files and scripting for ferromol, with MegaMol's function names.
//!
//! A [`ScriptHost`] owns a [`Graph`] and a sandboxed Lua 5.4 state whose `mm*` functions edit
//! the graph through [`ferromol_core::Command`]s. Scripts run on the thread that owns the graph,
//! between frames, so they never race evaluation.

mod api;
mod error;
mod frontend;
mod sandbox;

pub use error::ScriptError;
pub use frontend::{Frontend, Headless};

use ferromol_core::Graph;
use mlua::Lua;
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// How much a script may do beyond editing the graph.
#[derive(Debug, Clone, Default)]
pub struct ScriptOptions {
    /// Lift the sandbox: `os`, `io`, native `require`, files anywhere (`--allow-unsafe-lua`).
    pub allow_unsafe: bool,
}

/// State shared between the host and the Lua functions.
pub(crate) struct HostState {
    pub(crate) graph: Graph,
    pub(crate) frontend: Box<dyn Frontend>,
    pub(crate) quit: bool,
    /// Folders of the project files being run, innermost last; the sandbox confines file
    /// access to the outermost one.
    pub(crate) dirs: Vec<PathBuf>,
    pub(crate) allow_unsafe: bool,
}

/// A Lua state bound to a graph.
pub struct ScriptHost {
    lua: Lua,
    state: Rc<RefCell<HostState>>,
}

impl ScriptHost {
    /// A host over `graph` with the headless frontend (no view can render).
    pub fn new(graph: Graph, options: ScriptOptions) -> Result<Self, ScriptError> {
        let lua = if options.allow_unsafe {
            // SAFETY: the user asked for full Lua with native modules (`--allow-unsafe-lua`).
            unsafe { Lua::unsafe_new() }
        } else {
            Lua::new()
        };
        let state = Rc::new(RefCell::new(HostState {
            graph,
            frontend: Box::new(Headless),
            quit: false,
            dirs: Vec::new(),
            allow_unsafe: options.allow_unsafe,
        }));
        if !options.allow_unsafe {
            sandbox::apply(&lua, &state).map_err(ScriptError::setup)?;
        }
        api::install(&lua, &state).map_err(ScriptError::setup)?;
        Ok(ScriptHost { lua, state })
    }

    /// Replaces the frontend that answers `mmRenderNextFrame`, `mmScreenshot` and friends.
    pub fn set_frontend(&self, frontend: Box<dyn Frontend>) {
        self.state.borrow_mut().frontend = frontend;
    }

    /// Runs a Lua project file. Errors name the file and the line.
    pub fn run_file(&self, path: &Path) -> Result<(), ScriptError> {
        api::run_file(&self.lua, &self.state, path)
    }

    /// Runs project text as though it were the file `path` (a project embedded in a PNG).
    pub fn run_source(&self, text: &str, path: &Path) -> Result<(), ScriptError> {
        api::run_source(&self.lua, &self.state, text, path)
    }

    /// Runs Lua code given on a command line or over the network; returns what it returned,
    /// rendered as text (empty when nothing).
    pub fn run_code(&self, code: &str, chunk_name: &str) -> Result<String, ScriptError> {
        api::run_code(&self.lua, &self.state, code, chunk_name)
    }

    /// Whether the script called `mmQuit()`.
    pub fn quit_requested(&self) -> bool {
        self.state.borrow().quit
    }

    /// Runs `f` with the graph (e.g. to pull from it or write it out).
    pub fn with_graph<R>(&self, f: impl FnOnce(&mut Graph) -> R) -> R {
        f(&mut self.state.borrow_mut().graph)
    }

    /// The graph as a Lua project.
    pub fn project_text(&self) -> String {
        self.state.borrow().graph.to_lua()
    }
}
