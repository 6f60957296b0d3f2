//! Renderers and views: structures become render objects, views frame them like Mol*.

use ferromol_core::{FrameRequest, GetData, Graph};
use ferromol_data::scene::{math, ColorSource, Primitive};
use ferromol_modules::ViewCall;
use ferromol_script::{ScriptHost, ScriptOptions};
use std::sync::Arc;

fn host() -> ScriptHost {
    ScriptHost::new(
        Graph::new(Arc::new(ferromol_modules::registry())),
        ScriptOptions::default(),
    )
    .unwrap()
}

fn project(repr: &str) -> String {
    format!(
        r#"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("{repr}", "::repr")
mmCreateCall("StructureCall", "::repr::input", "::loader::output")
mmCreateCall("SceneCall", "::view::objects", "::repr::objects")
mmSetParamValue("::loader::filename", "{}/../../testdata/structures/1hvr.pdb")
mmSetParamValue("::view::width", 800)
mmSetParamValue("::view::height", 600)
"#,
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn spacefill_view_frames_the_molecule() {
    let h = host();
    h.run_code(&project("SpacefillRenderer"), "p").unwrap();
    h.with_graph(|g| {
        g.validate().unwrap();
        let v = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap();
        let s = &v.data;
        assert_eq!(s.objects.len(), 1);
        let Primitive::Spheres { centers, radii, .. } = &s.objects[0].primitive else {
            panic!("spheres")
        };
        assert_eq!(centers.len(), 1890);
        assert!((radii[0] - 1.55).abs() < 1e-6, "nitrogen vdW radius first");
        let ColorSource::PerGroup(colors) = &s.objects[0].style.color else {
            panic!("per-atom colours")
        };
        assert_eq!(colors.len(), 1890);
        // The camera looks at the centre of the molecule from outside its bounds.
        let b = s.bounds();
        let to_center = math::length(math::sub(s.camera.target, b.center()));
        assert!(to_center < b.radius() * 0.5, "{to_center}");
        assert!(math::length(math::sub(s.camera.position, s.camera.target)) > b.radius());
        assert!(s.camera.near > 0.0 && s.camera.far > s.camera.near);
        // Pulling again returns the same version: nothing is recomputed.
        let again = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap();
        assert_eq!(again.version, v.version);
    });
}

#[test]
fn ball_and_stick_has_bonds_and_chained_renderers_add_up() {
    let h = host();
    h.run_code(&project("BallAndStickRenderer"), "p").unwrap();
    let summary = h
        .run_code(
            "local v = mmPull('::repr::objects') return v.objects, v.elements",
            "t",
        )
        .unwrap();
    let parts: Vec<usize> = summary.split('\t').map(|x| x.parse().unwrap()).collect();
    assert_eq!(parts[0], 2, "spheres and cylinders");
    assert!(parts[1] > 1890 + 1800, "atoms plus bonds: {summary}");
    // Chain a spacefill of the ligand behind the ball-and-stick.
    h.run_code(
        r#"
mmCreateModule("AtomSelection", "::ligand")
mmCreateModule("SpacefillRenderer", "::ligand_repr")
mmCreateCall("StructureCall", "::ligand::input", "::loader::output")
mmCreateCall("StructureCall", "::ligand_repr::input", "::ligand::output")
mmCreateCall("SceneCall", "::repr::chain", "::ligand_repr::objects")
mmSetParamValue("::ligand::selection", "resname XK2")
"#,
        "chain",
    )
    .unwrap();
    assert_eq!(
        h.run_code("return mmPull('::view::view').objects", "t")
            .unwrap(),
        "3"
    );
    // A colour change rebuilds the renderer's objects and gives a new view version.
    let before = h
        .run_code("return mmPull('::view::view').hash", "t")
        .unwrap();
    h.run_code("mmSetParamValue('::repr::color::theme', 'chain')", "t")
        .unwrap();
    assert_ne!(
        h.run_code("return mmPull('::view::view').hash", "t")
            .unwrap(),
        before
    );
}

#[test]
fn manual_camera_and_views_in_projects() {
    let h = host();
    h.run_code(&project("SpacefillRenderer"), "p").unwrap();
    h.run_code(
        "mmSetParamValue('::view::camera::auto_fit', false) mmSetParamValue('::view::camera::position', '0;0;200') \
         mmSetParamValue('::view::camera::projection', 'orthographic')",
        "t",
    )
    .unwrap();
    let pos = h
        .run_code(
            "local v = mmPull('::view::view') return v.camera.position[3]",
            "t",
        )
        .unwrap();
    assert_eq!(pos.parse::<f64>().unwrap(), 200.0);
    let text = h.project_text();
    assert!(
        text.contains(r#"mmCreateView("main", "View3D", "::view")"#),
        "{text}"
    );
    // Only view module types can be created as views.
    let err = h
        .run_code("mmCreateView('g', 'StructureLoader', '::x')", "t")
        .unwrap_err()
        .message;
    assert!(err.contains("not a view"), "{err}");
}
