//! The help overlay: mouse and key bindings (Mol*'s, with PyMOL-style alternatives).

/// Every binding, as shown in the overlay.
pub const BINDINGS: &[(&str, &str)] = &[
    ("Left drag", "rotate (trackball)"),
    ("Shift + left drag", "roll about the view axis"),
    ("Right drag, Ctrl + left drag, middle drag", "pan"),
    ("Wheel, Alt + left drag", "zoom"),
    ("Click", "select the residue under the cursor"),
    ("Shift + click", "add the residue to the selection"),
    ("Click on the background", "clear the selection"),
    ("Double click", "focus on the residue (smooth)"),
    ("R", "reset the camera to fit the scene"),
    ("F", "fly mode on/off"),
    (
        "W A S D, Q E (fly mode)",
        "move forward, left, back, right, down, up",
    ),
    ("Space", "play or pause a trajectory"),
    ("← → (no fly mode)", "previous or next frame"),
    ("Ctrl+O", "open a structure, project or image"),
    ("Ctrl+L / Ctrl+S", "load / save a Lua project"),
    ("Ctrl+P", "search parameters"),
    ("Ctrl+Z / Ctrl+Shift+Z", "undo / redo a parameter change"),
    ("F2", "screenshot (PNG with the project embedded)"),
    ("F1", "this help"),
    ("Drop a file", "open it"),
    (
        "Click a letter in the sequence",
        "select the residue (Shift adds or removes)",
    ),
    (
        "Right-click in the graph editor",
        "add a module (background), rename or delete one (node)",
    ),
    (
        "Transfer function strip",
        "click to add a point, drag a marker to move it",
    ),
];

pub(super) fn help_contents(ui: &mut egui::Ui) {
    egui::Grid::new("help").striped(true).show(ui, |ui| {
        for (k, v) in BINDINGS {
            ui.strong(*k);
            ui.label(*v);
            ui.end_row();
        }
    });
}
