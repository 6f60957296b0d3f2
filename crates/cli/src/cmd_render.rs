//! `ferromol render INPUT -o OUT.png`: the main job — a file or a Lua project to an image.

use crate::failure::{CmdResult, Failure};
use crate::frontend::{views, HeadlessFrontend};
use anyhow::{anyhow, Context as _};
use ferromol_core::{Command, Graph};
use ferromol_io::Format;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::path::PathBuf;
use std::sync::Arc;

/// Arguments of `ferromol render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// A structure or particle file (any supported format), a Lua project, or a PNG ferromol
    /// rendered (its embedded project is rendered again).
    input: PathBuf,
    /// The PNG to write (it embeds the project that made it).
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Image width in pixels.
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels.
    #[arg(long)]
    height: Option<u32>,
    /// Representation of structures.
    /// `default` is Mol*'s preset: cartoon for polymers, ball-and-stick for ligands, no water.
    #[arg(
        long,
        value_parser = ["default", "cartoon", "spacefill", "ball-and-stick", "gaussian-surface"],
        default_value = "default"
    )]
    repr: String,
    /// Colour theme of structures: auto (Mol*-like), element, chain, uniform.
    #[arg(long, value_parser = ["auto", "element", "chain", "uniform"])]
    color: Option<String>,
    /// Rendering engine.
    #[arg(long, value_parser = ["auto", "gpu", "cpu"], default_value = "auto")]
    engine: String,
    /// Ambient-occlusion samples per hit (CPU engine).
    #[arg(long, value_name = "SAMPLES")]
    ao: Option<u32>,
    /// Shadows from the lights (CPU engine): hard, or soft (a sampled disc light).
    #[arg(long, value_name = "KIND", num_args = 0..=1, default_missing_value = "hard",
          value_parser = ["off", "hard", "soft"])]
    shadows: Option<String>,
    /// Samples per pixel: jittered frames averaged on the GPU (temporal multisampling: 8 gives
    /// smooth edges), jittered rays on the CPU.
    #[arg(long, value_name = "N")]
    samples: Option<u32>,
    /// Background colour (#RRGGBB, #RRGGBBAA, r;g;b or a name).
    #[arg(long, value_name = "COLOR")]
    background: Option<String>,
    /// Turn screen-space ambient occlusion off (on by default, like Mol*).
    #[arg(long)]
    no_ssao: bool,
    /// Draw black outlines at depth edges.
    #[arg(long)]
    outline: bool,
    /// Turn FXAA antialiasing off.
    #[arg(long)]
    no_antialias: bool,
    /// Lift the Lua sandbox for project inputs.
    #[arg(long)]
    allow_unsafe_lua: bool,
}

fn apply(graph: &mut Graph, cmd: Command) -> anyhow::Result<()> {
    graph.apply(cmd).map(|_| ()).map_err(|e| anyhow!(e))
}

fn set(graph: &mut Graph, path: &str, value: &str) -> anyhow::Result<()> {
    apply(
        graph,
        Command::SetParam {
            path: path.into(),
            value: value.into(),
        },
    )
}

fn connect(graph: &mut Graph, call: &str, caller: &str, callee: &str) -> anyhow::Result<()> {
    apply(
        graph,
        Command::Connect {
            call: call.into(),
            caller: caller.into(),
            callee: callee.into(),
        },
    )
}

fn create(graph: &mut Graph, ty: &str, name: &str) -> anyhow::Result<()> {
    apply(
        graph,
        Command::CreateModule {
            type_name: ty.into(),
            name: name.into(),
        },
    )
}

/// A renderer `repr` of kind `kind` fed from `::loader`, through a selection where the kind
/// wants one (surfaces and cartoons show the polymer; the default preset adds the ligands).
fn structure_representation(g: &mut Graph, kind: &str) -> anyhow::Result<()> {
    let select = |g: &mut Graph, name: &str, selection: &str| -> anyhow::Result<String> {
        create(g, "AtomSelection", name)?;
        connect(
            g,
            "StructureCall",
            &format!("::{name}::input"),
            "::loader::output",
        )?;
        set(g, &format!("::{name}::selection"), selection)?;
        Ok(format!("::{name}::output"))
    };
    let (renderer, source) = match kind {
        "ball-and-stick" => ("BallAndStickRenderer", "::loader::output".to_string()),
        "spacefill" => ("SpacefillRenderer", "::loader::output".to_string()),
        "gaussian-surface" => (
            "GaussianSurfaceRenderer",
            select(g, "polymer", "protein or nucleic")?,
        ),
        _ => (
            "CartoonRenderer",
            select(g, "polymer", "protein or nucleic")?,
        ),
    };
    create(g, renderer, "repr")?;
    connect(g, "StructureCall", "::repr::input", &source)?;
    if kind == "default" {
        let ligands = select(g, "ligands", "not (protein or nucleic) and not water")?;
        create(g, "BallAndStickRenderer", "ligand_repr")?;
        connect(g, "StructureCall", "::ligand_repr::input", &ligands)?;
        connect(g, "SceneCall", "::repr::chain", "::ligand_repr::objects")?;
    }
    Ok(())
}

/// The graph `ferromol render FILE` runs: loader → renderer → view, as a project would build it.
fn graph_for_file(args: &RenderArgs) -> anyhow::Result<Graph> {
    graph_for_path(&args.input, &args.repr, args.color.as_deref())
}

/// The default graph for a structure or particle file: loader → representation `repr`
/// (`default` is Mol*'s preset) → view; also what `ferromol view FILE` opens.
pub(crate) fn graph_for_path(
    input: &std::path::Path,
    repr: &str,
    color: Option<&str>,
) -> anyhow::Result<Graph> {
    let path = input
        .canonicalize()
        .with_context(|| format!("{}", input.display()))?;
    let bytes = ferromol_io::read_bytes(&path)?;
    let format = ferromol_io::detect(&bytes, &path)?;
    drop(bytes);
    let mut g = Graph::new(Arc::new(ferromol_modules::registry()));
    apply(
        &mut g,
        Command::CreateView {
            graph: "main".into(),
            type_name: "View3D".into(),
            name: "view".into(),
        },
    )?;
    let file = path
        .to_str()
        .ok_or_else(|| anyhow!("{}: the path is not UTF-8", path.display()))?;
    if format == Format::Mmpld {
        create(&mut g, "ParticleLoader", "loader")?;
        create(&mut g, "ParticleSphereRenderer", "repr")?;
        connect(&mut g, "ParticleCall", "::repr::input", "::loader::output")?;
    } else {
        create(&mut g, "StructureLoader", "loader")?;
        structure_representation(&mut g, repr)?;
        if let Some(theme) = color {
            set(&mut g, "::repr::color::theme", theme)?;
        }
    }
    connect(&mut g, "SceneCall", "::view::objects", "::repr::objects")?;
    set(&mut g, "::loader::filename", file)?;
    Ok(g)
}

/// Renders the input and writes the PNG.
pub fn run(args: RenderArgs) -> CmdResult {
    let host = if crate::project::is_project(&args.input) {
        let g = Graph::new(Arc::new(ferromol_modules::registry()));
        let host = ScriptHost::new(
            g,
            ScriptOptions {
                allow_unsafe: args.allow_unsafe_lua,
            },
        )?;
        host.set_frontend(Box::new(HeadlessFrontend::default()));
        crate::project::run_project(&host, &args.input)?;
        host
    } else {
        let g = graph_for_file(&args)?;
        ScriptHost::new(g, ScriptOptions::default())?
    };
    host.with_graph(|g| -> anyhow::Result<()> {
        let view = views(g)
            .first()
            .map(|v| g.name(*v).to_string())
            .ok_or_else(|| {
                anyhow!(
                    "{}: the project creates no view (mmCreateView)",
                    args.input.display()
                )
            })?;
        if let Some(w) = args.width {
            set(g, &format!("::{view}::width"), &w.to_string())?;
        }
        if let Some(h) = args.height {
            set(g, &format!("::{view}::height"), &h.to_string())?;
        }
        if let Some(bg) = &args.background {
            set(g, &format!("::{view}::background"), bg)?;
        }
        if let Some(ao) = args.ao {
            set(
                g,
                &format!("::{view}::quality::ao_samples"),
                &ao.to_string(),
            )?;
        }
        if let Some(sh) = &args.shadows {
            set(g, &format!("::{view}::quality::shadows"), sh)?;
        }
        if let Some(n) = args.samples {
            set(g, &format!("::{view}::quality::samples"), &n.to_string())?;
        }
        if args.no_ssao {
            set(g, &format!("::{view}::post::ssao"), "false")?;
        }
        if args.outline {
            set(g, &format!("::{view}::post::outline"), "true")?;
        }
        if args.no_antialias {
            set(g, &format!("::{view}::post::antialias"), "false")?;
        }
        if args.engine != "auto" {
            set(g, &format!("::{view}::engine"), &args.engine)?;
        }
        g.validate()?;
        Ok(())
    })?;
    let project = host.project_text();
    let mut frontend = HeadlessFrontend::default();
    host.with_graph(|g| frontend.write_screenshot(g, &args.output, &project))
        .map_err(|e| Failure::User(anyhow!(e)))?;
    tracing::info!(output = %args.output.display(), "wrote image");
    Ok(())
}
