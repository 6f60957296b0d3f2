//! One widget per parameter type: checkbox, slider or drag value with bounds, combo box,
//! text and path fields, colour picker, vector drags, button with its hotkey, transfer
//! function editor.

use crate::snapshot::ParamSnap;
use ferromol_core::{Color, ParamKind, ParamValue};

/// What a widget asks for: a new value, whether it continues a drag (one undo step), and
/// whether the path field wants a file dialog.
#[derive(Debug, Clone, PartialEq)]
pub enum WidgetAction {
    /// Set this value.
    Set {
        /// The new value.
        value: ParamValue,
        /// Part of an ongoing drag.
        merge: bool,
    },
    /// Open the file dialog for this path parameter.
    Browse,
}

/// Ranges wider than this get a drag value instead of a slider.
const SLIDER_SPAN: f64 = 1.0e4;

/// Parses `Ctrl+Shift+R`-style hotkeys.
pub fn parse_hotkey(text: &str) -> Option<egui::KeyboardShortcut> {
    let mut mods = egui::Modifiers::NONE;
    let mut key = None;
    for part in text.split('+').map(str::trim) {
        match part.to_ascii_lowercase().as_str() {
            "ctrl" | "cmd" | "command" => mods = mods.plus(egui::Modifiers::COMMAND),
            "shift" => mods = mods.plus(egui::Modifiers::SHIFT),
            "alt" => mods = mods.plus(egui::Modifiers::ALT),
            _ => key = egui::Key::from_name(part),
        }
    }
    key.map(|k| egui::KeyboardShortcut::new(mods, k))
}

fn set(value: ParamValue, r: &egui::Response) -> Option<WidgetAction> {
    r.changed().then(|| WidgetAction::Set {
        value,
        merge: r.dragged() && !r.drag_started(),
    })
}

/// Draws the widget of `p` after its label `label`; returns what the user did.
pub fn param_widget(ui: &mut egui::Ui, p: &ParamSnap, label: egui::Id) -> Option<WidgetAction> {
    let id = egui::Id::new(("param", &p.path));
    match (&p.spec.kind, &p.value) {
        (ParamKind::Bool, ParamValue::Bool(b)) => {
            let mut v = *b;
            let r = ui.checkbox(&mut v, "").labelled_by(label);
            set(ParamValue::Bool(v), &r)
        }
        (ParamKind::Int { min, max }, ParamValue::Int(i)) => {
            let mut v = *i;
            let span = (*max as f64) - (*min as f64);
            let r = if span <= SLIDER_SPAN && !p.spec.hints.drag {
                ui.add(egui::Slider::new(&mut v, *min..=*max))
            } else {
                ui.add(egui::DragValue::new(&mut v).range(*min..=*max))
            }
            .labelled_by(label);
            set(ParamValue::Int(v), &r)
        }
        (ParamKind::Float { min, max }, ParamValue::Float(f)) => {
            let mut v = *f;
            let finite = min.is_finite() && max.is_finite() && max - min <= SLIDER_SPAN;
            let r = if finite && !p.spec.hints.drag {
                let mut s = egui::Slider::new(&mut v, *min..=*max);
                if let Some(step) = p.spec.hints.step {
                    s = s.step_by(step);
                }
                ui.add(s)
            } else {
                let speed = p.spec.hints.step.unwrap_or(0.1);
                ui.add(egui::DragValue::new(&mut v).range(*min..=*max).speed(speed))
            }
            .labelled_by(label);
            set(ParamValue::Float(v), &r)
        }
        (ParamKind::Enum { options }, ParamValue::Text(t)) => {
            let mut chosen = None;
            egui::ComboBox::from_id_salt(id)
                .selected_text(t.as_str())
                .show_ui(ui, |ui| {
                    for o in options {
                        if ui.selectable_label(o == t, o.as_str()).clicked() && o != t {
                            chosen = Some(o.clone());
                        }
                    }
                });
            chosen.map(|c| WidgetAction::Set {
                value: ParamValue::Text(c),
                merge: false,
            })
        }
        (ParamKind::FlexEnum { suggestions }, ParamValue::Text(t)) => {
            let mut out = text_field(ui, id, t, label);
            egui::ComboBox::from_id_salt(id.with("suggest"))
                .selected_text("")
                .width(16.0)
                .show_ui(ui, |ui| {
                    for s in suggestions {
                        if ui.selectable_label(s == t, s.as_str()).clicked() {
                            out = Some(WidgetAction::Set {
                                value: ParamValue::Text(s.clone()),
                                merge: false,
                            });
                        }
                    }
                });
            out
        }
        (ParamKind::String, ParamValue::Text(t)) => text_field(ui, id, t, label),
        (ParamKind::FilePath { .. }, ParamValue::Text(t)) => {
            let mut out = None;
            ui.horizontal(|ui| {
                if ui.button("…").on_hover_text("browse").clicked() {
                    out = Some(WidgetAction::Browse);
                }
                if let Some(a) = text_field(ui, id, t, label) {
                    out = Some(a);
                }
            });
            out
        }
        (ParamKind::Color, ParamValue::Color(c)) => {
            let mut v = c.0;
            let r = ui
                .color_edit_button_rgba_unmultiplied(&mut v)
                .labelled_by(label);
            set(ParamValue::Color(Color(v)), &r)
        }
        (ParamKind::Vec2, ParamValue::Vec2(v)) => {
            vector(ui, v, label).map(|(v, m)| WidgetAction::Set {
                value: ParamValue::Vec2(v),
                merge: m,
            })
        }
        (ParamKind::Vec3, ParamValue::Vec3(v)) => {
            vector(ui, v, label).map(|(v, m)| WidgetAction::Set {
                value: ParamValue::Vec3(v),
                merge: m,
            })
        }
        (ParamKind::Vec4, ParamValue::Vec4(v)) => {
            vector(ui, v, label).map(|(v, m)| WidgetAction::Set {
                value: ParamValue::Vec4(v),
                merge: m,
            })
        }
        (ParamKind::Button { hotkey }, ParamValue::Button(n)) => {
            let text = match hotkey {
                Some(h) => format!("press ({h})"),
                None => "press".to_string(),
            };
            ui.button(text)
                .labelled_by(label)
                .clicked()
                .then_some(WidgetAction::Set {
                    value: ParamValue::Button(*n),
                    merge: false,
                })
        }
        (ParamKind::TransferFunction, ParamValue::Transfer(tf)) => {
            super::transfer::transfer_editor(ui, id, tf).map(|e| WidgetAction::Set {
                value: ParamValue::Transfer(e.value),
                merge: e.merge,
            })
        }
        (_, v) => {
            ui.label(v.to_string_form());
            None
        }
    }
}

/// A text field that commits on Enter or when it loses focus (not on every keystroke, which
/// would reload a file per letter typed).
fn text_field(
    ui: &mut egui::Ui,
    id: egui::Id,
    value: &str,
    label: egui::Id,
) -> Option<WidgetAction> {
    let buf_id = id.with("buffer");
    let mut text: String = ui
        .data_mut(|d| d.get_temp::<String>(buf_id))
        .unwrap_or_else(|| value.to_string());
    let r = ui
        .add(
            egui::TextEdit::singleline(&mut text)
                .id(id)
                .desired_width(180.0),
        )
        .labelled_by(label);
    if r.has_focus() {
        ui.data_mut(|d| d.insert_temp(buf_id, text.clone()));
        return None;
    }
    ui.data_mut(|d| d.remove::<String>(buf_id));
    let commit = r.lost_focus() && text != value;
    commit.then_some(WidgetAction::Set {
        value: ParamValue::Text(text),
        merge: false,
    })
}

fn vector<const N: usize>(
    ui: &mut egui::Ui,
    v: &[f32; N],
    label: egui::Id,
) -> Option<([f32; N], bool)> {
    let mut out = *v;
    let mut changed = None;
    ui.horizontal(|ui| {
        for x in out.iter_mut() {
            let r = ui
                .add(egui::DragValue::new(x).speed(0.1))
                .labelled_by(label);
            if r.changed() {
                changed = Some(r.dragged() && !r.drag_started());
            }
        }
    });
    changed.map(|m| (out, m))
}
