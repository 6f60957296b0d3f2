//! Graph edits the CLI's commands make while building a default graph, as queued commands
//! like a Lua project's.

use anyhow::anyhow;
use ferromol_core::{Command, Graph};

/// Applies one graph command, as a project would.
pub(crate) fn apply(graph: &mut Graph, cmd: Command) -> anyhow::Result<()> {
    graph.apply(cmd).map(|_| ()).map_err(|e| anyhow!(e))
}

/// Sets a parameter (`::module::param`) from its string form.
pub(crate) fn set(graph: &mut Graph, path: &str, value: &str) -> anyhow::Result<()> {
    apply(
        graph,
        Command::SetParam {
            path: path.into(),
            value: value.into(),
        },
    )
}

/// Connects a caller slot to a callee slot with a call of type `call`.
pub(crate) fn connect(
    graph: &mut Graph,
    call: &str,
    caller: &str,
    callee: &str,
) -> anyhow::Result<()> {
    apply(
        graph,
        Command::Connect {
            call: call.into(),
            caller: caller.into(),
            callee: callee.into(),
        },
    )
}

/// Creates a module of type `ty` named `name`.
pub(crate) fn create(graph: &mut Graph, ty: &str, name: &str) -> anyhow::Result<()> {
    apply(
        graph,
        Command::CreateModule {
            type_name: ty.into(),
            name: name.into(),
        },
    )
}
