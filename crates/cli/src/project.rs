//! Running a project from a Lua file or from the PNG it once rendered (MegaMol's convention).

use anyhow::anyhow;
use ferromol_script::ScriptHost;
use std::path::Path;

/// Whether `path` names something `run_project` accepts (a `.lua` file or a `.png` image).
pub fn is_project(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("lua") || e.eq_ignore_ascii_case("png"))
}

/// Runs a Lua project, or the project a ferromol PNG embeds.
pub fn run_project(host: &ScriptHost, path: &Path) -> anyhow::Result<()> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        let text = ferromol_render::read_png_project(path).ok_or_else(|| {
            anyhow!(
                "{}: the image holds no ferromol project (no `ferromol project` text chunk)",
                path.display()
            )
        })?;
        host.run_source(&text, path)?;
    } else {
        host.run_file(path)?;
    }
    Ok(())
}
