//! The parameter panel: every parameter of every module, grouped by module and group, with
//! search (Ctrl+P), undo/redo and "changed from default" marks.

use super::widgets::{self, WidgetAction};
use super::{BrowsePurpose, FileBrowser};
use crate::app::ViewerApp;
use crate::snapshot::ParamSnap;
use ferromol_core::{ParamKind, ParamValue};

/// The mark shown before a parameter that differs from its default.
pub const CHANGED_MARK: &str = "•";

/// Whether `p` matches the search text (path or description, any case).
pub fn matches(p: &ParamSnap, search: &str) -> bool {
    let s = search.trim().to_lowercase();
    s.is_empty()
        || p.path.to_lowercase().contains(&s)
        || p.spec.description.to_lowercase().contains(&s)
}

impl ViewerApp {
    /// Presses the button parameters whose hotkey was typed.
    pub(crate) fn button_hotkeys(&mut self, ui: &mut egui::Ui) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let mut pressed = Vec::new();
        for p in self.snapshot.modules.iter().flat_map(|m| &m.params) {
            if let ParamKind::Button { hotkey: Some(h) } = &p.spec.kind {
                if let Some(sc) = widgets::parse_hotkey(h) {
                    if ui.input_mut(|i| i.consume_shortcut(&sc)) {
                        pressed.push((p.path.clone(), p.value.clone()));
                    }
                }
            }
        }
        for (path, v) in pressed {
            self.set_param(&path, v, false);
        }
    }

    pub(crate) fn params_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let r = ui.add(
                egui::TextEdit::singleline(&mut self.ui_state.param_search)
                    .id(egui::Id::new("param_search"))
                    .hint_text("search parameters (Ctrl+P)")
                    .desired_width(180.0),
            );
            if std::mem::take(&mut self.ui_state.focus_search) {
                r.request_focus();
            }
            if ui
                .add_enabled(self.undo.undo_len() > 0, egui::Button::new("⟲ undo"))
                .on_hover_text("Ctrl+Z")
                .clicked()
            {
                self.undo();
            }
            if ui
                .add_enabled(self.undo.redo_len() > 0, egui::Button::new("⟳ redo"))
                .on_hover_text("Ctrl+Shift+Z")
                .clicked()
            {
                self.redo();
            }
        });
        ui.separator();
        let snapshot = std::sync::Arc::clone(&self.snapshot);
        let search = self.ui_state.param_search.clone();
        let mut actions: Vec<(String, WidgetAction)> = Vec::new();
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                if snapshot.modules.is_empty() {
                    ui.label("No modules yet: open a file (Ctrl+O) or drop one here.");
                }
                for m in &snapshot.modules {
                    let shown: Vec<&ParamSnap> = m
                        .params
                        .iter()
                        .filter(|p| !p.spec.hints.hidden && matches(p, &search))
                        .collect();
                    if shown.is_empty() && !search.is_empty() {
                        continue;
                    }
                    let changed = m.params.iter().filter(|p| !p.is_default).count();
                    let title = if changed > 0 {
                        format!("::{} ({}) {CHANGED_MARK}{changed}", m.name, m.info.name)
                    } else {
                        format!("::{} ({})", m.name, m.info.name)
                    };
                    egui::CollapsingHeader::new(title)
                        .id_salt(("module", &m.name))
                        .default_open(true)
                        .open(if search.is_empty() { None } else { Some(true) })
                        .show(ui, |ui| {
                            let mut groups: Vec<&str> = Vec::new();
                            for p in &shown {
                                if !groups.contains(&p.spec.group()) {
                                    groups.push(p.spec.group());
                                }
                            }
                            for g in groups {
                                let rows = shown.iter().filter(|p| p.spec.group() == g);
                                if g.is_empty() {
                                    param_grid(ui, &m.name, g, rows, &mut actions);
                                } else {
                                    egui::CollapsingHeader::new(g)
                                        .id_salt(("group", &m.name, g))
                                        .default_open(true)
                                        .show(ui, |ui| {
                                            param_grid(ui, &m.name, g, rows, &mut actions)
                                        });
                                }
                            }
                        });
                }
            });
        for (path, a) in actions {
            match a {
                WidgetAction::Set { value, merge } => self.set_param(&path, value, merge),
                WidgetAction::Browse => {
                    let current = self.snapshot.param(&path).map(|p| p.value.to_string_form());
                    let mut b = FileBrowser::new(BrowsePurpose::Param(path));
                    if let Some(dir) = current
                        .as_deref()
                        .map(std::path::Path::new)
                        .and_then(|p| p.parent())
                        .filter(|d| d.is_dir())
                    {
                        b.dir = dir.to_path_buf();
                    }
                    self.ui_state.file_dialog = Some(b);
                }
            }
        }
    }
}

fn param_grid<'a>(
    ui: &mut egui::Ui,
    module: &str,
    group: &str,
    rows: impl Iterator<Item = &'a &'a ParamSnap>,
    actions: &mut Vec<(String, WidgetAction)>,
) {
    egui::Grid::new(("params", module, group))
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            for p in rows {
                let short = p.spec.name.rsplit("::").next().unwrap_or(&p.spec.name);
                let text = if p.is_default {
                    egui::RichText::new(short)
                } else {
                    egui::RichText::new(format!("{CHANGED_MARK} {short}")).strong()
                };
                let label = ui
                    .label(text)
                    .on_hover_text(format!("{}\n{}", p.spec.description, p.path));
                let enabled = !p.spec.hints.read_only;
                let action = ui
                    .add_enabled_ui(enabled, |ui| widgets::param_widget(ui, p, label.id))
                    .inner;
                if let Some(a) = action {
                    actions.push((p.path.clone(), a));
                }
                let resettable = !p.is_default && !matches!(p.value, ParamValue::Button(_));
                if resettable
                    && ui
                        .small_button("↺")
                        .on_hover_text(format!("back to the default: {}", p.spec.default))
                        .clicked()
                {
                    actions.push((
                        p.path.clone(),
                        WidgetAction::Set {
                            value: p.spec.default.clone(),
                            merge: false,
                        },
                    ));
                } else if !resettable {
                    ui.label("");
                }
                ui.end_row();
            }
        });
}
