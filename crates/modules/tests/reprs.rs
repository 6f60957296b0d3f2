//! Structure representations as modules: every kind draws, a theme or style change repaints
//! without rebuilding geometry, and a selection change rebuilds only its representation.

use ferromol_core::{FrameRequest, GetData, Graph};
use ferromol_data::scene::{ColorSource, Primitive};
use ferromol_modules::{geometry_builds, SceneCall, ViewCall};
use ferromol_script::{ScriptHost, ScriptOptions};
use std::sync::Arc;

fn host() -> ScriptHost {
    ScriptHost::new(
        Graph::new(Arc::new(ferromol_modules::registry())),
        ScriptOptions::default(),
    )
    .unwrap()
}

fn file(name: &str) -> String {
    format!(
        "{}/../../testdata/structures/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// A view of `file` drawn by the renderers `(type, name)`, chained in order.
fn project(file: &str, reprs: &[(&str, &str)]) -> String {
    let mut p = format!(
        "mmCreateView('main', 'View3D', '::view')\nmmCreateModule('StructureLoader', '::loader')\n\
         mmSetParamValue('::loader::filename', '{file}')\n"
    );
    for (i, (ty, name)) in reprs.iter().enumerate() {
        p += &format!(
            "mmCreateModule('{ty}', '::{name}')\nmmCreateCall('StructureCall', '::{name}::input', '::loader::output')\n"
        );
        if i == 0 {
            p += &format!("mmCreateCall('SceneCall', '::view::objects', '::{name}::objects')\n");
        } else {
            let prev = reprs[i - 1].1;
            p += &format!("mmCreateCall('SceneCall', '::{prev}::chain', '::{name}::objects')\n");
        }
    }
    p
}

fn view_hash(h: &ScriptHost) -> String {
    h.run_code("return mmPull('::view::view').hash", "t")
        .unwrap()
}

#[test]
fn theme_and_style_changes_reuse_geometry_selection_changes_rebuild_one_repr() {
    let h = host();
    h.run_code(
        &project(
            &file("1hvr.pdb"),
            &[
                ("CartoonRenderer", "memo_cartoon"),
                ("BallAndStickRenderer", "memo_bas"),
            ],
        ),
        "p",
    )
    .unwrap();
    h.run_code(
        "mmSetParamValue('::memo_cartoon::selection', 'protein') \
         mmSetParamValue('::memo_bas::selection', 'resname XK2')",
        "t",
    )
    .unwrap();
    let first = view_hash(&h);
    assert_eq!(
        (geometry_builds("memo_cartoon"), geometry_builds("memo_bas")),
        (1, 1)
    );
    // Recolour both and restyle one: new pictures, no new geometry.
    for cmd in [
        "mmSetParamValue('::memo_cartoon::color::theme', 'secondary-structure')",
        "mmSetParamValue('::memo_bas::color::theme', 'b-factor')",
        "mmSetParamValue('::memo_bas::style::alpha', 0.5)",
        "mmSetParamValue('::memo_cartoon::style::emissive', 0.3)",
        "mmSetParamValue('::memo_cartoon::style::ignore_light', true)",
        "mmSetParamValue('::memo_bas::style::xray', 'on')",
        "mmSetParamValue('::memo_bas::style::backfaces', 'opaque')",
    ] {
        let before = view_hash(&h);
        h.run_code(cmd, "t").unwrap();
        assert_ne!(view_hash(&h), before, "{cmd} changes the picture");
    }
    assert_ne!(view_hash(&h), first);
    assert_eq!(
        (geometry_builds("memo_cartoon"), geometry_builds("memo_bas")),
        (1, 1)
    );
    // A new selection rebuilds that representation only.
    h.run_code(
        "mmSetParamValue('::memo_bas::selection', 'resname XK2 or water')",
        "t",
    )
    .unwrap();
    view_hash(&h);
    assert_eq!(
        (geometry_builds("memo_cartoon"), geometry_builds("memo_bas")),
        (1, 2)
    );
    // A geometry parameter does too.
    h.run_code("mmSetParamValue('::memo_cartoon::tube_radius', 0.4)", "t")
        .unwrap();
    view_hash(&h);
    assert_eq!(
        (geometry_builds("memo_cartoon"), geometry_builds("memo_bas")),
        (2, 2)
    );
    // The styles arrived in the objects.
    h.with_graph(|g| {
        let v = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap();
        let o = &v.data.objects;
        assert!(o[0].flags.unlit && (o[0].style.emissive - 0.3).abs() < 1e-6);
        assert!(o[1..].iter().all(|x| x.style.alpha == 0.5));
        assert!(o[1..]
            .iter()
            .all(|x| x.flags.xray == ferromol_data::scene::Xray::On
                && x.flags.backfaces == ferromol_data::scene::Backfaces::Opaque));
        assert_eq!(
            o[0].flags.xray,
            ferromol_data::scene::Xray::Off,
            "per representation"
        );
    });
}

#[test]
fn every_representation_draws_its_selection() {
    let h = host();
    let kinds = [
        ("SpacefillRenderer", "all_spacefill"),
        ("BallAndStickRenderer", "all_bas"),
        ("LicoriceRenderer", "all_licorice"),
        ("LinesRenderer", "all_lines"),
        ("PointsRenderer", "all_points"),
        ("BackboneRenderer", "all_backbone"),
        ("CartoonRenderer", "all_cartoon"),
    ];
    h.run_code(&project(&file("pdb3mht.pdb"), &kinds), "p")
        .unwrap();
    h.with_graph(|g| g.validate().unwrap());
    for (ty, name) in kinds {
        let objects = h.with_graph(|g| {
            g.pull::<GetData<SceneCall>>(&format!("::{name}::objects"), FrameRequest::default())
                .unwrap()
                .data
        });
        let own: Vec<_> = objects
            .iter()
            .take(match ty {
                "SpacefillRenderer" | "PointsRenderer" | "CartoonRenderer" => 1,
                _ => 2,
            })
            .collect();
        assert!(!own.is_empty(), "{ty}");
        for o in &own {
            o.primitive.validate().unwrap();
            assert!(o.primitive.element_count() > 0, "{ty}");
            assert!(matches!(o.style.color, ColorSource::PerGroup(_)), "{ty}");
        }
    }
    // Points show every atom; a selection narrows them.
    let count = |h: &ScriptHost| {
        h.run_code(
            "local v = mmPull('::all_points::objects') return v.elements",
            "t",
        )
        .unwrap()
    };
    let all: usize = count(&h).parse().unwrap();
    h.run_code("mmSetParamValue('::all_points::selection', 'nucleic')", "t")
        .unwrap();
    let nucleic: usize = count(&h).parse().unwrap();
    assert!(nucleic > 0 && nucleic < all, "{nucleic} of {all}");
}

#[test]
fn selected_atoms_keep_the_colours_of_the_whole_structure() {
    let h = host();
    h.run_code(
        &project(&file("1hvr.pdb"), &[("SpacefillRenderer", "keep_all")]),
        "p",
    )
    .unwrap();
    h.run_code(
        "mmCreateModule('SpacefillRenderer', '::keep_lig') \
         mmCreateCall('StructureCall', '::keep_lig::input', '::loader::output') \
         mmSetParamValue('::keep_lig::selection', 'resname XK2') \
         mmSetParamValue('::keep_lig::color::theme', 'chain') \
         mmSetParamValue('::keep_all::color::theme', 'chain')",
        "t",
    )
    .unwrap();
    let pull = |name: &str| {
        h.with_graph(|g| {
            g.pull::<GetData<SceneCall>>(name, FrameRequest::default())
                .unwrap()
                .data
        })
    };
    let all = pull("::keep_all::objects");
    let lig = pull("::keep_lig::objects");
    let (ColorSource::PerGroup(ca), ColorSource::PerGroup(cl)) =
        (&all[0].style.color, &lig[0].style.color)
    else {
        panic!("per-atom colours")
    };
    let (Primitive::Spheres { centers: pa, .. }, Primitive::Spheres { centers: pl, .. }) =
        (&all[0].primitive, &lig[0].primitive)
    else {
        panic!("spheres")
    };
    assert!(!pl.is_empty());
    for (i, p) in pl.iter().enumerate() {
        let j = pa.iter().position(|q| q == p).unwrap();
        assert_eq!(
            cl[i], ca[j],
            "ligand atom {i} coloured as in the whole structure"
        );
    }
    // A bad selection names the module, the text and the column.
    h.run_code("mmSetParamValue('::keep_lig::selection', 'resname (')", "t")
        .unwrap();
    let err = h
        .with_graph(|g| {
            g.pull::<GetData<SceneCall>>("::keep_lig::objects", FrameRequest::default())
                .map(|_| ())
        })
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("keep_lig") && err.contains("resname (") && err.contains("column"),
        "{err}"
    );
}

#[test]
fn overpaint_recolours_a_subselection_without_rebuilding() {
    let h = host();
    h.run_code(
        &project(&file("1hvr.pdb"), &[("SpacefillRenderer", "over_sf")]),
        "p",
    )
    .unwrap();
    let colors = |h: &ScriptHost| {
        h.with_graph(|g| {
            let o = g
                .pull::<GetData<SceneCall>>("::over_sf::objects", FrameRequest::default())
                .unwrap()
                .data;
            let ColorSource::PerGroup(c) = &o[0].style.color else {
                panic!("per-atom colours")
            };
            c.clone()
        })
    };
    let before = colors(&h);
    h.run_code(
        "mmSetParamValue('::over_sf::overpaint::selection', 'resname XK2') \
         mmSetParamValue('::over_sf::overpaint::color', '#00FF00')",
        "t",
    )
    .unwrap();
    let after = colors(&h);
    let s = h.with_graph(|g| {
        g.pull::<GetData<ferromol_modules::StructureCall>>(
            "::loader::output",
            FrameRequest::default(),
        )
        .unwrap()
        .data
    });
    let mut painted = 0;
    for a in 0..s.atom_count() {
        if s.residues.name[s.atoms.residue[a] as usize].trim() == "XK2" {
            assert_eq!(after[a], [0.0, 1.0, 0.0, 1.0]);
            painted += 1;
        } else {
            assert_eq!(after[a], before[a]);
        }
    }
    assert!(painted > 10);
    assert_eq!(geometry_builds("over_sf"), 1);
    h.run_code(
        "mmSetParamValue('::over_sf::overpaint::selection', 'resname (')",
        "t",
    )
    .unwrap();
    let err = h
        .with_graph(|g| {
            g.pull::<GetData<SceneCall>>("::over_sf::objects", FrameRequest::default())
                .map(|_| ())
        })
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("overpaint::selection: selection `resname (`"),
        "{err}"
    );
}
