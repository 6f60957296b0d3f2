//! Editing in the viewer UI, driven headlessly with egui_kittest: the transfer-function
//! editor, the graph editor (add from the searchable list, rename, delete), the sequence
//! panel's residue selection, and the view's transparency settings reaching the renderer.

mod common;

use common::{app, click_at, everything_app, harness, scratch, settle};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use ferromol_core::TransferFunction;
use ferromol_viewer::ui::graph_editor::CHOOSE_MODULE;
use ferromol_viewer::ui::transfer::{delete_label, marker_label};
use ferromol_viewer::ViewerApp;

/// The transfer function the graph itself holds.
fn graph_tf(h: &Harness<'_, ViewerApp>) -> TransferFunction {
    let text = h.state().graph_param("::all::tf").expect("the parameter");
    TransferFunction::from_json(&text).expect("a valid transfer function")
}

#[test]
fn the_transfer_function_editor_adds_moves_and_deletes_points() {
    let mut h = harness(everything_app(&scratch("transfer")));
    settle(&mut h, "the module", |a| {
        a.snapshot.param("::all::tf").is_some()
    });
    h.run_steps(2);
    assert_eq!(graph_tf(&h).points.len(), 2);

    // "add point" puts one in the middle of the widest gap, with the colour there.
    h.get_by_label("add point").click();
    h.run_steps(3);
    let tf = graph_tf(&h);
    assert_eq!(tf.points.len(), 3);
    assert!((tf.points[1].x - 0.5).abs() < 1e-6, "{:?}", tf.points);
    assert!(
        (tf.points[1].color.0[3] - 0.5).abs() < 0.01,
        "{:?}",
        tf.points
    );

    // Dragging the middle marker to the right moves the point; the drag is one undo step.
    let strip = h.get_by_label("transfer function").rect();
    let from = h.get_by_label(&marker_label(1)).rect().center();
    let to = egui::pos2(strip.left() + 0.8 * strip.width(), from.y);
    h.hover_at(from);
    h.run_steps(1);
    h.drag_at(from);
    h.run_steps(1);
    for k in 1..=4 {
        h.hover_at(from + (to - from) * (k as f32 / 4.0));
        h.run_steps(1);
    }
    h.drop_at(to);
    h.run_steps(3);
    let tf = graph_tf(&h);
    assert_eq!(tf.points.len(), 3);
    assert!((tf.points[1].x - 0.8).abs() < 0.02, "{:?}", tf.points);
    assert_eq!(h.state().undo.undo_len(), 2, "add + one drag");

    // A click on the strip adds a point where it was clicked.
    click_at(
        &h,
        egui::pos2(strip.left() + 0.25 * strip.width(), strip.center().y),
        egui::PointerButton::Primary,
    );
    h.run_steps(3);
    let tf = graph_tf(&h);
    assert_eq!(tf.points.len(), 4);
    assert!((tf.points[1].x - 0.25).abs() < 0.02, "{:?}", tf.points);

    // Deleting the point added last, then undoing, through the same queued commands.
    h.get_by_label(&delete_label(1)).click();
    h.run_steps(3);
    let tf = graph_tf(&h);
    assert_eq!(tf.points.len(), 3);
    assert!((tf.points[1].x - 0.8).abs() < 0.02, "{:?}", tf.points);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(3);
    assert_eq!(graph_tf(&h).points.len(), 4);
    // The parameter is marked as changed from its default.
    assert!(h
        .query_all_by(|n| n.role() == Role::Label && n.value().as_deref() == Some("• tf"))
        .next()
        .is_some());
}

#[test]
fn the_graph_editor_adds_renames_and_deletes_modules() {
    let mut h = harness(app(&scratch("graph-edit")));
    settle(&mut h, "the graph", |a| a.snapshot.modules.len() == 3);
    h.get_by_label("Graph").click();
    h.run_steps(3);
    // Right-click the background below the nodes: the list of module types.
    let hint = h.get_by_label_contains("Right-click the background").rect();
    let to_screen = editor_transform(&h);
    let nodes_bottom = h
        .query_all_by(|n| {
            // The nodes' pins, `slot (SomeCall)`, lowest in each node.
            n.role() == Role::Label && n.value().is_some_and(|v| v.ends_with("Call)"))
        })
        .map(|n| (to_screen * n.rect()).bottom())
        .fold(hint.bottom(), f32::max);
    // Where the nodes end is read through the editor's transform; should a node still lie
    // under the first point (another layout, another transform found first), a node menu
    // opens instead: close it and try lower, then further right.
    let candidates = [60.0, 120.0, 200.0]
        .into_iter()
        .flat_map(|dy| [40.0, 400.0, 700.0].map(|dx| (dx, dy)));
    let mut opened = false;
    for (dx, dy) in candidates {
        let pos = egui::pos2(hint.left() + dx, (nodes_bottom + dy).min(760.0));
        click_at(&h, pos, egui::PointerButton::Secondary);
        h.run_steps(3);
        if h.query_all_by_label("Add a module").next().is_some() {
            opened = true;
            break;
        }
        h.key_press(egui::Key::Escape);
        h.run_steps(2);
    }
    assert!(opened, "no background point opened the module list");
    let all_types = h.state().snapshot.module_types.len();
    assert!(h.query_all_by_role(Role::Button).count() >= all_types);
    // The search narrows the list.
    h.event(egui::Event::Text("atomsel".into()));
    h.run_steps(3);
    assert!(h.query_by_label("SpacefillRenderer").is_none());
    h.get_by_label("AtomSelection").click();
    settle(&mut h, "the new module", |a| {
        a.snapshot.module("atomselection").is_some()
    });
    h.run_steps(3);

    // The bar over the editor: choose the module, type its new name, rename.
    h.get_by(|n| {
        n.value().as_deref() == Some(CHOOSE_MODULE) || n.label().as_deref() == Some(CHOOSE_MODULE)
    })
    .click();
    h.run_steps(2);
    h.get_by_label("atomselection").click();
    h.run_steps(2);
    let field = |n: &egui_kittest::kittest::AccessKitNode<'_>| {
        n.role() == Role::TextInput && n.label().as_deref() == Some("new name")
    };
    h.get_by(field).focus();
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    h.get_by(field).type_text("picked");
    h.run_steps(2);
    h.get_by_label("Rename module").click();
    settle(&mut h, "the renamed module", |a| {
        a.snapshot.module("picked").is_some() && a.snapshot.module("atomselection").is_none()
    });
    h.run_steps(3);
    assert!(h
        .query_all_by_label_contains("::picked (AtomSelection)")
        .next()
        .is_some());
    // The node's own menu (right-click on it): rename, then delete.
    node_menu(&mut h, "::picked (AtomSelection)");
    let field = |n: &egui_kittest::kittest::AccessKitNode<'_>| {
        n.role() == Role::TextInput && n.label().as_deref() == Some("name")
    };
    h.get_by(field).focus();
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    h.get_by(field).type_text("chosen");
    h.run_steps(2);
    h.get_by_label("Rename").click();
    settle(&mut h, "the module renamed from its node", |a| {
        a.snapshot.module("chosen").is_some() && a.snapshot.module("picked").is_none()
    });
    h.run_steps(3);
    node_menu(&mut h, "::chosen (AtomSelection)");
    h.get_by_label("Delete").click();
    settle(&mut h, "the module deleted from its node", |a| {
        a.snapshot.module("chosen").is_none() && a.snapshot.modules.len() == 3
    });

    // The bar deletes too.
    h.state_mut().command(ferromol_core::Command::CreateModule {
        type_name: "AtomSelection".into(),
        name: "sel".into(),
    });
    settle(&mut h, "another module", |a| {
        a.snapshot.module("sel").is_some()
    });
    h.run_steps(2);
    h.get_by(|n| {
        n.value().as_deref() == Some(CHOOSE_MODULE) || n.label().as_deref() == Some(CHOOSE_MODULE)
    })
    .click();
    h.run_steps(2);
    h.get_by_label("sel").click();
    h.run_steps(2);
    h.get_by_label("Delete module").click();
    settle(&mut h, "the bar's deletion", |a| {
        a.snapshot.module("sel").is_none() && a.snapshot.modules.len() == 3
    });
}

/// From the graph editor's (panned and zoomed) space to the screen.
fn editor_transform(h: &Harness<'_, ViewerApp>) -> egui::emath::TSTransform {
    h.ctx.memory(|m| {
        m.to_global
            .values()
            .copied()
            .find(|t| *t != egui::emath::TSTransform::IDENTITY)
            .unwrap_or_default()
    })
}

/// Right-clicks the node titled `title`. Accesskit gives the node's rectangle in the
/// editor's own (panned and zoomed) space, so it goes through the editor layer's transform;
/// the title's start is used, as a node added at the right may reach past the window.
fn node_menu(h: &mut Harness<'_, ViewerApp>, title: &str) {
    let rect = h
        .get_by(|n| n.role() == Role::Label && n.value().as_deref() == Some(title))
        .rect();
    let at = editor_transform(h) * (rect.left_center() + egui::vec2(6.0, 0.0));
    h.hover_at(at);
    h.run_steps(4);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Secondary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.run_steps(2);
    }
    h.run_steps(3);
}

#[test]
fn clicking_residues_in_the_sequence_selects_them_and_shift_extends() {
    let mut h = harness(app(&scratch("sequence")));
    settle(&mut h, "the structure", |a| a.pick_structure().is_some());
    h.run_steps(3);
    let s = h.state().pick_structure().unwrap();
    let residue = |seq: i32| -> u32 {
        let c = (0..s.chain_count())
            .find(|&c| s.chains.author[c] == "A")
            .expect("chain A");
        s.chains.residues[c]
            .clone()
            .find(|&r| s.residues.seq_id[r as usize] == seq)
            .expect("the residue")
    };
    let (pro1, gln2, val3) = (residue(1), residue(2), residue(3));
    let selected = |h: &Harness<'_, ViewerApp>| -> Vec<u32> {
        [pro1, gln2, val3]
            .into_iter()
            .filter(|&r| h.state().selection.has_residue(&s, r))
            .collect()
    };
    // Pointer clicks on the letters; Shift held as a user would hold it.
    let click = |h: &mut Harness<'_, ViewerApp>, label: &str, shift: bool| {
        let node = h.get_by_label(label);
        if shift {
            node.click_modifiers(egui::Modifiers::SHIFT);
        } else {
            node.click();
        }
        h.run_steps(2);
    };
    click(&mut h, "A PRO 1", false);
    assert_eq!(selected(&h), vec![pro1]);
    let atoms = s.residues.atoms[pro1 as usize].len();
    assert_eq!(h.state().selection.atoms.len(), atoms);
    click(&mut h, "A GLN 2", true);
    assert_eq!(selected(&h), vec![pro1, gln2]);
    // A plain click starts over.
    click(&mut h, "A VAL 3", false);
    assert_eq!(selected(&h), vec![val3]);
    // The selection is graph state: the view's `marking::selection` names its atoms.
    let val3_atoms = s.residues.atoms[val3 as usize].clone();
    let want = ferromol_data::select::index_expression(val3_atoms);
    settle(&mut h, "the selection in the graph", |a| {
        a.graph_param("::view::marking::selection").ok().as_deref() == Some(want.as_str())
    });
    // Shift on a selected residue takes it out again.
    click(&mut h, "A VAL 3", true);
    assert!(selected(&h).is_empty());
    // And the other way round: a selection written into the parameter (by Lua, the
    // console or a project) becomes the viewer's selection.
    h.state_mut().set_param(
        "::view::marking::selection",
        ferromol_core::ParamValue::Text("chain A and resid 2".into()),
        false,
    );
    settle(&mut h, "the parameter's selection", |a| {
        a.selection.has_residue(&s, gln2)
            && a.selection.atoms.len() == s.residues.atoms[gln2 as usize].len()
    });
}

#[test]
fn the_views_transparency_settings_reach_the_renderer() {
    use ferromol_render::transparency::TransparencyMode;
    let mut h = harness(app(&scratch("transparency")));
    settle(&mut h, "the first frame or a renderer failure", |a| {
        a.frame().is_some() || a.render_status().1.is_some()
    });
    if let (_, Some(f)) = h.state().render_status() {
        panic!("the viewer has no renderer: {f}");
    }
    assert_eq!(
        h.state().frame().unwrap().transparency,
        Default::default(),
        "the view's defaults are the renderer's"
    );
    h.state_mut().set_param(
        "::view::transparency::mode",
        ferromol_core::ParamValue::Text("dpoit".into()),
        false,
    );
    h.state_mut().set_param(
        "::view::transparency::dpoit_iterations",
        ferromol_core::ParamValue::Int(4),
        false,
    );
    settle(&mut h, "a frame drawn with depth peeling", |a| {
        a.frame().is_some_and(|f| {
            f.transparency.mode == TransparencyMode::Dpoit && f.transparency.dpoit_iterations == 4
        })
    });
}
