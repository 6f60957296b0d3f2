//! Selection and hover are drawn by the renderer's marking pass: changing them rebuilds no
//! representation, restyles nothing and uploads no geometry, only marks.

mod common;

use common::{app, scratch, settle};
use egui_kittest::Harness;
use ferromol_modules::geometry_builds;
use ferromol_viewer::ViewerApp;

fn click(h: &mut Harness<'_, ViewerApp>, pos: egui::Pos2, modifiers: egui::Modifiers) {
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers,
        });
        h.step();
    }
}

#[test]
fn selecting_and_hovering_only_update_marks() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(
            |ui, app: &mut ViewerApp| app.ui(ui),
            app(&scratch("marking")),
        );
    settle(&mut h, "the first 3D frame", |a| {
        a.frame().is_some() || a.render_status().1.is_some()
    });
    if let (_, Some(f)) = h.state().render_status() {
        panic!("the viewer has no renderer: {f}");
    }
    settle(&mut h, "the structure", |a| {
        a.snapshot.modules.len() == 3 && a.pick_structure().is_some()
    });
    h.run_steps(3);
    let builds = geometry_builds("repr");
    assert!(builds >= 1, "the representation never built");
    let before = h.state().render_uploads();
    assert!(before.geometry_uploads > 0);
    let c = h.state().view_rect().center();
    h.hover_at(c);
    settle(&mut h, "a hovered atom", |a| a.hovered().is_some());
    click(&mut h, c, egui::Modifiers::NONE);
    settle(&mut h, "a selection", |a| !a.selection.atoms.is_empty());
    let first = h.state().selection.atoms.len();
    // Shift-click on another residue extends the selection.
    let other = c + egui::vec2(25.0, 15.0);
    h.hover_at(other);
    h.run_steps(2);
    click(&mut h, other, egui::Modifiers::SHIFT);
    settle(&mut h, "the marks drawn", |a| {
        a.render_uploads().mark_uploads > before.mark_uploads + 1
    });
    let after = h.state().render_uploads();
    assert!(h.state().selection.atoms.len() >= first);
    assert_eq!(
        geometry_builds("repr"),
        builds,
        "the selection rebuilt geometry"
    );
    assert_eq!(after.geometry_uploads, before.geometry_uploads);
    assert_eq!(after.geometry_bytes, before.geometry_bytes);
    assert_eq!(after.style_uploads, before.style_uploads);
    // A post effect is a view parameter the frontend reads: it redraws, uploads nothing.
    assert!(!h.state().frame().unwrap().outlines);
    h.state_mut().set_param(
        "::view::post::outline",
        ferromol_core::ParamValue::Bool(true),
        false,
    );
    settle(&mut h, "a frame with outlines", |a| {
        a.frame().is_some_and(|f| f.outlines) && !a.working()
    });
    let post = h.state().render_uploads();
    assert_eq!(post.geometry_uploads, before.geometry_uploads);
    assert_eq!(post.style_uploads, before.style_uploads);
}
