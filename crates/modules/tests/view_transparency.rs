//! The view's transparency parameters from Lua: back faces and x-ray reach every object of
//! the composed scene; "per-object" leaves each renderer's own setting.

use ferromol_core::{FrameRequest, GetData, Graph};
use ferromol_data::scene::{Backfaces, Scene, Xray};
use ferromol_modules::ViewCall;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::sync::Arc;

fn scene_after(lua: &str) -> Arc<Scene> {
    let h = ScriptHost::new(
        Graph::new(Arc::new(ferromol_modules::registry())),
        ScriptOptions::default(),
    )
    .unwrap();
    let project = format!(
        r#"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("BallAndStickRenderer", "::repr")
mmCreateCall("StructureCall", "::repr::input", "::loader::output")
mmCreateCall("SceneCall", "::view::objects", "::repr::objects")
mmSetParamValue("::loader::filename", "{}/../../testdata/structures/1hvr.pdb")
{lua}
"#,
        env!("CARGO_MANIFEST_DIR")
    );
    h.run_code(&project, "p").unwrap();
    h.with_graph(|g| {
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
