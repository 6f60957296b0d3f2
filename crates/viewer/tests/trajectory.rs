//! Trajectory controls: frames stream from disk on the graph thread while the UI steps and
//! plays through them.

mod common;

use common::{harness, scratch, settle};
use egui_kittest::kittest::Queryable;
use ferromol_core::{Command, Graph};
use ferromol_viewer::{Opener, ViewerApp, ViewerOptions};
use std::path::Path;
use std::sync::Arc;

fn trajectory_graph() -> Result<Graph, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let topology = root.join("../shared/data/md/charmm_namd/tip125_tric_C36.psf");
    let frames = root.join("testdata/md/tip125_tric_C36.dcd");
    let mut g = Graph::new(Arc::new(ferromol_modules::registry()));
    let set = |path: &str, value: &Path| Command::SetParam {
        path: path.into(),
        value: value.display().to_string(),
    };
    for c in [
        Command::CreateView {
            graph: "main".into(),
            type_name: "View3D".into(),
            name: "view".into(),
        },
        Command::CreateModule {
            type_name: "TrajectoryLoader".into(),
            name: "traj".into(),
        },
        Command::CreateModule {
            type_name: "SpacefillRenderer".into(),
            name: "repr".into(),
        },
        Command::Connect {
            call: "StructureCall".into(),
            caller: "::repr::input".into(),
            callee: "::traj::output".into(),
        },
        Command::Connect {
            call: "SceneCall".into(),
            caller: "::view::objects".into(),
            callee: "::repr::objects".into(),
        },
        set("::traj::topology", &topology),
        set("::traj::trajectory", &frames),
    ] {
        g.apply(c).map_err(|e| e.to_string())?;
    }
    Ok(g)
}

#[test]
fn frames_step_and_play_from_disk() {
    let opener: Opener = Arc::new(|_: &Path| trajectory_graph());
    let mut options = ViewerOptions::new(opener);
    options.open = Some("tip125.dcd".into());
    options.screenshot_dir = scratch("trajectory");
    let app = ViewerApp::new(options, Arc::new(|| {}));
    let mut h = harness(app);
    settle(&mut h, "the trajectory", |a| {
        a.frame_count() > 1 && a.pick_structure().is_some()
    });
    let first = h.state().pick_structure().unwrap().atoms.position[0];
    // The controls appear for a trajectory; "next frame" moves the atoms.
    h.get_by_label("▶|").click();
    settle(&mut h, "frame 1", |a| {
        a.current_frame() == 1
            && a.pick_structure()
                .is_some_and(|s| s.atoms.position[0] != first)
    });
    assert_eq!(h.state().graph_param("::view::frame").unwrap(), "1");
    // Play runs through frames without an undo step per frame.
    h.get_by_label("▶").click();
    settle(&mut h, "playback to frame 3", |a| a.current_frame() >= 3);
    assert!(h.state().playback.playing);
    assert_eq!(h.state().undo.undo_len(), 0);
}
