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

/// A viewer with `1hvr.pdb` open, screenshots going to `dir`.
pub fn app(dir: &Path) -> ViewerApp {
    app_on(dir, None)
}

/// Like [`app`], drawing the 3D view on `gpu` (the harness's egui-wgpu device).
pub fn app_on(dir: &Path, gpu: Option<egui_wgpu::RenderState>) -> ViewerApp {
    let opener: Opener = Arc::new(|p: &Path| graph_for(p));
    ViewerApp::with_gpu(
        ViewerOptions {
            open: Some(hvr()),
            opener,
            screenshot_dir: dir.to_path_buf(),
            recent_file: None,
        },
        Arc::new(|| {}),
        gpu,
    )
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
