//! Trajectory controls: play, pause, step, speed, loop and a frame slider over the view's
//! `frame` parameter. Frames are read by the graph thread; playback waits for each.

use crate::app::ViewerApp;
use ferromol_core::ParamValue;

impl ViewerApp {
    fn frame_path(&self) -> Option<String> {
        self.snapshot.first_view().map(|v| format!("::{v}::frame"))
    }

    /// The frame the view shows.
    pub fn current_frame(&self) -> i64 {
        self.frame_path()
            .and_then(|p| self.snapshot.param(&p).map(|p| p.value.clone()))
            .and_then(|v| match v {
                ParamValue::Int(i) => Some(i),
                _ => None,
            })
            .unwrap_or(0)
    }

    /// Shows frame `f` (clamped or wrapped by the caller), without an undo step.
    pub fn go_to_frame(&mut self, f: i64) {
        let last = self.frame_count.max(1) as i64 - 1;
        if let Some(p) = self.frame_path() {
            self.set_param_untracked(&p, ParamValue::Int(f.clamp(0, last)));
        }
    }

    /// Advances playback when the previous frame has arrived and its time has come.
    pub(crate) fn playback_step(&mut self) {
        if !self.playback.playing || self.frame_count <= 1 {
            return;
        }
        if self.now - self.playback.last_step < 1.0 / self.playback.fps.max(0.1) as f64
            || self.working()
        {
            return;
        }
        self.playback.last_step = self.now;
        let next = self.current_frame() + 1;
        if next >= self.frame_count as i64 {
            if self.playback.looping {
                self.go_to_frame(0);
            } else {
                self.playback.playing = false;
            }
        } else {
            self.go_to_frame(next);
        }
    }

    pub(crate) fn trajectory_controls(&mut self, ui: &mut egui::Ui) {
        let last = self.frame_count as i64 - 1;
        let mut frame = self.current_frame();
        ui.horizontal(|ui| {
            if ui.button("⏮").on_hover_text("first frame").clicked() {
                self.go_to_frame(0);
            }
            if ui.button("◀").on_hover_text("previous frame").clicked() {
                self.go_to_frame(frame - 1);
            }
            let play = if self.playback.playing { "⏸" } else { "▶" };
            if ui
                .button(play)
                .on_hover_text("play / pause (Space)")
                .clicked()
            {
                self.playback.playing = !self.playback.playing;
            }
            if ui.button("▶|").on_hover_text("next frame").clicked() {
                self.go_to_frame(frame + 1);
            }
            if ui.button("⏭").on_hover_text("last frame").clicked() {
                self.go_to_frame(last);
            }
            if ui
                .add(egui::Slider::new(&mut frame, 0..=last).text("frame"))
                .changed()
            {
                self.go_to_frame(frame);
            }
            ui.add(
                egui::DragValue::new(&mut self.playback.fps)
                    .range(0.5..=120.0)
                    .suffix(" fps"),
            );
            ui.checkbox(&mut self.playback.looping, "loop");
            if self.busy.is_some() {
                ui.spinner();
            }
        });
    }
}
