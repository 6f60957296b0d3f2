//! The 3D view: the render thread's newest frame shown as a texture, mouse and keys turned
//! into camera moves and picks.

use crate::app::ViewerApp;
use crate::engine::render_thread::PickPurpose;
use egui::{Key, PointerButton};

/// The 3D view's texture in egui: the render thread's own texture on a shared device, or an
/// egui texture the read-back image is uploaded to.
#[derive(Default)]
pub(crate) struct ViewTexture {
    /// Frame number shown.
    number: Option<u64>,
    /// The registered native texture and the render thread's texture generation.
    native: Option<(u64, egui::TextureId)>,
    /// The egui texture of read-back frames.
    cpu: Option<egui::TextureHandle>,
    /// What the view paints.
    shown: Option<egui::TextureId>,
}

impl ViewerApp {
    pub(crate) fn viewport(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let ppp = ui.ctx().pixels_per_point();
        // HiDPI: draw at physical pixels, show at logical size.
        let size = (
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        );
        self.view_size = size;
        self.view_rect = rect;
        self.render.set_size(size);
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        self.update_texture(ui.ctx());
        match self.texture.shown {
            Some(id) => {
                let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                ui.painter().image(id, rect, uv, egui::Color32::WHITE);
            }
            None => {
                ui.painter()
                    .rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
                let text = match (&self.busy, self.render.status()) {
                    (_, (_, Some(f))) => f,
                    (Some(b), _) => format!("{b}…"),
                    _ if self.snapshot.modules.is_empty() => {
                        "Open a structure or project (Ctrl+O), or drop a file here".into()
                    }
                    _ => "drawing…".into(),
                };
                ui.painter().text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    text,
                    egui::FontId::proportional(18.0),
                    ui.visuals().text_color(),
                );
            }
        }
        self.view_input(ui, &response, rect, ppp);
        if let (Some(h), true) = (&self.hover, response.hovered()) {
            let pos = response.hover_pos().unwrap_or(rect.center()) + egui::vec2(14.0, 14.0);
            let galley = ui.painter().layout_no_wrap(
                h.label(),
                egui::FontId::proportional(13.0),
                egui::Color32::WHITE,
            );
            let bg = egui::Rect::from_min_size(pos, galley.size()).expand(4.0);
            ui.painter()
                .rect_filled(bg, 3.0, egui::Color32::from_black_alpha(190));
            ui.painter().galley(pos, galley, egui::Color32::WHITE);
        }
    }

    fn update_texture(&mut self, ctx: &egui::Context) {
        let Some(f) = &self.frame else {
            return;
        };
        let t = &mut self.texture;
        if t.number == Some(f.number) {
            return;
        }
        t.number = Some(f.number);
        if let (Some(tex), Some(gpu)) = (&f.texture, &self.gpu) {
            // The frame is already on egui's device: point egui at it (again only when the
            // render thread made a new texture, on resizes).
            if t.native.is_some_and(|(g, _)| g == f.texture_gen) {
                return;
            }
            let view = tex.create_view(&Default::default());
            let mut r = gpu.renderer.write();
            let id = match t.native {
                Some((_, id)) => {
                    r.update_egui_texture_from_wgpu_texture(
                        &gpu.device,
                        &view,
                        wgpu::FilterMode::Linear,
                        id,
                    );
                    id
                }
                None => r.register_native_texture(&gpu.device, &view, wgpu::FilterMode::Linear),
            };
            t.native = Some((f.texture_gen, id));
            t.shown = Some(id);
            return;
        }
        let Some(img) = &f.image else {
            return;
        };
        let color = egui::ColorImage::from_rgba_unmultiplied(
            [img.width as usize, img.height as usize],
            &img.pixels,
        );
        match &mut t.cpu {
            Some(tex) => tex.set(color, egui::TextureOptions::LINEAR),
            None => t.cpu = Some(ctx.load_texture("3d-view", color, egui::TextureOptions::LINEAR)),
        }
        t.shown = t.cpu.as_ref().map(|h| h.id());
    }

    fn view_input(&mut self, ui: &egui::Ui, r: &egui::Response, rect: egui::Rect, ppp: f32) {
        let to_pixel = |p: egui::Pos2| {
            let q = (p - rect.min) * ppp;
            (q.x.max(0.0) as u32, q.y.max(0.0) as u32)
        };
        let h = rect.height() * ppp;
        let (mods, delta, scroll, dt) = ui.input(|i| {
            (
                i.modifiers,
                i.pointer.delta() * ppp,
                i.smooth_scroll_delta.y,
                i.stable_dt.min(0.1),
            )
        });
        if r.dragged_by(PointerButton::Primary) {
            if mods.shift {
                self.camera.roll(delta.x * 0.01);
            } else if mods.command {
                self.camera.pan(delta.x, delta.y, h);
            } else if mods.alt {
                self.camera.zoom(-delta.y * 0.05);
            } else {
                self.camera.orbit(delta.x, delta.y, h);
            }
        }
        if r.dragged_by(PointerButton::Secondary) || r.dragged_by(PointerButton::Middle) {
            self.camera.pan(delta.x, delta.y, h);
        }
        if r.hovered() && scroll != 0.0 {
            self.camera.zoom(scroll / 50.0);
        }
        if r.double_clicked() {
            if let Some(p) = r.interact_pointer_pos() {
                self.pick(to_pixel(p), PickPurpose::Focus);
            }
        } else if r.clicked() {
            if let Some(p) = r.interact_pointer_pos() {
                self.pick(to_pixel(p), PickPurpose::Select { extend: mods.shift });
            }
        }
        if let Some(p) = r.hover_pos() {
            let px = to_pixel(p);
            if self.ui_state.last_hover != Some(px) && !r.dragged() {
                self.ui_state.last_hover = Some(px);
                self.pick(px, PickPurpose::Hover);
            }
        } else if self.hover.is_some() && !r.hovered() {
            self.hover = None;
            self.update_overlay();
        }
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let keys = ui.input(|i| {
            (
                i.key_pressed(Key::R),
                i.key_pressed(Key::F),
                i.key_pressed(Key::Space),
                i.key_pressed(Key::ArrowLeft),
                i.key_pressed(Key::ArrowRight),
                [Key::W, Key::S, Key::D, Key::A, Key::E, Key::Q].map(|k| i.key_down(k)),
            )
        });
        let (reset, fly, play, prev, next, wasd) = keys;
        if reset {
            self.camera.reset(self.now);
        }
        if fly {
            self.camera.fly = !self.camera.fly;
        }
        if play && self.frame_count > 1 {
            self.playback.playing = !self.playback.playing;
        }
        if !self.camera.fly {
            if prev {
                self.go_to_frame(self.current_frame() - 1);
            }
            if next {
                self.go_to_frame(self.current_frame() + 1);
            }
        } else {
            let step = self.camera.fly_speed() * dt;
            let axis = |p: bool, n: bool| (p as i32 - n as i32) as f32 * step;
            let m = [
                axis(wasd[0], wasd[1]),
                axis(wasd[2], wasd[3]),
                axis(wasd[4], wasd[5]),
            ];
            if m != [0.0; 3] {
                self.camera.fly_move(m);
                ui.ctx().request_repaint();
            }
        }
    }
}

impl ViewerApp {
    /// What the render thread has sent to the GPU so far: geometry, styling and mark
    /// uploads (selection and hover must only ever add mark uploads).
    pub fn render_uploads(&self) -> ferromol_render::UploadStats {
        self.render.uploads()
    }
}
