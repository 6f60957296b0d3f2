//! What the UI knows of the graph: a copy published by the graph thread after every change, so
//! the UI never waits on a module lock while a pull runs.

use ferromol_core::{Graph, ModuleInfo, ParamSpec, ParamValue};
use ferromol_data::Structure;
use std::sync::Arc;

/// One parameter as the panel shows it.
#[derive(Debug, Clone)]
pub struct ParamSnap {
    /// Full path `::module::group::name`.
    pub path: String,
    /// Declaration (type, bounds, default, hints).
    pub spec: ParamSpec,
    /// Current value.
    pub value: ParamValue,
    /// Whether the value equals the default.
    pub is_default: bool,
}

/// One module instance.
#[derive(Debug, Clone)]
pub struct ModuleSnap {
    /// Instance name without `::`.
    pub name: String,
    /// Type information (slots, parameter specs).
    pub info: Arc<ModuleInfo>,
    /// Parameters in declaration order.
    pub params: Vec<ParamSnap>,
}

/// One call between two slots, named by paths.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CallSnap {
    /// Call type name.
    pub call: String,
    /// Caller module name and slot index.
    pub caller: (String, usize),
    /// Callee module name and slot index.
    pub callee: (String, usize),
}

/// A copy of the graph's structure and parameter values.
#[derive(Debug, Clone, Default)]
pub struct GraphSnapshot {
    /// Modules in creation order.
    pub modules: Vec<ModuleSnap>,
    /// Calls in creation order.
    pub calls: Vec<CallSnap>,
    /// Every registered module type (for "add module").
    pub module_types: Vec<Arc<ModuleInfo>>,
    /// Incremented with every published snapshot.
    pub generation: u64,
}

impl GraphSnapshot {
    /// Copies what the UI needs out of `graph`.
    pub fn of(graph: &Graph, generation: u64) -> GraphSnapshot {
        let modules = graph
            .module_ids()
            .map(|id| {
                let name = graph.name(id).to_string();
                let params = graph
                    .params(id)
                    .into_iter()
                    .map(|(spec, value, is_default)| ParamSnap {
                        path: format!("::{name}::{}", spec.name),
                        spec,
                        value,
                        is_default,
                    })
                    .collect();
                ModuleSnap {
                    info: Arc::clone(graph.info(id)),
                    name,
                    params,
                }
            })
            .collect();
        let calls = graph
            .calls()
            .iter()
            .map(|c| CallSnap {
                call: c.call.to_string(),
                caller: (graph.name(c.caller.0).to_string(), c.caller.1),
                callee: (graph.name(c.callee.0).to_string(), c.callee.1),
            })
            .collect();
        GraphSnapshot {
            modules,
            calls,
            module_types: graph.registry().modules().to_vec(),
            generation,
        }
    }

    /// A module by name (case-insensitive, as the graph matches).
    pub fn module(&self, name: &str) -> Option<&ModuleSnap> {
        let n = name.strip_prefix("::").unwrap_or(name);
        self.modules.iter().find(|m| m.name.eq_ignore_ascii_case(n))
    }

    /// A parameter by full path.
    pub fn param(&self, path: &str) -> Option<&ParamSnap> {
        self.modules
            .iter()
            .flat_map(|m| &m.params)
            .find(|p| p.path.eq_ignore_ascii_case(path))
    }

    /// The first view module's name.
    pub fn first_view(&self) -> Option<&str> {
        self.modules
            .iter()
            .find(|m| m.info.is_view)
            .map(|m| m.name.as_str())
    }
}

/// The molecule the viewer picks from and lists in the sequence panel: the first loader's
/// structure at the shown frame.
#[derive(Debug, Clone)]
pub struct PickSource {
    /// The structure.
    pub structure: Arc<Structure>,
    /// The module it came from.
    pub module: String,
}
