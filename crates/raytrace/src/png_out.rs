//! Streaming PNG output: bands of rows go to the encoder as they finish, so a 16k × 16k
//! render never holds its whole framebuffer.

use crate::options::RenderOptions;
use crate::render::{render_bands, Progress};
use crate::tracer::Tracer;
use std::path::Path;

/// Keyword of the text chunk holding the project (the raster engine's `PROJECT_KEYWORD`).
pub const PROJECT_KEYWORD: &str = "ferromol project";

fn io_err(e: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// Renders `tracer`'s scene at `width × height` straight into an 8-bit RGBA PNG at `path`;
/// `project_text` goes into a `tEXt` chunk (`iTXt` when not Latin-1) under
/// [`PROJECT_KEYWORD`].
pub fn render_to_png(
    tracer: &Tracer,
    width: u32,
    height: u32,
    opts: &RenderOptions,
    path: &Path,
    project_text: Option<&str>,
    progress: Progress,
) -> std::io::Result<()> {
    let file = std::fs::File::create(path)?;
    let w = std::io::BufWriter::with_capacity(1 << 20, file);
    let mut enc = png::Encoder::new(w, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    if let Some(text) = project_text {
        if text.chars().all(|c| (c as u32) < 256) {
            enc.add_text_chunk(PROJECT_KEYWORD.into(), text.into())
                .map_err(io_err)?;
        } else {
            enc.add_itxt_chunk(PROJECT_KEYWORD.into(), text.into())
                .map_err(io_err)?;
        }
    }
    let mut writer = enc.write_header().map_err(io_err)?;
    {
        let mut stream = writer.stream_writer().map_err(io_err)?;
        render_bands(tracer, width, height, opts, progress, |_, band| {
            std::io::Write::write_all(&mut stream, &band)
        })?;
        stream.finish().map_err(io_err)?;
    }
    writer.finish().map_err(io_err)
}

/// Builds a [`Tracer`] for `scene` and streams its render to a PNG (see [`render_to_png`]).
pub fn render_scene_to_png(
    scene: &ferromol_data::scene::Scene,
    width: u32,
    height: u32,
    opts: &RenderOptions,
    path: &Path,
    project_text: Option<&str>,
) -> std::io::Result<()> {
    render_to_png(
        &Tracer::new(scene),
        width,
        height,
        opts,
        path,
        project_text,
        None,
    )
}
