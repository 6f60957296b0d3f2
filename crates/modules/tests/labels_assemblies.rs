//! `Assembly` and `Labels` in a graph: renderers behind an assembly draw one geometry with
//! the assembly's transforms (coloured by operator when asked), labels chain like any
//! renderer, bad input is a clear module error.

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

fn project(file: &str, assembly: &str, labels: &str) -> String {
    format!(
        r#"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("Assembly", "::assembly")
mmCreateModule("SpacefillRenderer", "::repr")
mmCreateModule("Labels", "::labels")
mmCreateCall("StructureCall", "::assembly::input", "::loader::output")
mmCreateCall("StructureCall", "::repr::input", "::assembly::output")
mmCreateCall("StructureCall", "::labels::input", "::assembly::output")
mmCreateCall("SceneCall", "::labels::chain", "::repr::objects")
mmCreateCall("SceneCall", "::view::objects", "::labels::objects")
mmSetParamValue("::loader::filename", "{}/../../../shared/data/structures/{file}")
mmSetParamValue("::assembly::id", "{assembly}")
mmSetParamValue("::assembly::color", "operator")
mmSetParamValue("::labels::level", "chain")
mmSetParamValue("::labels::selection", "{labels}")
"#,
        env!("CARGO_MANIFEST_DIR")
    )
}

const GREEN: [f32; 4] = [0.0, 1.0, 0.0, 1.0];

/// Checks that `c` colours every copy by `by_op` except the same groups in each copy, which
/// keep the overpaint green; returns how many groups are overpainted.
fn overpainted_per_copy(c: &ColorSource, by_op: &[[f32; 4]]) -> usize {
    let ColorSource::PerInstanceGroup { groups, colors } = c else {
        panic!("operator theme under overpaint: per instance and group, not {c:?}")
    };
    let n = *groups as usize;
    assert_eq!(colors.len(), n * by_op.len());
    let painted: Vec<bool> = colors[..n].iter().map(|c| *c == GREEN).collect();
    for (copy, op) in colors.chunks(n).zip(by_op) {
        for (c, p) in copy.iter().zip(&painted) {
            assert_eq!(c, if *p { &GREEN } else { op });
        }
    }
    painted.iter().filter(|p| **p).count()
}

#[test]
fn assembly_instances_reach_every_renderer() {
    let h = host();
    h.run_code(&project("3JQH.cif", "1", "protein"), "p")
        .unwrap();
    h.with_graph(|g| {
        let v = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap();
        let objs = &v.data.objects;
        assert_eq!(objs.len(), 2, "labels then spacefill");
        let Primitive::Text { labels, .. } = &objs[0].primitive else {
            panic!("labels first")
        };
        assert_eq!(labels.len(), 1, "one protein chain");
        assert_eq!(labels[0].text, "A");
        let Primitive::Spheres { centers, .. } = &objs[1].primitive else {
            panic!("spheres")
        };
        assert_eq!(centers.len(), 238, "one copy of chains A, B");
        for o in objs {
            assert_eq!(o.instances.len(), 24);
            if matches!(o.primitive, Primitive::Text { .. }) {
                assert!(matches!(o.style.color, ColorSource::Uniform(_)));
                continue;
            }
            let ColorSource::PerInstance(c) = &o.style.color else {
                panic!("coloured by operator")
            };
            assert_eq!(c.len(), 24);
            assert_ne!(c[0], c[1]);
        }
        // The view frames all 24 copies: far wider than one asymmetric unit.
        let b = v.data.bounds();
        assert!(
            b.radius() > 2.0 * objs[1].primitive.bounds(1.0).radius(),
            "{b:?}"
        );
    });
}

#[test]
fn bad_assembly_and_selection_are_module_errors() {
    let h = host();
    h.run_code(&project("3JQH.cif", "9", "all"), "p").unwrap();
    h.with_graph(|g| {
        let e = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no assembly `9`"), "{e}");
    });
    let h = host();
    h.run_code(&project("3JQH.cif", "asym", "resname ("), "p")
        .unwrap();
    h.with_graph(|g| {
        let e = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("selection `resname (`"), "{e}");
    });
}

#[test]
fn operator_colour_theme_colours_each_assembly_copy() {
    let h = host();
    let p = project("3JQH.cif", "1", "protein").replace(
        "mmSetParamValue(\"::assembly::color\", \"operator\")",
        "mmSetParamValue(\"::assembly::color\", \"theme\")",
    ) + "mmSetParamValue(\"::repr::color::theme\", \"operator\")\n";
    h.run_code(&p, "p").unwrap();
    let spheres = |h: &ScriptHost| {
        h.with_graph(|g| {
            let v = g
                .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
                .unwrap();
            v.data.objects[1].clone()
        })
    };
    let o = spheres(&h);
    assert_eq!(o.instances.len(), 24);
    let ColorSource::PerInstance(c) = &o.style.color else {
        panic!(
            "operator theme gives per-instance colours: {:?}",
            o.style.color
        )
    };
    // The colour-blind-safe category palette, one entry per operator in order.
    assert_eq!(c, &ferromol_compute::repr::operator_colors(24));
    let distinct: std::collections::HashSet<[u32; 4]> =
        c.iter().map(|x| x.map(f32::to_bits)).collect();
    assert!(distinct.len() >= 6, "{} distinct colours", distinct.len());
    // Overpaint on top of the operator theme: the painted atoms are green in every copy.
    h.run_code(
        "mmSetParamValue('::repr::overpaint::selection', 'name CA') \
         mmSetParamValue('::repr::overpaint::color', '#00FF00')",
        "o",
    )
    .unwrap();
    let o = spheres(&h);
    assert_eq!(o.instances.len(), 24);
    let painted =
        overpainted_per_copy(&o.style.color, &ferromol_compute::repr::operator_colors(24));
    let Primitive::Spheres { centers, .. } = &o.primitive else {
        panic!("spheres")
    };
    // 3JQH's chain A: 27 residues, one CA each, of 217 + 21 atoms.
    assert_eq!((painted, centers.len()), (27, 238));
    h.run_code("mmSetParamValue('::repr::overpaint::selection', '')", "o")
        .unwrap();
    assert!(matches!(
        spheres(&h).style.color,
        ColorSource::PerInstance(_)
    ));
    // Back to the chain theme: per-atom colours again, same instances.
    h.run_code("mmSetParamValue(\"::repr::color::theme\", \"chain\")", "c")
        .unwrap();
    let o = spheres(&h);
    assert_eq!(o.instances.len(), 24);
    assert!(matches!(o.style.color, ColorSource::PerGroup(_)));
}

#[test]
fn mixed_generator_assemblies_draw_one_geometry_per_generator() {
    let path = format!(
        "{}/../../../shared/data/structures/3JQH.cif",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let ops: Vec<String> = (1..=24).map(|i| i.to_string()).collect();
    let row = format!(
        "_pdbx_struct_assembly_gen.assembly_id       1 \n_pdbx_struct_assembly_gen.oper_expression   {} \n_pdbx_struct_assembly_gen.asym_id_list      A,B \n",
        ops.join(",")
    );
    assert!(text.contains(&row));
    // Chain A by the product (1-4)(5-6), chain B (waters) by operators 1 and 2.
    let edited = text.replace(
        &row,
        "loop_\n_pdbx_struct_assembly_gen.assembly_id\n_pdbx_struct_assembly_gen.oper_expression\n_pdbx_struct_assembly_gen.asym_id_list\n1 '(1-4)(5-6)' A\n1 1,2 B\n",
    );
    let dir = std::env::temp_dir().join(format!("ferromol-mixed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("3JQH-mixed.cif");
    std::fs::write(&file, edited).unwrap();
    let h = host();
    h.run_code(
        &format!(
            r#"
mmCreateView("main", "View3D", "::view")
mmCreateModule("StructureLoader", "::loader")
mmCreateModule("Assembly", "::assembly")
mmCreateModule("SpacefillRenderer", "::repr")
mmCreateModule("Labels", "::labels")
mmCreateCall("StructureCall", "::assembly::input", "::loader::output")
mmCreateCall("StructureCall", "::repr::input", "::assembly::output")
mmCreateCall("StructureCall", "::labels::input", "::assembly::output")
mmCreateCall("SceneCall", "::labels::chain", "::repr::objects")
mmCreateCall("SceneCall", "::view::objects", "::labels::objects")
mmSetParamValue("::loader::filename", "{}")
mmSetParamValue("::assembly::id", "1")
mmSetParamValue("::repr::color::theme", "operator")
mmSetParamValue("::repr::overpaint::selection", "name CA")
mmSetParamValue("::repr::overpaint::color", '#00FF00')
mmSetParamValue("::labels::level", "chain")
"#,
            file.display()
        ),
        "p",
    )
    .unwrap();
    h.with_graph(|g| {
        let v = g
            .pull::<GetData<ViewCall>>("::view::view", FrameRequest::default())
            .unwrap();
        // The labels' own objects come first, then the chained spheres'.
        let (labels, objs) = v.data.objects.split_at(2);
        assert_eq!(objs.len(), 2, "one sphere object per generator");
        // Each chain's label is drawn by its own generator's operators only.
        let texts = |o: &ferromol_data::scene::RenderObject| match &o.primitive {
            Primitive::Text { labels, .. } => labels.len(),
            p => panic!("text, not {p:?}"),
        };
        assert_eq!((texts(&labels[0]), labels[0].instances.len()), (1, 8));
        assert_eq!((texts(&labels[1]), labels[1].instances.len()), (1, 2));
        let count = |o: &ferromol_data::scene::RenderObject| match &o.primitive {
            Primitive::Spheres { centers, .. } => centers.len(),
            _ => panic!("spheres"),
        };
        // 3JQH: chain A 217 atoms (protein), chain B its 21 waters.
        assert_eq!((count(&objs[0]), objs[0].instances.len()), (217, 8));
        assert_eq!((count(&objs[1]), objs[1].instances.len()), (21, 2));
        let all = ferromol_compute::repr::operator_colors(10);
        // Each generator's copies take their own operators' colours, CA atoms stay green.
        assert_eq!(overpainted_per_copy(&objs[0].style.color, &all[0..8]), 27);
        let ColorSource::PerInstance(c) = &objs[1].style.color else {
            panic!("waters have no CA: per-operator colours")
        };
        assert_eq!(c, &all[8..10]);
    });
    std::fs::remove_dir_all(&dir).ok();
}
