//! Scenes of representations on real structures, built through the module graph as projects
//! build them; shared by the representation image tests and the gallery example.
#![allow(dead_code)]

use ferromol_core::{FrameRequest, GetData, Graph};
use ferromol_data::scene::Scene;
use ferromol_modules::ViewCall;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One representation: module type, selection, colour theme and extra `(param, value)`s.
#[derive(Debug, Clone)]
pub struct Repr {
    /// Renderer module type.
    pub module: &'static str,
    /// Atom selection (`all` for everything).
    pub selection: &'static str,
    /// Colour theme; `None` keeps the renderer's default.
    pub theme: Option<&'static str>,
    /// Further parameters.
    pub params: Vec<(&'static str, String)>,
}

impl Repr {
    /// A representation of `module` on `selection` with its default theme.
    pub fn new(module: &'static str, selection: &'static str) -> Repr {
        Repr {
            module,
            selection,
            theme: None,
            params: Vec::new(),
        }
    }

    /// With colour theme `theme`.
    pub fn theme(mut self, theme: &'static str) -> Repr {
        self.theme = Some(theme);
        self
    }
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// A structure file by name: `testdata/structures/` first, then `../shared/data/structures/`.
pub fn structure(name: &str) -> PathBuf {
    let local = repo().join("testdata/structures").join(name);
    if local.exists() {
        return local;
    }
    repo().join("../shared/data/structures").join(name)
}

/// Mol*'s default representations (cartoon polymer, ball-and-stick ligands, no water).
pub fn default_preset() -> Vec<Repr> {
    vec![
        Repr::new("CartoonRenderer", "protein or nucleic"),
        Repr::new(
            "BallAndStickRenderer",
            "not (protein or nucleic) and not water",
        ),
    ]
}

/// The Lua project drawing `reprs` of `file` in a `size × size` view.
pub fn project(file: &Path, reprs: &[Repr], size: u32) -> String {
    let mut p = format!(
        "mmCreateView('main', 'View3D', '::view')\nmmCreateModule('StructureLoader', '::loader')\n\
         mmSetParamValue('::loader::filename', '{}')\n\
         mmSetParamValue('::view::width', {size})\nmmSetParamValue('::view::height', {size})\n",
        file.display()
    );
    for (i, r) in reprs.iter().enumerate() {
        let name = format!("r{i}");
        p += &format!("mmCreateModule('{}', '::{name}')\n", r.module);
        p += &format!(
            "mmCreateCall('StructureCall', '::{name}::input', '::loader::output')\n\
             mmSetParamValue('::{name}::selection', '{}')\n",
            r.selection
        );
        if let Some(t) = r.theme {
            p += &format!("mmSetParamValue('::{name}::color::theme', '{t}')\n");
        }
        for (k, v) in &r.params {
            p += &format!("mmSetParamValue('::{name}::{k}', '{v}')\n");
        }
        if i == 0 {
            p += &format!("mmCreateCall('SceneCall', '::view::objects', '::{name}::objects')\n");
        } else {
            p += &format!(
                "mmCreateCall('SceneCall', '::r{}::chain', '::{name}::objects')\n",
                i - 1
            );
        }
    }
    p
}

/// The scene a view of `reprs` on `file` shows.
pub fn scene(file: &Path, reprs: &[Repr], size: u32) -> Result<Arc<Scene>, String> {
    let host = ScriptHost::new(
        Graph::new(Arc::new(ferromol_modules::registry())),
        ScriptOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    host.run_code(&project(file, reprs, size), "scene")
        .map_err(|e| e.message)?;
    host.with_graph(|g| {
        g.pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .map(|v| v.data)
            .map_err(|e| e.to_string())
    })
}
