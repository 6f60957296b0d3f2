//! Counts geometry builds per module instance, so tests can prove that restyling reuses
//! geometry and that a selection change rebuilds only the representation it belongs to.

use std::collections::HashMap;
use std::sync::Mutex;

static BUILDS: Mutex<Option<HashMap<String, usize>>> = Mutex::new(None);

/// Counts one geometry build of the named module instance.
pub(crate) fn count_build(module: &str) {
    let mut g = BUILDS.lock().unwrap_or_else(|e| e.into_inner());
    *g.get_or_insert_with(HashMap::new)
        .entry(module.to_string())
        .or_default() += 1;
}

/// How often the representation module named `module` (e.g. `repr`) built its geometry in
/// this process. Names are shared by every graph, so tests use unique names.
pub fn geometry_builds(module: &str) -> usize {
    let g = BUILDS.lock().unwrap_or_else(|e| e.into_inner());
    g.as_ref()
        .and_then(|m| m.get(module.trim_start_matches("::")).copied())
        .unwrap_or(0)
}
