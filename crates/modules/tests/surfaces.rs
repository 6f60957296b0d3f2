//! Surface renderers in a graph: the molecular surface module makes a closed SES or SAS mesh
//! coloured per atom, and its parameters reshape it.

use ferromol_core::{FrameRequest, GetData, Graph};
use ferromol_data::scene::{ColorSource, Primitive};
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

const PROJECT: &str = r#"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("MolecularSurface", "::repr")
mmCreateCall("StructureCall", "::repr::input", "::loader::output")
mmCreateCall("SceneCall", "::view::objects", "::repr::objects")
mmSetParamValue("::repr::resolution", 1.0)
"#;

/// (triangle count, enclosed volume) of the view's mesh.
fn mesh_of(h: &ScriptHost) -> (usize, f64) {
    h.with_graph(|g| {
        let v = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap();
        assert_eq!(v.data.objects.len(), 1);
        let o = &v.data.objects[0];
        let Primitive::Mesh {
            positions,
            indices,
            groups,
            ..
        } = &o.primitive
        else {
            panic!("a mesh")
        };
        let ColorSource::PerGroup(colors) = &o.style.color else {
            panic!("per-atom colours")
        };
        assert_eq!(colors.len(), 1890);
        let groups = groups.as_ref().expect("groups");
        assert!(groups.iter().all(|&g| (g as usize) < colors.len()));
        let mesh = ferromol_data::Mesh {
            positions: positions.clone(),
            triangles: indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect(),
            ..Default::default()
        };
        (mesh.triangles.len(), mesh.enclosed_volume())
    })
}

#[test]
fn molecular_surface_module_makes_ses_and_sas() {
    let h = host();
    let file = format!(
        "{}/../../testdata/structures/1hvr.pdb",
        env!("CARGO_MANIFEST_DIR")
    );
    h.run_code(
        &format!("{PROJECT}mmSetParamValue(\"::loader::filename\", \"{file}\")"),
        "p",
    )
    .unwrap();
    let (tri, ses_volume) = mesh_of(&h);
    assert!(tri > 10_000, "{tri} triangles");
    assert!(ses_volume > 15_000.0, "SES volume {ses_volume}");
    h.run_code("mmSetParamValue(\"::repr::kind\", \"sas\")", "k")
        .unwrap();
    let (_, sas_volume) = mesh_of(&h);
    assert!(
        sas_volume > 1.3 * ses_volume,
        "{sas_volume} vs {ses_volume}"
    );
    // A larger probe swells the SAS.
    h.run_code("mmSetParamValue(\"::repr::probe\", 2.0)", "q")
        .unwrap();
    let (_, bigger) = mesh_of(&h);
    assert!(bigger > sas_volume, "{bigger} vs {sas_volume}");
}
