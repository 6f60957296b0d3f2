//! ferromol's interactive viewer: winit + egui over the module graph, drawing through
//! `ferromol-render` (MegaMol's ImGui frontend and Mol*'s controls as the models).
//!
//! The state ([`ViewerApp`]) is independent of the window system: the winit shell ([`run`])
//! and headless egui_kittest tests drive the same UI code. Heavy work never runs on the UI
//! thread: a graph thread applies queued [`ferromol_core::Command`]s (the ones Lua issues)
//! and pulls scenes — loading files, computing surfaces, streaming trajectory frames — while
//! a render thread draws the newest scene with the newest camera and answers picks. In the
//! window the render thread draws on egui-wgpu's own device into a texture egui samples (a
//! GPU copy, no readback); headless (tests without a shared device) frames are read back as
//! images. Hover and selection are drawn by the renderer's marking pass (mark buffers only,
//! never a scene rebuild).

pub mod app;
pub mod camera;
pub mod console;
pub mod engine;
pub mod log;
pub mod recent;
pub mod selection;
mod shell;
pub mod snapshot;
pub mod ui;
pub mod undo;

pub use app::{ViewerApp, ViewerOptions};
pub use engine::graph_thread::Opener;
pub use shell::{run, ViewerError};

use ferromol_core::Graph;

/// The first view module of a graph, by name.
pub fn view_name(graph: &Graph) -> Option<String> {
    graph
        .module_ids()
        .find(|id| graph.info(*id).is_view)
        .map(|id| graph.name(id).to_string())
}
