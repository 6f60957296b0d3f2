//! The transfer-function editor: a preview strip over a checkerboard (so opacity shows), one
//! draggable marker per control point under it, a click on the strip adds a point there, and
//! one row per point with its position, colour, opacity and a delete button.

use ferromol_core::param::{ControlPoint, Interpolation};
use ferromol_core::{Color, TransferFunction};

/// Width of the preview strip, points.
const STRIP_WIDTH: f32 = 220.0;
/// Height of the preview strip, points.
const STRIP_HEIGHT: f32 = 18.0;
/// Size of a point's marker under the strip.
const MARKER: egui::Vec2 = egui::vec2(10.0, 12.0);

/// The accessible name of point `i`'s marker (counted from 1, as shown).
pub fn marker_label(i: usize) -> String {
    format!("transfer point {}", i + 1)
}

/// The accessible name of point `i`'s delete button.
pub fn delete_label(i: usize) -> String {
    format!("delete transfer point {}", i + 1)
}

/// An edit of the function: the new value, and whether it continues a drag (one undo step).
pub struct TransferEdit {
    /// The edited function (points sorted by position).
    pub value: TransferFunction,
    /// Part of an ongoing drag.
    pub merge: bool,
}

fn color32(c: Color) -> egui::Color32 {
    let c = c.0.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
    egui::Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

/// Where point `i` may move to: between its neighbours, so the points stay sorted (and the
/// marker under the pointer stays the one dragged).
fn limits(points: &[ControlPoint], i: usize) -> (f32, f32) {
    let lo = if i == 0 { 0.0 } else { points[i - 1].x };
    let hi = points.get(i + 1).map_or(1.0, |p| p.x);
    (lo, hi)
}

/// The colour at position `x` (0..=1) of `tf`.
fn sample_at(tf: &TransferFunction, x: f32) -> Color {
    tf.sample(tf.range[0] + x * (tf.range[1] - tf.range[0]))
}

/// Inserts a point at `x` with the colour the function has there.
fn insert_point(tf: &mut TransferFunction, x: f32) {
    let color = sample_at(tf, x);
    let at = tf.points.partition_point(|p| p.x <= x);
    tf.points.insert(at, ControlPoint { x, color });
}

/// The middle of the widest gap between neighbouring points (where "add" puts a point).
fn widest_gap(tf: &TransferFunction) -> f32 {
    tf.points
        .windows(2)
        .max_by(|a, b| (a[1].x - a[0].x).total_cmp(&(b[1].x - b[0].x)))
        .map_or(0.5, |w| 0.5 * (w[0].x + w[1].x))
}

fn paint_strip(painter: &egui::Painter, rect: egui::Rect, tf: &TransferFunction) {
    let cell = STRIP_HEIGHT / 2.0;
    let (mut x, mut col) = (rect.left(), 0);
    while x < rect.right() {
        for row in 0..2 {
            let grey = if (col + row) % 2 == 0 { 200 } else { 140 };
            let r = egui::Rect::from_min_size(
                egui::pos2(x, rect.top() + row as f32 * cell),
                egui::vec2(cell.min(rect.right() - x), cell),
            );
            painter.rect_filled(r, 0.0, egui::Color32::from_gray(grey));
        }
        x += cell;
        col += 1;
    }
    let steps = 64;
    for s in 0..steps {
        let (a, b) = (s as f32 / steps as f32, (s + 1) as f32 / steps as f32);
        let r = egui::Rect::from_min_max(
            egui::pos2(rect.left() + a * rect.width(), rect.top()),
            egui::pos2(rect.left() + b * rect.width(), rect.bottom()),
        );
        painter.rect_filled(r, 0.0, color32(sample_at(tf, 0.5 * (a + b))));
    }
    painter.rect_stroke(
        rect,
        0.0,
        egui::Stroke::new(1.0, egui::Color32::DARK_GRAY),
        egui::StrokeKind::Outside,
    );
}

/// Draws the editor for `tf`; returns the edit the user made this frame.
pub fn transfer_editor(
    ui: &mut egui::Ui,
    id: egui::Id,
    tf: &TransferFunction,
) -> Option<TransferEdit> {
    let mut out = tf.clone();
    let mut changed = false;
    let mut merge = false;
    ui.vertical(|ui| {
        let spacing = std::mem::replace(&mut ui.spacing_mut().item_spacing.y, 0.0);
        let (bar, strip_r) =
            ui.allocate_exact_size(egui::vec2(STRIP_WIDTH, STRIP_HEIGHT), egui::Sense::click());
        // Markers sit in their own row, so grabbing one never counts as a click on the strip.
        let (row, _) = ui.allocate_exact_size(
            egui::vec2(STRIP_WIDTH, MARKER.y + 2.0),
            egui::Sense::hover(),
        );
        ui.spacing_mut().item_spacing.y = spacing;
        let strip_r = strip_r.on_hover_text("click to add a point; drag a marker to move it");
        strip_r.widget_info(|| {
            egui::WidgetInfo::labeled(egui::WidgetType::Other, true, "transfer function")
        });
        paint_strip(ui.painter(), bar, tf);
        let to_x = |px: f32| ((px - bar.left()) / bar.width()).clamp(0.0, 1.0);
        for i in 0..out.points.len() {
            let cx = bar.left() + out.points[i].x * bar.width();
            let rect = egui::Rect::from_center_size(
                egui::pos2(cx, row.top() + 1.0 + MARKER.y / 2.0),
                MARKER,
            );
            let r = ui.interact(rect, id.with(("marker", i)), egui::Sense::drag());
            r.widget_info(|| {
                egui::WidgetInfo::labeled(egui::WidgetType::DragValue, true, marker_label(i))
            });
            // Whether this drag already made an undo step (a drag-only widget starts
            // dragging on the press, before the point moves).
            let edited = id.with(("drag_edited", i));
            if r.drag_started() {
                ui.data_mut(|d| d.insert_temp(edited, false));
            }
            if r.dragged() {
                if let Some(p) = r.interact_pointer_pos() {
                    let (lo, hi) = limits(&out.points, i);
                    let x = to_x(p.x).clamp(lo, hi);
                    if x != out.points[i].x {
                        out.points[i].x = x;
                        changed = true;
                        merge = ui.data(|d| d.get_temp(edited)).unwrap_or(false);
                        ui.data_mut(|d| d.insert_temp(edited, true));
                    }
                }
            }
            let stroke = if r.hovered() || r.dragged() {
                egui::Stroke::new(2.0, ui.visuals().strong_text_color())
            } else {
                egui::Stroke::new(1.0, egui::Color32::DARK_GRAY)
            };
            let mut opaque = out.points[i].color;
            opaque.0[3] = 1.0;
            ui.painter().add(egui::Shape::convex_polygon(
                vec![
                    egui::pos2(rect.center().x, rect.top()),
                    egui::pos2(rect.right(), rect.bottom()),
                    egui::pos2(rect.left(), rect.bottom()),
                ],
                color32(opaque),
                stroke,
            ));
        }
        if strip_r.clicked() {
            if let Some(p) = strip_r.interact_pointer_pos() {
                insert_point(&mut out, to_x(p.x));
                changed = true;
            }
        }
        let mut remove = None;
        let n = out.points.len();
        for i in 0..n {
            ui.horizontal(|ui| {
                let (lo, hi) = limits(&out.points, i);
                let p = &mut out.points[i];
                let r = ui
                    .add(egui::DragValue::new(&mut p.x).range(lo..=hi).speed(0.005))
                    .on_hover_text("position (0 to 1)");
                if r.changed() {
                    changed = true;
                    merge |= r.dragged() && !r.drag_started();
                }
                changed |= ui
                    .color_edit_button_rgba_unmultiplied(&mut p.color.0)
                    .changed();
                ui.label("α");
                let r = ui.add(
                    egui::DragValue::new(&mut p.color.0[3])
                        .range(0.0..=1.0)
                        .speed(0.01),
                );
                if r.changed() {
                    changed = true;
                    merge |= r.dragged() && !r.drag_started();
                }
                if n > 2 {
                    let r = ui.small_button("✖").on_hover_text("delete the point");
                    r.widget_info(|| {
                        egui::WidgetInfo::labeled(egui::WidgetType::Button, true, delete_label(i))
                    });
                    if r.clicked() {
                        remove = Some(i);
                    }
                }
            });
        }
        if let Some(i) = remove {
            out.points.remove(i);
            changed = true;
        }
        ui.horizontal(|ui| {
            if ui.small_button("add point").clicked() {
                let x = widest_gap(&out);
                insert_point(&mut out, x);
                changed = true;
            }
            let mut step = out.interpolation == Interpolation::Step;
            if ui.checkbox(&mut step, "step").changed() {
                out.interpolation = if step {
                    Interpolation::Step
                } else {
                    Interpolation::Linear
                };
                changed = true;
            }
        });
    });
    if !changed || out == *tf {
        return None;
    }
    out.points.sort_by(|a, b| a.x.total_cmp(&b.x));
    Some(TransferEdit { value: out, merge })
}
