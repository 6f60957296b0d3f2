//! Terminal progress bars for long renders (feature `progress`, via indicatif).

use crate::options::RenderOptions;
use crate::render::Image;
use crate::tracer::Tracer;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;

/// A bar counting the tiles of a `width × height` render with `opts`.
pub fn tile_bar(width: u32, height: u32, opts: &RenderOptions) -> ProgressBar {
    let t = opts.tile_size.max(1);
    let bar = ProgressBar::new((width.div_ceil(t) * height.div_ceil(t)) as u64);
    if let Ok(style) =
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} tiles, eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// [`Tracer::render`] with a progress bar on the terminal.
pub fn render_with_bar(tracer: &Tracer, width: u32, height: u32, opts: &RenderOptions) -> Image {
    let bar = tile_bar(width, height, opts);
    let cb = |done: usize, _total: usize| bar.set_position(done as u64);
    let img = tracer.render(width, height, opts, Some(&cb));
    bar.finish();
    img
}

/// [`crate::render_to_png`] with a progress bar on the terminal.
pub fn render_to_png_with_bar(
    tracer: &Tracer,
    width: u32,
    height: u32,
    opts: &RenderOptions,
    path: &Path,
    project_text: Option<&str>,
) -> std::io::Result<()> {
    let bar = tile_bar(width, height, opts);
    let cb = |done: usize, _total: usize| bar.set_position(done as u64);
    let r = crate::render_to_png(tracer, width, height, opts, path, project_text, Some(&cb));
    bar.finish();
    r
}
