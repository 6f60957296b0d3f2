//! Whoever can render frames for a script: the headless default refuses politely.

use ferromol_core::Graph;
use std::path::Path;

/// Answers the frame functions of the Lua API for the running program.
pub trait Frontend {
    /// Renders the next frame of every view (`mmRenderNextFrame`).
    fn render_next_frame(&mut self, graph: &mut Graph) -> Result<(), String>;
    /// Renders and writes a PNG embedding `project` (`mmScreenshot`).
    fn screenshot(&mut self, graph: &mut Graph, path: &Path, project: &str) -> Result<(), String>;
    /// Sets the size of the frames views render (`mmSetFramebufferSize`).
    fn set_framebuffer_size(&mut self, width: u32, height: u32) -> Result<(), String>;
}

/// The frontend when no renderer is available.
pub struct Headless;

const NO_VIEW: &str = "no view can render yet: ferromol has no renderer in this build";

impl Frontend for Headless {
    fn render_next_frame(&mut self, _graph: &mut Graph) -> Result<(), String> {
        Err(NO_VIEW.into())
    }

    fn screenshot(
        &mut self,
        _graph: &mut Graph,
        _path: &Path,
        _project: &str,
    ) -> Result<(), String> {
        Err(NO_VIEW.into())
    }

    fn set_framebuffer_size(&mut self, _width: u32, _height: u32) -> Result<(), String> {
        Err(NO_VIEW.into())
    }
}
