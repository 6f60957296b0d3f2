//! The log panel.

use crate::app::ViewerApp;

impl ViewerApp {
    pub(crate) fn log_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.strong("Log");
            if let Some(e) = self.log.last_error() {
                ui.colored_label(ui.visuals().error_fg_color, &e.text);
            }
        });
        egui::ScrollArea::vertical()
            .id_salt("log")
            .stick_to_bottom(true)
            .auto_shrink([false, false])
            .show(ui, |ui| {
                for e in self.log.entries() {
                    let text = format!("{:8.2}s  {}", e.time, e.text);
                    if e.error {
                        ui.colored_label(ui.visuals().error_fg_color, text);
                    } else {
                        ui.label(text);
                    }
                }
            });
    }
}
