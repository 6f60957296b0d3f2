//! `ferromol render INPUT -o OUT.png`: the main job — a file or a Lua project to an image.

use crate::failure::{CmdResult, Failure};
use crate::frontend::{views, HeadlessFrontend};
use crate::graph_edit::{apply, connect, create, set};
use crate::repr_args::{add_representations, ReprArgs};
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
    /// Representations, colour and size themes.
    #[command(flatten)]
    reprs: ReprArgs,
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
    /// Post-processing and backdrop flags.
    #[command(flatten)]
    effects: Box<crate::args_effects::EffectsArgs>,
    /// Lift the Lua sandbox for project inputs.
    #[arg(long)]
    allow_unsafe_lua: bool,
    #[command(flatten)]
    transparency: crate::args_transparency::TransparencyArgs,
    #[command(flatten)]
    extras: crate::scene_args::SceneExtrasArgs,
}

/// The graph `ferromol render FILE` runs: loader → renderer → view, as a project would build it.
pub(crate) fn graph_for_file(args: &RenderArgs) -> anyhow::Result<Graph> {
    let path = args
        .input
        .canonicalize()
        .with_context(|| format!("{}", args.input.display()))?;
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
        if args.reprs.any() {
            tracing::warn!("particle files are drawn as spheres; representation options ignored");
        }
        create(&mut g, "ParticleLoader", "loader")?;
        create(&mut g, "ParticleSphereRenderer", "repr")?;
        connect(&mut g, "ParticleCall", "::repr::input", "::loader::output")?;
    } else {
        create(&mut g, "StructureLoader", "loader")?;
        let specs = args.reprs.specs()?;
        add_representations(&mut g, "loader", &specs, &args.reprs)?;
    }
    connect(&mut g, "SceneCall", "::view::objects", "::repr::objects")?;
    if format != Format::Mmpld {
        args.extras.apply(&mut g)?;
    }
    set(&mut g, "::loader::filename", file)?;
    Ok(g)
}

/// The Lua host holding the graph for `args.input`: a project run, or the default graph of
/// a data file (shared by `render` and `serve`).
pub(crate) fn host_for(args: &RenderArgs) -> anyhow::Result<ScriptHost> {
    Ok(if crate::project::is_project(&args.input) {
        if args.reprs.any() {
            return Err(anyhow!(
                "{}: --preset, --repr, --color and --size apply to structure files; a project \
                 sets its renderers' `selection`, `color::theme` and `size::theme` parameters",
                args.input.display()
            ));
        }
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
        let g = graph_for_file(args)?;
        ScriptHost::new(g, ScriptOptions::default())?
    })
}

/// The render arguments `ferromol serve INPUT` builds its graph with (defaults otherwise).
pub(crate) fn defaults_for(input: &std::path::Path, allow_unsafe_lua: bool) -> RenderArgs {
    #[derive(clap::Parser)]
    struct Wrap {
        #[command(flatten)]
        args: RenderArgs,
    }
    let mut argv = vec![
        std::ffi::OsString::from("serve"),
        input.as_os_str().to_owned(),
        "-o".into(),
        "unused.png".into(),
    ];
    if allow_unsafe_lua {
        argv.push("--allow-unsafe-lua".into());
    }
    <Wrap as clap::Parser>::parse_from(argv).args
}

/// Renders the input and writes the PNG.
pub fn run(args: RenderArgs) -> CmdResult {
    let host = host_for(&args)?;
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
        for (p, v) in args.effects.params() {
            set(g, &format!("::{view}::{p}"), &v)?;
        }
        if args.engine != "auto" {
            set(g, &format!("::{view}::engine"), &args.engine)?;
        }
        for (p, v) in args.transparency.params() {
            set(g, &format!("::{view}::{p}"), &v)?;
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
