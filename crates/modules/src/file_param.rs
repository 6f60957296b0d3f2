//! What every loader does with its file parameter: insist it is set, and notice edits on disk.

use ferromol_core::{Context, ModuleError, Param};
use std::path::PathBuf;

/// The path a file parameter names, or an error telling the user which parameter to set.
pub(crate) fn required_path(
    ctx: &Context,
    p: &Param<String>,
    name: &str,
) -> Result<PathBuf, ModuleError> {
    let v = ctx.param(p);
    if v.is_empty() {
        return Err(ctx.error(format!(
            "no file set: set `::{}::{name}`",
            ctx.module_name()
        )));
    }
    Ok(PathBuf::from(v))
}

/// Size and modification time of a file, so a cache key changes when the file is rewritten.
pub(crate) fn stamp(path: &std::path::Path) -> Option<(u64, Option<std::time::SystemTime>)> {
    std::fs::metadata(path)
        .ok()
        .map(|m| (m.len(), m.modified().ok()))
}
