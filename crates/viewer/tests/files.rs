//! Opening files in the viewer UI, driven headlessly with egui_kittest: drag and drop, the
//! recent-files menu and its list on disk, the file dialog (File → Open and a path
//! parameter's "…" button), and saving and loading projects with Ctrl+S and Ctrl+L.

mod common;

use common::{app, app_with, harness, hvr, options, scratch, settle};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use ferromol_viewer::snapshot::GraphSnapshot;
use ferromol_viewer::ViewerApp;
use std::path::{Path, PathBuf};

fn orc() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/structures/1orc.pdb")
}

/// Whether the graph was made from a file named `name`.
fn shows(a: &ViewerApp, name: &str) -> bool {
    a.source().is_some_and(|s| s.ends_with(name)) && !a.snapshot.modules.is_empty()
}

/// Types `text` into the text field labelled `label`, replacing what it held.
fn type_into(h: &mut Harness<'_, ViewerApp>, label: &str, text: &str) {
    h.get_by(|n| n.role() == Role::TextInput && n.label().as_deref() == Some(label))
        .focus();
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    h.get_by(|n| n.role() == Role::TextInput && n.label().as_deref() == Some(label))
        .type_text(text);
    h.run_steps(2);
}

/// Chooses `path` in the open file dialog titled `title`.
fn choose(h: &mut Harness<'_, ViewerApp>, title: &str, path: &Path) {
    assert!(
        h.query_all_by_label(title).next().is_some(),
        "no dialog `{title}`"
    );
    type_into(h, "file:", &path.display().to_string());
    h.get_by_label("OK").click();
    h.run_steps(3);
    assert!(
        h.query_all_by_label(title).next().is_none(),
        "the dialog `{title}` stayed open"
    );
}

#[test]
fn a_dropped_file_opens_and_joins_the_recent_files() {
    let dir = scratch("drop");
    let recent = dir.join("config/recent.txt");
    let mut o = options(&dir, None);
    o.recent_file = Some(recent.clone());
    let mut h = harness(app_with(o));
    h.run_steps(2);
    // What egui-winit makes of winit's WindowEvent::DroppedFile.
    h.input_mut().dropped_files.push(egui::DroppedFile {
        path: Some(hvr()),
        ..Default::default()
    });
    settle(&mut h, "the dropped file", |a| shows(a, "1hvr.pdb"));
    let listed = std::fs::read_to_string(&recent).expect("the recent list is written");
    let first = listed.lines().next().unwrap_or_default();
    assert!(first.ends_with("1hvr.pdb"), "recent list: {listed}");
    drop(h);

    // A later viewer lists it under File → Open recent; choosing it opens it.
    let mut o = options(&dir, None);
    o.recent_file = Some(recent.clone());
    let mut h = harness(app_with(o));
    h.run_steps(2);
    assert!(h.state().source().is_none());
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Open recent").click();
    h.run_steps(2);
    h.get_by_label(first).click();
    settle(&mut h, "the recent file", |a| shows(a, "1hvr.pdb"));
    // Opening another puts it first, the older one second.
    h.input_mut().dropped_files.push(egui::DroppedFile {
        path: Some(orc()),
        ..Default::default()
    });
    settle(&mut h, "the second file", |a| shows(a, "1orc.pdb"));
    let listed = std::fs::read_to_string(&recent).unwrap();
    let lines: Vec<&str> = listed.lines().collect();
    assert_eq!(lines.len(), 2, "{listed}");
    assert!(lines[0].ends_with("1orc.pdb") && lines[1].ends_with("1hvr.pdb"));
}

#[test]
fn the_file_dialog_opens_a_file_and_sets_a_path_parameter() {
    let dir = scratch("dialog");
    let mut h = harness(app_with(options(&dir, None)));
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run_steps(2);
    choose(&mut h, "Open a structure, project or image", &hvr());
    settle(&mut h, "the chosen file", |a| shows(a, "1hvr.pdb"));
    h.run_steps(2);
    // The "…" beside the loader's file name opens the same dialog for the parameter.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    h.run_steps(2);
    h.event(egui::Event::Text("filename".into()));
    h.run_steps(3);
    let y = h
        .get_by(|n| {
            // Marked: the loader's file name differs from its (empty) default.
            n.role() == Role::Label && n.value().as_deref() == Some("• filename")
        })
        .rect()
        .center()
        .y;
    let browse = h
        .query_all_by_label("…")
        .min_by(|a, b| {
            (a.rect().center().y - y)
                .abs()
                .total_cmp(&(b.rect().center().y - y).abs())
        })
        .expect("a browse button");
    browse.click();
    h.run_steps(2);
    choose(&mut h, "Choose a file", &orc());
    let want = orc().display().to_string();
    assert_eq!(h.state().graph_param("::loader::filename").unwrap(), want);
    settle(&mut h, "the new file name in the panel", |a| {
        a.snapshot
            .param("::loader::filename")
            .is_some_and(|p| p.value.to_string_form() == want)
    });
    assert_eq!(
        h.state().undo.undo_len(),
        1,
        "the dialog's pick is one undo step"
    );
}

/// Modules, their types, calls and parameters apart from the camera (which the project
/// saves as the viewer showed it).
fn graph_of(s: &GraphSnapshot) -> Vec<String> {
    let mut out: Vec<String> = s
        .modules
        .iter()
        .map(|m| format!("module {} {}", m.name, m.info.name))
        .collect();
    out.extend(
        s.calls
            .iter()
            .map(|c| format!("call {} {:?} {:?}", c.call, c.caller, c.callee)),
    );
    out.extend(
        s.modules
            .iter()
            .flat_map(|m| &m.params)
            .filter(|p| !p.path.contains("::camera::"))
            .map(|p| format!("param {} = {}", p.path, p.value.to_string_form())),
    );
    out
}

#[test]
fn ctrl_s_saves_the_project_and_ctrl_l_loads_it_back() {
    let dir = scratch("project");
    let mut h = harness(app(&dir));
    settle(&mut h, "the graph", |a| a.snapshot.modules.len() == 3);
    // A change from the defaults that the project must keep.
    let background = ferromol_core::ParamValue::Color(ferromol_core::Color([0.2, 0.3, 0.4, 1.0]));
    let want = background.to_string_form();
    h.state_mut()
        .set_param("::view::background", background, false);
    settle(&mut h, "the new background", |a| {
        a.graph_param("::view::background").as_ref() == Ok(&want)
    });
    let saved = graph_of(&h.state().snapshot);
    let project = dir.join("saved.lua");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    choose(&mut h, "Save the project", &project);
    settle(&mut h, "the project file", |_| project.exists());
    let text = std::fs::read_to_string(&project).unwrap();
    assert!(text.contains("mmCreateModule"), "not a project:\n{text}");

    // Change the graph, then load the project back.
    h.state_mut().command(ferromol_core::Command::DeleteModule {
        name: "repr".into(),
    });
    settle(&mut h, "the deletion", |a| a.snapshot.modules.len() == 2);
    assert_ne!(graph_of(&h.state().snapshot), saved);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::L);
    h.run_steps(2);
    choose(&mut h, "Load a project", &project);
    settle(&mut h, "the loaded project", |a| {
        shows(a, "saved.lua") && a.snapshot.modules.len() == 3
    });
    assert_eq!(graph_of(&h.state().snapshot), saved);

    // With a project open, Ctrl+S writes it again without asking.
    std::fs::remove_file(&project).unwrap();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    assert!(h.query_all_by_label("Save the project").next().is_none());
    settle(&mut h, "the project written again", |_| project.exists());
}
