//! The egui user interface: menu, panels, 3D view, graph editor, dialogs. Everything here
//! runs on the UI thread and only reads snapshots or sends requests.

mod file_browser;
pub mod graph_editor;
mod help;
mod log_panel;
pub mod params;
pub mod sequence;
mod trajectory;
pub mod transfer;
pub(crate) mod viewport;
pub mod widgets;

pub use file_browser::{BrowsePurpose, FileBrowser};

use crate::app::ViewerApp;
use egui::{Key, KeyboardShortcut, Modifiers};
use std::time::Instant;

/// What the central area shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tab {
    /// The 3D view.
    #[default]
    View,
    /// The module graph editor.
    Graph,
}

/// Panel visibility, search text, open dialogs.
pub struct UiState {
    /// The central tab.
    pub tab: Tab,
    /// Parameter panel shown.
    pub show_params: bool,
    /// Sequence panel shown.
    pub show_sequence: bool,
    /// Log panel shown.
    pub show_log: bool,
    /// Help overlay shown.
    pub show_help: bool,
    /// Parameter search text.
    pub param_search: String,
    /// Focus the search field next frame (Ctrl+P).
    pub focus_search: bool,
    /// The open file dialog.
    pub file_dialog: Option<FileBrowser>,
    /// The graph editor's nodes and pending edits.
    pub graph_editor: graph_editor::GraphEditor,
    /// Where the pointer was at the last hover pick.
    pub last_hover: Option<(u32, u32)>,
}

impl Default for UiState {
    fn default() -> Self {
        UiState {
            tab: Tab::View,
            show_params: true,
            show_sequence: true,
            show_log: true,
            show_help: false,
            param_search: String::new(),
            focus_search: false,
            file_dialog: None,
            graph_editor: graph_editor::GraphEditor::default(),
            last_hover: None,
        }
    }
}

/// Ctrl (Cmd on macOS) + key.
const fn command(key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(Modifiers::COMMAND, key)
}

/// Open a file (Ctrl+O).
pub const OPEN: KeyboardShortcut = command(Key::O);
/// Save the project (Ctrl+S).
pub const SAVE: KeyboardShortcut = command(Key::S);
/// Load a project (Ctrl+L).
pub const LOAD: KeyboardShortcut = command(Key::L);
/// Search parameters (Ctrl+P).
pub const SEARCH: KeyboardShortcut = command(Key::P);
/// Undo a parameter change (Ctrl+Z).
pub const UNDO: KeyboardShortcut = command(Key::Z);
/// Redo (Ctrl+Shift+Z).
pub const REDO: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
/// Redo (Ctrl+Y).
pub const REDO_Y: KeyboardShortcut = command(Key::Y);

impl ViewerApp {
    /// Draws one frame of the whole UI into `ui` and handles its input.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let started = Instant::now();
        self.now = ui.input(|i| i.time);
        self.sync();
        self.shortcuts(ui);
        self.dropped_files(ui);
        self.window_captures(ui);
        self.playback_step();
        self.menu_bar(ui);
        self.status_bar(ui);
        if self.ui_state.show_log || self.frame_count > 1 {
            egui::Panel::bottom("bottom")
                .resizable(true)
                .default_size(150.0)
                .show(ui, |ui| {
                    if self.frame_count > 1 {
                        self.trajectory_controls(ui);
                        ui.separator();
                    }
                    if self.ui_state.show_log {
                        self.log_panel(ui);
                    }
                });
        }
        if self.ui_state.show_params {
            egui::Panel::left("parameters")
                .resizable(true)
                .default_size(330.0)
                .show(ui, |ui| self.params_panel(ui));
        }
        if self.ui_state.show_sequence && self.pick_source.is_some() {
            egui::Panel::top("sequence")
                .resizable(false)
                .show(ui, |ui| self.sequence_panel(ui));
        }
        egui::CentralPanel::no_frame().show(ui, |ui| match self.ui_state.tab {
            Tab::View => self.viewport(ui),
            Tab::Graph => self.graph_editor(ui),
        });
        self.dialogs(ui);
        let animating = self.camera.update(self.now);
        if animating {
            ui.ctx().request_repaint();
        } else if self.working() || self.playback.playing {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(30));
        }
        self.stats.add_ui(started.elapsed().as_secs_f64() * 1e3);
    }

    fn shortcuts(&mut self, ui: &mut egui::Ui) {
        let typing = ui.ctx().egui_wants_keyboard_input();
        let (open, save, load, search, f1, f2) = ui.input_mut(|i| {
            (
                i.consume_shortcut(&OPEN),
                i.consume_shortcut(&SAVE),
                i.consume_shortcut(&LOAD),
                i.consume_shortcut(&SEARCH),
                i.key_pressed(Key::F1),
                i.key_pressed(Key::F2),
            )
        });
        // Text fields keep their own undo; Ctrl+Shift+Z is taken before Ctrl+Z, which
        // matches it too.
        let (redo, undo) = if typing {
            (false, false)
        } else {
            ui.input_mut(|i| {
                let redo = i.consume_shortcut(&REDO) || i.consume_shortcut(&REDO_Y);
                (redo, i.consume_shortcut(&UNDO))
            })
        };
        if open {
            self.ui_state.file_dialog = Some(FileBrowser::new(BrowsePurpose::Open));
        }
        if load {
            self.ui_state.file_dialog = Some(FileBrowser::new(BrowsePurpose::LoadProject));
        }
        if save {
            match self.project_path.clone() {
                Some(p) => self.save_project(&p),
                None => {
                    self.ui_state.file_dialog = Some(FileBrowser::new(BrowsePurpose::SaveProject))
                }
            }
        }
        if search {
            self.ui_state.show_params = true;
            self.ui_state.focus_search = true;
        }
        if redo {
            self.redo();
        }
        if undo {
            self.undo();
        }
        if f1 {
            self.ui_state.show_help = !self.ui_state.show_help;
        }
        if f2 {
            let p = self.screenshot();
            self.log.push(
                self.now,
                false,
                format!("taking a screenshot: {}", p.display()),
            );
            // The whole window too (panels included), where the shell can capture it.
            let window = p.with_file_name(
                p.file_name()
                    .map(|n| n.to_string_lossy().replace("screenshot", "window"))
                    .unwrap_or_else(|| "ferromol-window.png".into()),
            );
            let data = egui::UserData::new(window);
            ui.ctx()
                .send_viewport_cmd(egui::ViewportCommand::Screenshot(data));
        }
        self.button_hotkeys(ui);
    }

    /// Writes window captures the shell delivers (asked for with F2).
    fn window_captures(&mut self, ui: &egui::Ui) {
        let shots: Vec<(std::path::PathBuf, std::sync::Arc<egui::ColorImage>)> = ui.input(|i| {
            i.events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Screenshot {
                        user_data, image, ..
                    } => user_data
                        .data
                        .as_ref()
                        .and_then(|d| d.downcast_ref::<std::path::PathBuf>())
                        .map(|p| (p.clone(), std::sync::Arc::clone(image))),
                    _ => None,
                })
                .collect()
        });
        for (path, image) in shots {
            let rgba = ferromol_render::RgbaImage {
                width: image.size[0] as u32,
                height: image.size[1] as u32,
                pixels: image
                    .pixels
                    .iter()
                    .flat_map(|c| c.to_srgba_unmultiplied())
                    .collect(),
            };
            match ferromol_render::write_png(&path, &rgba, None) {
                Ok(()) => self.log.push(
                    self.now,
                    false,
                    format!("window captured: {}", path.display()),
                ),
                Err(e) => self
                    .log
                    .push(self.now, true, format!("{}: {e}", path.display())),
            }
        }
    }

    /// Opens a file dropped onto the window (winit's `DroppedFile`, through egui-winit),
    /// the way File → Open does; while files hover, says so over the window.
    fn dropped_files(&mut self, ui: &egui::Ui) {
        let (dropped, hovering) = ui.input(|i| {
            let paths: Vec<_> = i
                .raw
                .dropped_files
                .iter()
                .filter_map(|f| f.path.clone())
                .collect();
            (paths, !i.raw.hovered_files.is_empty())
        });
        if let Some(path) = dropped.first() {
            if dropped.len() > 1 {
                self.log.push(
                    self.now,
                    false,
                    format!(
                        "{} files dropped: opening the first, {}",
                        dropped.len(),
                        path.display()
                    ),
                );
            }
            self.open(path);
        }
        if hovering {
            let screen = ui.ctx().content_rect();
            let painter = ui.ctx().layer_painter(egui::LayerId::new(
                egui::Order::Foreground,
                egui::Id::new("drop_hint"),
            ));
            painter.rect_filled(screen, 0.0, egui::Color32::from_black_alpha(140));
            painter.text(
                screen.center(),
                egui::Align2::CENTER_CENTER,
                "drop to open",
                egui::FontId::proportional(28.0),
                egui::Color32::WHITE,
            );
        }
    }

    fn menu_bar(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("menu").show(ui, |ui| {
            egui::MenuBar::new().ui(ui, |ui| {
                ui.menu_button("File", |ui| {
                    if ui.button("Open… (Ctrl+O)").clicked() {
                        self.ui_state.file_dialog = Some(FileBrowser::new(BrowsePurpose::Open));
                    }
                    ui.menu_button("Open recent", |ui| {
                        if self.recent.paths.is_empty() {
                            ui.label("(none)");
                        }
                        for p in self.recent.paths.clone() {
                            if ui.button(p.display().to_string()).clicked() {
                                self.open(&p);
                            }
                        }
                    });
                    ui.separator();
                    if ui.button("Load project… (Ctrl+L)").clicked() {
                        self.ui_state.file_dialog =
                            Some(FileBrowser::new(BrowsePurpose::LoadProject));
                    }
                    if ui.button("Save project… (Ctrl+S)").clicked() {
                        self.ui_state.file_dialog =
                            Some(FileBrowser::new(BrowsePurpose::SaveProject));
                    }
                    if ui.button("Screenshot (F2)").clicked() {
                        let p = self.screenshot();
                        self.log.push(
                            self.now,
                            false,
                            format!("taking a screenshot: {}", p.display()),
                        );
                    }
                });
                ui.menu_button("Edit", |ui| {
                    if ui
                        .add_enabled(self.undo.undo_len() > 0, egui::Button::new("Undo (Ctrl+Z)"))
                        .clicked()
                    {
                        self.undo();
                    }
                    if ui
                        .add_enabled(
                            self.undo.redo_len() > 0,
                            egui::Button::new("Redo (Ctrl+Shift+Z)"),
                        )
                        .clicked()
                    {
                        self.redo();
                    }
                });
                ui.menu_button("View", |ui| {
                    ui.checkbox(&mut self.ui_state.show_params, "Parameters");
                    ui.checkbox(&mut self.ui_state.show_sequence, "Sequence");
                    ui.checkbox(&mut self.ui_state.show_log, "Log");
                    ui.checkbox(&mut self.camera.fly, "Fly mode (F)");
                    if ui.button("Reset camera (R)").clicked() {
                        self.camera.reset(self.now);
                    }
                });
                ui.menu_button("Help", |ui| {
                    ui.checkbox(&mut self.ui_state.show_help, "Controls (F1)");
                });
                ui.separator();
                ui.selectable_value(&mut self.ui_state.tab, Tab::View, "3D view");
                ui.selectable_value(&mut self.ui_state.tab, Tab::Graph, "Graph");
            });
        });
    }

    fn status_bar(&mut self, ui: &mut egui::Ui) {
        egui::Panel::bottom("status").show(ui, |ui| {
            ui.horizontal(|ui| {
                if let Some(b) = &self.busy {
                    ui.spinner();
                    ui.label(format!("{b}…"));
                } else if self.render.busy() {
                    ui.spinner();
                    ui.label("drawing…");
                }
                if let Some(p) = &self.problem {
                    ui.colored_label(ui.visuals().error_fg_color, p);
                }
                if let Some(h) = &self.hover {
                    ui.label(h.label());
                }
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    ui.label(self.stats.label());
                    let (adapter, failure) = self.render.status();
                    if let Some(f) = failure {
                        ui.colored_label(ui.visuals().error_fg_color, f);
                    } else if let Some(a) = adapter {
                        ui.label(a);
                    }
                });
            });
        });
    }

    fn dialogs(&mut self, ui: &mut egui::Ui) {
        if self.ui_state.show_help {
            let mut open = true;
            egui::Window::new("Controls")
                .open(&mut open)
                .collapsible(false)
                .show(ui.ctx(), help::help_contents);
            self.ui_state.show_help = open;
        }
        if let Some(mut dialog) = self.ui_state.file_dialog.take() {
            match dialog.show(ui.ctx()) {
                None => self.ui_state.file_dialog = Some(dialog),
                Some(None) => {}
                Some(Some(path)) => match dialog.purpose.clone() {
                    BrowsePurpose::Open | BrowsePurpose::LoadProject => self.open(&path),
                    BrowsePurpose::SaveProject => self.save_project(&path),
                    BrowsePurpose::Param(p) => {
                        let v = ferromol_core::ParamValue::Text(path.display().to_string());
                        self.set_param(&p, v, false);
                    }
                },
            }
        }
    }
}
