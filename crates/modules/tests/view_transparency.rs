//! The view's transparency parameters from Lua: back faces and x-ray reach every object of
//! the composed scene; "per-object" leaves each renderer's own setting.

use ferromol_core::{FrameRequest, GetData, Graph};
use ferromol_data::scene::{Backfaces, Scene, Xray};
use ferromol_modules::ViewCall;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::sync::Arc;

/// 1hvr as `renderer` drawn by a view, with `lua` run after the project.
fn host(renderer: &str, lua: &str) -> ScriptHost {
    let h = ScriptHost::new(
        Graph::new(Arc::new(ferromol_modules::registry())),
        ScriptOptions::default(),
    )
    .unwrap();
    let project = format!(
        r#"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("{renderer}", "::repr")
mmCreateCall("StructureCall", "::repr::input", "::loader::output")
mmCreateCall("SceneCall", "::view::objects", "::repr::objects")
mmSetParamValue("::loader::filename", "{}/../../testdata/structures/1hvr.pdb")
{lua}
"#,
        env!("CARGO_MANIFEST_DIR")
    );
    h.run_code(&project, "p").unwrap();
    h
}

fn scene_after(lua: &str) -> Arc<Scene> {
    host("BallAndStickRenderer", lua).with_graph(|g| {
        g.pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap()
            .data
    })
}

#[test]
fn backfaces_and_xray_parameters_reach_every_object() {
    let plain = scene_after("");
    assert!(plain.objects.len() >= 2);
    assert!(plain
        .objects
        .iter()
        .all(|o| o.flags.backfaces == Backfaces::Off && o.flags.xray == Xray::Off));
    assert!(plain.objects.iter().all(|o| !o.is_transparent()));
    let s = scene_after(
        r#"mmSetParamValue("::view::transparency::backfaces", "opaque")
mmSetParamValue("::view::transparency::xray", "inverted")
mmSetParamValue("::view::transparency::mode", "dpoit")"#,
    );
    for o in &s.objects {
        assert_eq!(o.flags.backfaces, Backfaces::Opaque);
        assert_eq!(o.flags.xray, Xray::Inverted);
        assert!(o.is_transparent(), "x-ray objects are drawn transparent");
    }
}

#[test]
fn bad_transparency_values_are_refused() {
    let h = ScriptHost::new(
        Graph::new(Arc::new(ferromol_modules::registry())),
        ScriptOptions::default(),
    )
    .unwrap();
    h.run_code(r#"mmCreateView("main", "View3D", "::view")"#, "p")
        .unwrap();
    let err = h
        .run_code(
            r#"mmSetParamValue("::view::transparency::mode", "sorted")"#,
            "p",
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("sorted"), "{err}");
    assert!(h
        .run_code(
            r#"mmSetParamValue("::view::transparency::dpoit_iterations", 0)"#,
            "p"
        )
        .is_err());
}

#[test]
fn frontend_parameters_keep_the_scene_and_scene_parameters_renew_it() {
    let h = host("SpacefillRenderer", "");
    let version = || {
        h.with_graph(|g| {
            g.pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
                .unwrap()
                .version
        })
    };
    let first = version();
    // Read by frontends only: a click's selection, marking colours, post effects, the
    // compositing mode and the CPU engine's quality make no new scene.
    for (p, v) in [
        ("marking::selection", "index 3:9"),
        ("marking::select_color", "#ff0000"),
        ("post::ssao", "false"),
        ("transparency::mode", "blended"),
        ("quality::samples", "4"),
    ] {
        h.with_graph(|g| g.set_param(&format!("::view::{p}"), v).unwrap());
        assert_eq!(version(), first, "{p} renewed the scene");
    }
    // Scene parameters do.
    h.with_graph(|g| g.set_param("::view::transparency::xray", "on").unwrap());
    let second = version();
    assert_ne!(second, first, "x-ray overrides object flags");
    h.with_graph(|g| g.set_param("::view::camera::fov", "30").unwrap());
    assert_ne!(version(), second, "the camera is part of the scene");
}
