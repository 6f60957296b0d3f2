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

/// The one mesh object of the view.
fn surface_object(h: &ScriptHost) -> ferromol_data::scene::RenderObject {
    h.with_graph(|g| {
        let v = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap();
        assert_eq!(v.data.objects.len(), 1);
        v.data.objects[0].clone()
    })
}

#[test]
fn surfaces_take_the_shared_selection_overpaint_and_style_parameters() {
    let file = format!(
        "{}/../../testdata/structures/1hvr.pdb",
        env!("CARGO_MANIFEST_DIR")
    );
    for module in ["GaussianSurfaceRenderer", "MolecularSurface"] {
        let h = host();
        h.run_code(
            &format!(
                "{}mmSetParamValue(\"::loader::filename\", \"{file}\")",
                PROJECT.replace("\"MolecularSurface\"", &format!("\"{module}\""))
            ),
            "p",
        )
        .unwrap();
        let whole = surface_object(&h);
        let Primitive::Mesh { positions: all, .. } = &whole.primitive else {
            panic!("{module}: a mesh")
        };
        // Chain A only: a smaller surface whose groups index chain A's atoms.
        h.run_code(
            "mmSetParamValue(\"::repr::selection\", \"chain A and protein\")\n\
             mmSetParamValue(\"::repr::overpaint::selection\", \"resid 25\")\n\
             mmSetParamValue(\"::repr::overpaint::color\", \"#00ff00\")\n\
             mmSetParamValue(\"::repr::style::alpha\", 0.5)\n\
             mmSetParamValue(\"::repr::style::metalness\", 0.7)\n\
             mmSetParamValue(\"::repr::style::roughness\", 0.3)\n\
             mmSetParamValue(\"::repr::style::xray\", \"on\")",
            "s",
        )
        .unwrap();
        let o = surface_object(&h);
        let Primitive::Mesh {
            positions, groups, ..
        } = &o.primitive
        else {
            panic!("{module}: a mesh")
        };
        assert!(
            positions.len() > 1000 && positions.len() < all.len() * 3 / 4,
            "{module}: {} of {} vertices",
            positions.len(),
            all.len()
        );
        let ColorSource::PerGroup(colors) = &o.style.color else {
            panic!("{module}: per-atom colours")
        };
        // 1HVR's chain A protein: 913 ATOM records and the 9 atoms of its CSO residue.
        assert_eq!(colors.len(), 922, "{module}");
        let groups = groups.as_ref().expect("groups");
        assert!(groups.iter().all(|&g| (g as usize) < colors.len()));
        let green = colors
            .iter()
            .filter(|c| **c == [0.0, 1.0, 0.0, 1.0])
            .count();
        assert!(
            (5..=20).contains(&green),
            "{module}: {green} overpainted atoms"
        );
        assert!(
            groups
                .iter()
                .any(|&g| colors[g as usize] == [0.0, 1.0, 0.0, 1.0]),
            "{module}: no overpainted vertex"
        );
        assert_eq!(o.style.alpha, 0.5);
        assert_eq!(o.style.material.metalness, 0.7);
        assert_eq!(o.style.material.roughness, 0.3);
        assert_eq!(o.flags.xray, ferromol_data::scene::Xray::On);
        // An empty selection draws nothing rather than failing.
        h.run_code(
            "mmSetParamValue(\"::repr::selection\", \"resname NOPE\")",
            "e",
        )
        .unwrap();
        h.with_graph(|g| {
            let v = g
                .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
                .unwrap();
            assert!(v.data.objects.is_empty(), "{module}");
        });
    }
}
