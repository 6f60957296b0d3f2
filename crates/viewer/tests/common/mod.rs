//! Shared set-up of the viewer UI tests: a real structure in a small graph, a harness, and
//! waiting for the worker threads.

// Each test binary uses a different part of these helpers.
#![allow(dead_code)]

use egui_kittest::Harness;
use ferromol_core::{Command, Graph};
use ferromol_viewer::{Opener, ViewerApp, ViewerOptions};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// HIV protease with its inhibitor, from the repository's test data.
pub fn hvr() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/structures/1hvr.pdb")
}

/// loader → spacefill → view, built with the same commands Lua issues.
pub fn graph_for(path: &Path) -> Result<Graph, String> {
    let mut g = Graph::new(Arc::new(ferromol_modules::registry()));
    let cmds = [
        Command::CreateView {
            graph: "main".into(),
            type_name: "View3D".into(),
            name: "view".into(),
        },
        Command::CreateModule {
            type_name: "StructureLoader".into(),
            name: "loader".into(),
        },
        Command::CreateModule {
            type_name: "SpacefillRenderer".into(),
            name: "repr".into(),
        },
        Command::Connect {
            call: "StructureCall".into(),
            caller: "::repr::input".into(),
            callee: "::loader::output".into(),
        },
        Command::Connect {
            call: "SceneCall".into(),
            caller: "::view::objects".into(),
            callee: "::repr::objects".into(),
        },
        Command::SetParam {
            path: "::loader::filename".into(),
            value: path.display().to_string(),
        },
    ];
    for c in cmds {
        g.apply(c).map_err(|e| e.to_string())?;
    }
    Ok(g)
}

/// Runs a Lua project in the sandbox as `ferromol view` does; any other file gets
/// [`graph_for`].
pub fn open_any(path: &Path) -> Result<Graph, String> {
    if path.extension().is_some_and(|e| e == "lua") {
        let g = Graph::new(Arc::new(ferromol_modules::registry()));
        let host =
            ferromol_script::ScriptHost::new(g, Default::default()).map_err(|e| e.to_string())?;
        host.run_file(path).map_err(|e| e.to_string())?;
        Ok(host.with_graph(|g| std::mem::replace(g, Graph::new(Arc::clone(g.registry())))))
    } else {
        graph_for(path)
    }
}

/// Options opening `open` with [`open_any`], screenshots going to `dir`.
pub fn options(dir: &Path, open: Option<PathBuf>) -> ViewerOptions {
    let opener: Opener = Arc::new(open_any);
    let mut o = ViewerOptions::new(opener);
    o.open = open;
    o.screenshot_dir = dir.to_path_buf();
    o
}

/// A viewer started with `options`.
pub fn app_with(options: ViewerOptions) -> ViewerApp {
    ViewerApp::new(options, Arc::new(|| {}))
}

/// A viewer with `1hvr.pdb` open, screenshots going to `dir`.
pub fn app(dir: &Path) -> ViewerApp {
    app_with(options(dir, Some(hvr())))
}

/// A viewer over one testkit `Everything` module named `all` (a parameter of every kind).
pub fn everything_app(dir: &Path) -> ViewerApp {
    let opener: Opener = Arc::new(|_: &Path| {
        let mut g = Graph::new(ferromol_testkit::registry());
        g.apply(Command::CreateModule {
            type_name: "Everything".into(),
            name: "all".into(),
        })
        .map_err(|e| e.to_string())?;
        Ok(g)
    });
    let mut o = ViewerOptions::new(opener);
    o.open = Some(dir.join("everything"));
    o.screenshot_dir = dir.to_path_buf();
    app_with(o)
}

/// Presses `button` at `pos` and lets go.
pub fn click_at(h: &Harness<'_, ViewerApp>, pos: egui::Pos2, button: egui::PointerButton) {
    h.event(egui::Event::PointerMoved(pos));
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
    }
}

/// Like [`app`], drawing the 3D view on `gpu` (the harness's egui-wgpu device).
pub fn app_on(dir: &Path, gpu: Option<egui_wgpu::RenderState>) -> ViewerApp {
    ViewerApp::with_gpu(options(dir, Some(hvr())), Arc::new(|| {}), gpu)
}

/// A fresh egui-wgpu device set up as the viewer's shell sets it up (the renderer's
/// features and limits), on kittest's preferred software adapter.
pub fn shared_render_state() -> egui_wgpu::RenderState {
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    if let egui_wgpu::WgpuSetup::CreateNew(c) = &mut setup {
        c.device_descriptor = Arc::new(ferromol_render::device_descriptor);
    }
    egui_kittest::wgpu::create_render_state(setup, egui_wgpu::RendererOptions::PREDICTABLE)
}

/// A harness drawing the whole viewer UI.
pub fn harness<'a>(app: ViewerApp) -> Harness<'a, ViewerApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_ui_state(|ui, app: &mut ViewerApp| app.ui(ui), app)
}

/// Steps the UI until `done` holds (the worker threads run meanwhile); fails after 120 s.
pub fn settle(h: &mut Harness<'_, ViewerApp>, what: &str, done: impl Fn(&ViewerApp) -> bool) {
    let start = Instant::now();
    loop {
        h.step();
        if done(h.state()) {
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A fresh empty folder under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/viewer-test-output")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch folder");
    d
}
