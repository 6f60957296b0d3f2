//! The viewer's UI driven headlessly with egui_kittest: parameter panel, undo, graph editor.

mod common;

use common::{app, harness, scratch, settle};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use ferromol_core::ParamValue;

/// The vertical centre of the label showing exactly `text`.
fn row_of(h: &egui_kittest::Harness<'_, ferromol_viewer::ViewerApp>, text: &str) -> f32 {
    h.get_by(|n| n.role() == Role::Label && n.value().as_deref() == Some(text))
        .rect()
        .center()
        .y
}

/// Whether a label shows `text`, marked as changed or not.
fn has_label(h: &egui_kittest::Harness<'_, ferromol_viewer::ViewerApp>, text: &str) -> bool {
    let marked = format!("• {text}");
    let found = h
        .query_all_by(|n| {
            n.role() == Role::Label && n.value().is_some_and(|v| v == text || v == marked)
        })
        .next()
        .is_some();
    found
}

#[test]
fn parameter_panel_lists_every_module_and_its_parameters() {
    let mut h = harness(app(&scratch("panel")));
    settle(&mut h, "the graph", |a| a.snapshot.modules.len() == 3);
    h.step();
    for title in [
        "::view (View3D)",
        "::loader (StructureLoader)",
        "::repr (SpacefillRenderer)",
    ] {
        h.get_by_label_contains(title);
    }
    // Grouped parameters sit under their group's header.
    for group in ["camera", "post", "quality"] {
        assert!(
            h.query_all_by_label(group).next().is_some(),
            "no group `{group}`"
        );
    }
    for label in ["fov", "fog", "filename", "background", "ssao"] {
        assert!(has_label(&h, label), "no `{label}` in the parameter panel");
    }
    // Ctrl+P focuses the search field; typing narrows the panel to matching parameters.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    h.run_steps(2);
    h.event(egui::Event::Text("fov".into()));
    h.run_steps(3);
    assert!(has_label(&h, "fov"));
    assert!(!has_label(&h, "fog"), "search left `fog`");
    assert!(!has_label(&h, "filename"), "search left `filename`");
}

#[test]
fn editing_a_value_changes_the_graph_and_undo_restores_it() {
    let mut h = harness(app(&scratch("edit")));
    settle(&mut h, "the graph", |a| {
        a.snapshot.param("::view::fog").is_some()
    });
    h.step();
    assert_eq!(h.state().graph_param("::view::fog").unwrap(), "true");
    // The checkbox in the row of the `fog` label.
    let y = row_of(&h, "fog");
    let boxes: Vec<_> = h.query_all_by_role(Role::CheckBox).collect();
    let row = boxes
        .iter()
        .min_by(|a, b| {
            (a.rect().center().y - y)
                .abs()
                .total_cmp(&(b.rect().center().y - y).abs())
        })
        .expect("checkboxes in the panel");
    row.click();
    h.run_steps(3);
    assert_eq!(h.state().graph_param("::view::fog").unwrap(), "false");
    // The row is marked as changed from its default.
    row_of(&h, "• fog");
    assert_eq!(h.state().undo.undo_len(), 1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(3);
    assert_eq!(h.state().graph_param("::view::fog").unwrap(), "true");
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run_steps(3);
    assert_eq!(h.state().graph_param("::view::fog").unwrap(), "false");
    // A typed value reaches the graph through the same queue.
    h.state_mut()
        .set_param("::view::camera::fov", ParamValue::Float(30.0), false);
    h.run_steps(2);
    assert_eq!(h.state().graph_param("::view::camera::fov").unwrap(), "30");
}

#[test]
fn graph_editor_refuses_an_incompatible_connection() {
    let mut h = harness(app(&scratch("editor")));
    settle(&mut h, "the graph", |a| a.snapshot.modules.len() == 3);
    h.get_by_label("Graph").click();
    h.run_steps(3);
    // Nodes show the modules, pins their slots.
    h.get_by_label("::loader (StructureLoader)");
    h.get_by_label_contains("chain? (SceneCall)");
    let calls = h.state().snapshot.calls.len();
    let out = |a: &ferromol_viewer::ViewerApp, m: &str, s: &str| {
        a.snapshot.module(m).unwrap().info.callee_index(s).unwrap()
    };
    let inp = |a: &ferromol_viewer::ViewerApp, m: &str, s: &str| {
        a.snapshot.module(m).unwrap().info.caller_index(s).unwrap()
    };
    // A structure into the view's scene input: different call types.
    let (o, i) = (
        out(h.state(), "loader", "output"),
        inp(h.state(), "view", "objects"),
    );
    h.state_mut().editor_connect(("loader", o), ("view", i));
    h.run_steps(3);
    let refusal = "cannot connect ::loader::output (StructureCall) to ::view::objects (SceneCall)";
    // Shown in the editor (and in the log).
    assert!(h.query_all_by_label_contains(refusal).next().is_some());
    assert_eq!(h.state().snapshot.calls.len(), calls);
    // A compatible connection goes through the queue to the graph.
    h.state_mut().command(ferromol_core::Command::CreateModule {
        type_name: "AtomSelection".into(),
        name: "sel".into(),
    });
    settle(&mut h, "the new module", |a| {
        a.snapshot.module("sel").is_some()
    });
    let i = inp(h.state(), "sel", "input");
    h.state_mut().editor_connect(("loader", o), ("sel", i));
    settle(&mut h, "the new call", |a| {
        a.snapshot.calls.len() == calls + 1
    });
}
