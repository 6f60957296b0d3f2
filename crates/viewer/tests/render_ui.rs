//! The whole viewer drawn headlessly by egui_kittest's wgpu renderer (lavapipe in CI): the
//! 3D view shows the molecule beside the panels, and a click in it selects a residue.

mod common;

use common::{app, app_on, scratch, settle, shared_render_state};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use ferromol_viewer::ViewerApp;

fn non_white(img: &[u8], width: u32, rect: egui::Rect) -> f64 {
    let (mut hit, mut all) = (0usize, 0usize);
    for y in rect.top() as u32..rect.bottom() as u32 {
        for x in rect.left() as u32..rect.right() as u32 {
            let i = ((y * width + x) * 4) as usize;
            let d: u32 = (0..3).map(|k| 255 - img[i + k] as u32).sum();
            hit += (d > 24) as usize;
            all += 1;
        }
    }
    hit as f64 / all.max(1) as f64
}

#[test]
fn molecule_and_panels_render_and_a_click_selects() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(
            |ui, app: &mut ViewerApp| app.ui(ui),
            app(&scratch("render")),
        );
    settle(&mut h, "the first 3D frame", |a| {
        a.frame().is_some() && a.render_status().1.is_none() || a.render_status().1.is_some()
    });
    if let (_, Some(f)) = h.state().render_status() {
        panic!("the viewer has no renderer: {f}");
    }
    settle(&mut h, "the structure", |a| a.snapshot.modules.len() == 3);
    h.run_steps(3);
    let img = h.render().expect("kittest renders with wgpu");
    let (w, raw) = (img.width(), img.as_raw().clone());
    let view = h.state().view_rect().shrink(20.0);
    assert!(
        view.width() > 400.0 && view.height() > 200.0,
        "view rect {view:?}"
    );
    let molecule = non_white(&raw, w, view);
    assert!(
        molecule > 0.05,
        "the 3D view shows {:.1} % non-background",
        molecule * 100.0
    );
    // The parameter panel on the left is egui's panel, not the white 3D background.
    let panel = egui::Rect::from_min_max(
        egui::pos2(5.0, 200.0),
        egui::pos2(view.left() - 40.0, 600.0),
    );
    assert!(
        non_white(&raw, w, panel) > 0.9,
        "no parameter panel on the left"
    );
    // Clicking the middle of the molecule selects the residue there.
    let c = h.state().view_rect().center();
    h.hover_at(c);
    h.run_steps(2);
    h.event(egui::Event::PointerButton {
        pos: c,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    h.event(egui::Event::PointerButton {
        pos: c,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    settle(&mut h, "a selection", |a| !a.selection.atoms.is_empty());
    let hovered = h.state().hovered().cloned();
    assert!(hovered.is_some(), "hovering the molecule names no atom");
    // A residue of 1hvr: at most a few dozen atoms, all in one residue.
    assert!(h.state().selection.atoms.len() < 40);
}

#[test]
fn view_on_the_ui_device_is_shown_without_a_cpu_copy() {
    let gpu = shared_render_state();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            gpu.clone(),
        ))
        .build_ui_state(
            |ui, app: &mut ViewerApp| app.ui(ui),
            app_on(&scratch("shared-texture"), Some(gpu)),
        );
    settle(&mut h, "the first 3D frame", |a| {
        a.frame().is_some() || a.render_status().1.is_some()
    });
    if let (_, Some(f)) = h.state().render_status() {
        panic!("the viewer has no renderer: {f}");
    }
    settle(&mut h, "the structure", |a| a.snapshot.modules.len() == 3);
    h.run_steps(3);
    let f = h.state().frame().expect("a frame").clone();
    assert!(f.image.is_none(), "the frame went through the CPU");
    let tex = f.texture.expect("the frame is a texture");
    let px = h.state().view_rect().size() * h.ctx.pixels_per_point();
    assert_eq!(
        (tex.width(), tex.height()),
        (px.x.round() as u32, px.y.round() as u32)
    );
    // The status bar shows CPU and GPU frame times (n/a without timestamp queries).
    let stats = h.state().stats.label();
    let gpu = match f.gpu_ms {
        Some(g) => format!("GPU frame {g:.1} ms"),
        None => "GPU frame n/a".to_string(),
    };
    assert!(stats.contains("CPU: UI") && stats.contains(&gpu), "{stats}");
    assert!(f.render_ms > 0.0);
    h.run_steps(1);
    // Panics unless the status bar shows it.
    h.get_by_label_contains("GPU frame");
    let img = h.render().expect("kittest renders with wgpu");
    let view = h.state().view_rect().shrink(20.0);
    let molecule = non_white(img.as_raw(), img.width(), view);
    assert!(
        molecule > 0.05,
        "the 3D view shows {:.1} % non-background",
        molecule * 100.0
    );
}
