//! A file dialog drawn by egui (no native toolkit pulled in): a folder listing, a path field
//! and OK/Cancel.

use std::path::{Path, PathBuf};

/// What the chosen path is for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BrowsePurpose {
    /// Open a structure, project or PNG.
    Open,
    /// Load a Lua project (Ctrl+L).
    LoadProject,
    /// Save the graph as a Lua project (Ctrl+S).
    SaveProject,
    /// Set a file-path parameter.
    Param(String),
}

/// The dialog's state.
#[derive(Debug, Clone)]
pub struct FileBrowser {
    /// What the path is for.
    pub purpose: BrowsePurpose,
    /// The folder listed.
    pub dir: PathBuf,
    /// The file name typed or clicked.
    pub name: String,
}

impl FileBrowser {
    /// A dialog over the working directory.
    pub fn new(purpose: BrowsePurpose) -> FileBrowser {
        let name = if purpose == BrowsePurpose::SaveProject {
            "project.lua".to_string()
        } else {
            String::new()
        };
        FileBrowser {
            purpose,
            dir: std::env::current_dir().unwrap_or_else(|_| PathBuf::from(".")),
            name,
        }
    }

    fn title(&self) -> &'static str {
        match self.purpose {
            BrowsePurpose::Open => "Open a structure, project or image",
            BrowsePurpose::LoadProject => "Load a project",
            BrowsePurpose::SaveProject => "Save the project",
            BrowsePurpose::Param(_) => "Choose a file",
        }
    }

    fn wants(&self, p: &Path) -> bool {
        match self.purpose {
            BrowsePurpose::LoadProject | BrowsePurpose::SaveProject => p
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("lua") || e.eq_ignore_ascii_case("png")),
            _ => true,
        }
    }

    /// Draws the dialog; `Some(Some(path))` when chosen, `Some(None)` when cancelled.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<Option<PathBuf>> {
        let mut result = None;
        let mut open = true;
        egui::Window::new(self.title())
            .open(&mut open)
            .collapsible(false)
            .default_size([480.0, 360.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("⬆ up").clicked() {
                        if let Some(p) = self.dir.parent() {
                            self.dir = p.to_path_buf();
                        }
                    }
                    let label = ui.label("folder:");
                    let mut d = self.dir.display().to_string();
                    if ui
                        .add(egui::TextEdit::singleline(&mut d).desired_width(320.0))
                        .labelled_by(label.id)
                        .changed()
                    {
                        self.dir = PathBuf::from(d);
                    }
                });
                ui.separator();
                let mut entries: Vec<(bool, PathBuf)> = std::fs::read_dir(&self.dir)
                    .map(|rd| {
                        rd.filter_map(|e| e.ok())
                            .map(|e| (e.path().is_dir(), e.path()))
                            .filter(|(d, p)| *d || self.wants(p))
                            .collect()
                    })
                    .unwrap_or_default();
                entries.sort_by(|a, b| b.0.cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
                egui::ScrollArea::vertical()
                    .max_height(240.0)
                    .auto_shrink([false, true])
                    .show(ui, |ui| {
                        for (is_dir, p) in entries {
                            let name = p
                                .file_name()
                                .map(|n| n.to_string_lossy().to_string())
                                .unwrap_or_default();
                            let label = if is_dir {
                                format!("📁 {name}")
                            } else {
                                name.clone()
                            };
                            let r = ui.selectable_label(self.name == name && !is_dir, label);
                            if r.clicked() {
                                if is_dir {
                                    self.dir = p.clone();
                                } else {
                                    self.name = name.clone();
                                }
                            }
                            if r.double_clicked() && !is_dir {
                                result = Some(Some(p.clone()));
                            }
                        }
                    });
                ui.separator();
                ui.horizontal(|ui| {
                    let label = ui.label("file:");
                    let r = ui
                        .add(egui::TextEdit::singleline(&mut self.name).desired_width(280.0))
                        .labelled_by(label.id);
                    let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                    if (ui.button("OK").clicked() || enter) && !self.name.is_empty() {
                        let p = Path::new(&self.name);
                        let full = if p.is_absolute() {
                            p.to_path_buf()
                        } else {
                            self.dir.join(p)
                        };
                        result = Some(Some(full));
                    }
                    if ui.button("Cancel").clicked() {
                        result = Some(None);
                    }
                });
            });
        if !open {
            result = Some(None);
        }
        result
    }
}
