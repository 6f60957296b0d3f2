//! `ferromol render` options for labels and assemblies, and the graph edits they make:
//! an `Assembly` module between the loader and everything that reads it, a `Labels`
//! renderer chained in front of the view's objects.

use anyhow::{anyhow, bail};
use ferromol_core::{Command, Graph};

/// Label and assembly arguments (flattened into `ferromol render`).
#[derive(clap::Args, Debug, Default, Clone)]
pub struct SceneExtrasArgs {
    /// Text labels: `atom`, `residue` or `chain`, optionally with an atom selection after a
    /// colon (`residue:resname HIS`).
    #[arg(long, value_name = "LEVEL[:SELECTION]")]
    pub labels: Option<String>,
    /// Label text height in pixels.
    #[arg(long, value_name = "PX", default_value_t = 16.0)]
    pub label_size: f32,
    /// Draw a biological assembly or crystal symmetry (mmCIF): an assembly id (`1`), `asym`,
    /// `unitcell`, `supercell` or `symmetry:RADIUS` (copies within RADIUS Å).
    #[arg(long, value_name = "ID")]
    pub assembly: Option<String>,
    /// Colour each assembly copy by its operator.
    #[arg(long)]
    pub color_by_operator: bool,
}

fn apply(g: &mut Graph, cmd: Command) -> anyhow::Result<()> {
    g.apply(cmd).map(|_| ()).map_err(|e| anyhow!(e))
}

fn create(g: &mut Graph, ty: &str, name: &str) -> anyhow::Result<()> {
    apply(
        g,
        Command::CreateModule {
            type_name: ty.into(),
            name: name.into(),
        },
    )
}

fn connect(g: &mut Graph, call: &str, caller: &str, callee: &str) -> anyhow::Result<()> {
    apply(
        g,
        Command::Connect {
            call: call.into(),
            caller: caller.into(),
            callee: callee.into(),
        },
    )
}

fn set(g: &mut Graph, path: &str, value: &str) -> anyhow::Result<()> {
    apply(
        g,
        Command::SetParam {
            path: path.into(),
            value: value.into(),
        },
    )
}

/// Callers connected to the callee slot `callee` (`::module::slot`).
fn callers_of(g: &Graph, callee: &str) -> Vec<(String, String)> {
    g.calls()
        .iter()
        .filter(|c| g.callee_path(c.callee).eq_ignore_ascii_case(callee))
        .map(|c| (c.call.to_string(), g.caller_path(c.caller)))
        .collect()
}

/// Puts an `Assembly` module named `assembly` between `source` (a structure output) and
/// every module reading it; returns the new source.
pub fn insert_assembly(
    g: &mut Graph,
    source: &str,
    id: &str,
    by_operator: bool,
) -> anyhow::Result<String> {
    let readers = callers_of(g, source);
    for (_, caller) in &readers {
        apply(
            g,
            Command::Disconnect {
                caller: caller.clone(),
                callee: source.into(),
            },
        )?;
    }
    create(g, "Assembly", "assembly")?;
    connect(g, "StructureCall", "::assembly::input", source)?;
    set(g, "::assembly::id", id)?;
    if by_operator {
        set(g, "::assembly::color", "operator")?;
    }
    for (call, caller) in &readers {
        connect(g, call, caller, "::assembly::output")?;
    }
    Ok("::assembly::output".into())
}

/// Adds a `Labels` renderer named `labels` reading `source` for `spec` (`LEVEL[:SELECTION]`)
/// and chains it in front of what `view_input` (a scene caller, e.g. `::view::objects`)
/// showed.
pub fn add_labels(
    g: &mut Graph,
    source: &str,
    spec: &str,
    size_px: f32,
    view_input: &str,
) -> anyhow::Result<()> {
    let (level, selection) = spec.split_once(':').unwrap_or((spec, "all"));
    if !ferromol_modules::LABEL_LEVELS.contains(&level) {
        bail!("--labels {spec}: the level must be atom, residue or chain");
    }
    create(g, "Labels", "labels")?;
    connect(g, "StructureCall", "::labels::input", source)?;
    set(g, "::labels::level", level)?;
    set(g, "::labels::selection", selection)?;
    set(g, "::labels::units", "pixels")?;
    set(g, "::labels::size", &size_px.to_string())?;
    let shown: Vec<String> = g
        .calls()
        .iter()
        .filter(|c| g.caller_path(c.caller).eq_ignore_ascii_case(view_input))
        .map(|c| g.callee_path(c.callee))
        .collect();
    for callee in &shown {
        apply(
            g,
            Command::Disconnect {
                caller: view_input.into(),
                callee: callee.clone(),
            },
        )?;
        connect(g, "SceneCall", "::labels::chain", callee)?;
    }
    connect(g, "SceneCall", view_input, "::labels::objects")
}

impl SceneExtrasArgs {
    /// Edits the graph a structure file gets (`::loader`, `::view`) for these options.
    pub fn apply(&self, g: &mut Graph) -> anyhow::Result<()> {
        let mut source = "::loader::output".to_string();
        if let Some(id) = &self.assembly {
            source = insert_assembly(g, &source, id, self.color_by_operator)?;
        }
        if let Some(spec) = &self.labels {
            add_labels(g, &source, spec, self.label_size, "::view::objects")?;
        }
        Ok(())
    }
}
