//! The graph editor (egui-snarl): modules as nodes, caller slots as input pins, callee slots
//! as output pins, calls as wires. Every edit becomes a queued graph command; connections
//! between slots of different call types are refused before they reach the graph.

use crate::app::ViewerApp;
use crate::snapshot::GraphSnapshot;
use egui_snarl::ui::{PinInfo, SnarlPin, SnarlStyle, SnarlViewer, SnarlWidget};
use egui_snarl::{InPin, InPinId, NodeId, OutPin, OutPinId, Snarl};
use ferromol_core::Command;
use std::collections::HashMap;

/// The editor's node layout and messages; nodes carry module names.
#[derive(Default)]
pub struct GraphEditor {
    snarl: Snarl<String>,
    generation: Option<u64>,
    positions: HashMap<String, egui::Pos2>,
    /// Why the last connection was refused.
    pub refusal: Option<String>,
    add_search: String,
    rename: Option<(String, String)>,
    /// The module the editor's bar renames or deletes, and the name typed for it.
    chosen: Option<(String, String)>,
}

/// What the editor's module bar shows before a module is chosen.
pub const CHOOSE_MODULE: &str = "(choose a module)";

/// A stable colour per call type, so compatible pins look alike.
fn call_color(call: &str) -> egui::Color32 {
    let h = call
        .bytes()
        .fold(7u32, |h, b| h.wrapping_mul(31).wrapping_add(b as u32));
    egui::ecolor::Hsva::new((h % 360) as f32 / 360.0, 0.6, 0.9, 1.0).into()
}

/// Whether module `a` pulls from module `b`, directly or through others.
fn depends_on(snap: &GraphSnapshot, a: &str, b: &str) -> bool {
    let mut stack = vec![a.to_string()];
    let mut seen = Vec::new();
    while let Some(m) = stack.pop() {
        if m.eq_ignore_ascii_case(b) {
            return true;
        }
        if seen.contains(&m) {
            continue;
        }
        for c in snap.calls.iter().filter(|c| c.caller.0 == m) {
            stack.push(c.callee.0.clone());
        }
        seen.push(m);
    }
    false
}

/// The commands that join callee slot `callee` (an output) to caller slot `caller` (an
/// input), or why they cannot be joined: different call types, a module feeding itself, or a
/// cycle. A caller slot already connected is disconnected first.
pub fn connection_commands(
    snap: &GraphSnapshot,
    callee: (&str, usize),
    caller: (&str, usize),
) -> Result<Vec<Command>, String> {
    let out_m = snap
        .module(callee.0)
        .ok_or_else(|| format!("no module ::{}", callee.0))?;
    let in_m = snap
        .module(caller.0)
        .ok_or_else(|| format!("no module ::{}", caller.0))?;
    let out_s = out_m
        .info
        .callees
        .get(callee.1)
        .ok_or("no such output slot")?;
    let in_s = in_m
        .info
        .callers
        .get(caller.1)
        .ok_or("no such input slot")?;
    let out_path = format!("::{}::{}", out_m.name, out_s.name);
    let in_path = format!("::{}::{}", in_m.name, in_s.name);
    if out_s.call != in_s.call {
        return Err(format!(
            "cannot connect {out_path} ({}) to {in_path} ({}): the slots take different call types",
            out_s.call, in_s.call
        ));
    }
    if out_m.name == in_m.name || depends_on(snap, &out_m.name, &in_m.name) {
        return Err(format!(
            "cannot connect {out_path} to {in_path}: that would make a cycle"
        ));
    }
    let mut cmds = Vec::new();
    for c in snap
        .calls
        .iter()
        .filter(|c| c.caller.0 == in_m.name && c.caller.1 == caller.1)
    {
        let old = snap
            .module(&c.callee.0)
            .map(|m| m.info.callees[c.callee.1].name)
            .unwrap_or("");
        cmds.push(Command::Disconnect {
            caller: in_path.clone(),
            callee: format!("::{}::{old}", c.callee.0),
        });
    }
    cmds.push(Command::Connect {
        call: out_s.call.to_string(),
        caller: in_path,
        callee: out_path,
    });
    Ok(cmds)
}

/// A fresh instance name for a module of type `ty` (`spacefillrenderer2`).
fn fresh_name(snap: &GraphSnapshot, ty: &str) -> String {
    let base = ty.to_lowercase();
    (1..)
        .map(|i| {
            if i == 1 {
                base.clone()
            } else {
                format!("{base}{i}")
            }
        })
        .find(|n| snap.module(n).is_none())
        .expect("some name is free")
}

struct Viewer<'a> {
    snap: &'a GraphSnapshot,
    commands: Vec<Command>,
    refusal: Option<String>,
    add_search: &'a mut String,
    rename: &'a mut Option<(String, String)>,
    positions: &'a mut HashMap<String, egui::Pos2>,
}

impl Viewer<'_> {
    fn slot_paths(
        &self,
        snarl: &Snarl<String>,
        out: OutPinId,
        inp: InPinId,
    ) -> Option<(String, String)> {
        let om = self.snap.module(&snarl[out.node])?;
        let im = self.snap.module(&snarl[inp.node])?;
        Some((
            format!("::{}::{}", im.name, im.info.callers.get(inp.input)?.name),
            format!("::{}::{}", om.name, om.info.callees.get(out.output)?.name),
        ))
    }

    /// Tries the connection the user dragged; refusals are kept for the message line.
    fn try_connect(&mut self, from: OutPinId, to: InPinId, snarl: &mut Snarl<String>) {
        let (callee, caller) = (snarl[from.node].clone(), snarl[to.node].clone());
        match connection_commands(self.snap, (&callee, from.output), (&caller, to.input)) {
            Ok(cmds) => {
                snarl.drop_inputs(to);
                snarl.connect(from, to);
                self.commands.extend(cmds);
                self.refusal = None;
            }
            Err(e) => self.refusal = Some(e),
        }
    }
}

impl SnarlViewer<String> for Viewer<'_> {
    fn title(&mut self, node: &String) -> String {
        let ty = self.snap.module(node).map(|m| m.info.name).unwrap_or("?");
        format!("::{node} ({ty})")
    }

    /// The title as a plain label: a selectable one would take the right-click that opens
    /// the node's menu.
    fn show_header(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<String>,
    ) {
        let title = self.title(&snarl[node]);
        ui.add(egui::Label::new(title).selectable(false));
    }

    fn inputs(&mut self, node: &String) -> usize {
        self.snap.module(node).map_or(0, |m| m.info.callers.len())
    }

    fn outputs(&mut self, node: &String) -> usize {
        self.snap.module(node).map_or(0, |m| m.info.callees.len())
    }

    fn show_input(
        &mut self,
        pin: &InPin,
        ui: &mut egui::Ui,
        snarl: &mut Snarl<String>,
    ) -> impl SnarlPin + 'static {
        let spec = self
            .snap
            .module(&snarl[pin.id.node])
            .and_then(|m| m.info.callers.get(pin.id.input));
        match spec {
            Some(s) => {
                let req = if s.required { "" } else { "?" };
                ui.add(egui::Label::new(format!("{}{req} ({})", s.name, s.call)).selectable(false))
                    .on_hover_text(s.description);
                PinInfo::circle().with_fill(call_color(s.call))
            }
            None => PinInfo::circle(),
        }
    }

    fn show_output(
        &mut self,
        pin: &OutPin,
        ui: &mut egui::Ui,
        snarl: &mut Snarl<String>,
    ) -> impl SnarlPin + 'static {
        let spec = self
            .snap
            .module(&snarl[pin.id.node])
            .and_then(|m| m.info.callees.get(pin.id.output));
        match spec {
            Some(s) => {
                ui.add(egui::Label::new(format!("{} ({})", s.name, s.call)).selectable(false))
                    .on_hover_text(s.description);
                PinInfo::circle().with_fill(call_color(s.call))
            }
            None => PinInfo::circle(),
        }
    }

    fn connect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<String>) {
        self.try_connect(from.id, to.id, snarl);
    }

    fn disconnect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<String>) {
        if let Some((caller, callee)) = self.slot_paths(snarl, from.id, to.id) {
            self.commands.push(Command::Disconnect { caller, callee });
        }
        snarl.disconnect(from.id, to.id);
    }

    fn drop_inputs(&mut self, pin: &InPin, snarl: &mut Snarl<String>) {
        for r in &pin.remotes {
            if let Some((caller, callee)) = self.slot_paths(snarl, *r, pin.id) {
                self.commands.push(Command::Disconnect { caller, callee });
            }
        }
        snarl.drop_inputs(pin.id);
    }

    fn drop_outputs(&mut self, pin: &OutPin, snarl: &mut Snarl<String>) {
        for r in &pin.remotes {
            if let Some((caller, callee)) = self.slot_paths(snarl, pin.id, *r) {
                self.commands.push(Command::Disconnect { caller, callee });
            }
        }
        snarl.drop_outputs(pin.id);
    }

    fn has_graph_menu(&mut self, _pos: egui::Pos2, _snarl: &mut Snarl<String>) -> bool {
        true
    }

    fn show_graph_menu(&mut self, pos: egui::Pos2, ui: &mut egui::Ui, _snarl: &mut Snarl<String>) {
        let label = ui.label("Add a module");
        ui.add(egui::TextEdit::singleline(self.add_search).hint_text("search types"))
            .labelled_by(label.id)
            .request_focus();
        let q = self.add_search.to_lowercase();
        for t in &self.snap.module_types {
            if !q.is_empty()
                && !t.name.to_lowercase().contains(&q)
                && !t.description.to_lowercase().contains(&q)
            {
                continue;
            }
            if ui.button(t.name).on_hover_text(t.description).clicked() {
                let name = fresh_name(self.snap, t.name);
                self.positions.insert(name.clone(), pos);
                self.commands.push(if t.is_view {
                    Command::CreateView {
                        graph: "main".into(),
                        type_name: t.name.into(),
                        name,
                    }
                } else {
                    Command::CreateModule {
                        type_name: t.name.into(),
                        name,
                    }
                });
                ui.close();
            }
        }
    }

    fn has_node_menu(&mut self, _node: &String) -> bool {
        true
    }

    fn show_node_menu(
        &mut self,
        node: NodeId,
        _i: &[InPin],
        _o: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<String>,
    ) {
        let name = snarl[node].clone();
        let editing = self
            .rename
            .get_or_insert_with(|| (name.clone(), name.clone()));
        if editing.0 != name {
            *editing = (name.clone(), name.clone());
        }
        ui.horizontal(|ui| {
            let label = ui.label("name");
            ui.text_edit_singleline(&mut editing.1)
                .labelled_by(label.id);
            if ui.button("Rename").clicked() && editing.1 != name {
                if let Some(p) = self.positions.get(&name).copied() {
                    self.positions.insert(editing.1.clone(), p);
                }
                self.commands.push(Command::RenameModule {
                    from: name.clone(),
                    to: editing.1.clone(),
                });
                ui.close();
            }
        });
        if ui.button("Delete").clicked() {
            self.commands.push(Command::DeleteModule { name });
            ui.close();
        }
    }
}

impl GraphEditor {
    /// Rebuilds the nodes from a newer snapshot, keeping where the user put them.
    fn sync(&mut self, snap: &GraphSnapshot) {
        if self.generation == Some(snap.generation) {
            return;
        }
        self.generation = Some(snap.generation);
        for (_, pos, name) in self.snarl.nodes_pos_ids() {
            self.positions.insert(name.clone(), pos);
        }
        // Columns by distance from the views: sources on the left, views on the right.
        let mut depth: HashMap<&str, usize> = HashMap::new();
        for _ in 0..snap.modules.len() {
            for c in &snap.calls {
                let d = depth.get(c.caller.0.as_str()).copied().unwrap_or(0) + 1;
                let e = depth.entry(c.callee.0.as_str()).or_insert(0);
                *e = (*e).max(d).min(snap.modules.len());
            }
        }
        let deepest = depth.values().copied().max().unwrap_or(0);
        let mut rows: HashMap<usize, usize> = HashMap::new();
        let mut snarl = Snarl::new();
        let mut ids = HashMap::new();
        for m in &snap.modules {
            let d = depth.get(m.name.as_str()).copied().unwrap_or(0);
            let row = rows.entry(d).or_insert(0);
            let auto = egui::pos2(
                20.0 + 300.0 * (deepest - d.min(deepest)) as f32,
                20.0 + 150.0 * *row as f32,
            );
            *row += 1;
            let pos = self.positions.get(&m.name).copied().unwrap_or(auto);
            ids.insert(m.name.clone(), snarl.insert_node(pos, m.name.clone()));
        }
        for c in &snap.calls {
            if let (Some(&from), Some(&to)) = (ids.get(&c.callee.0), ids.get(&c.caller.0)) {
                snarl.connect(
                    OutPinId {
                        node: from,
                        output: c.callee.1,
                    },
                    InPinId {
                        node: to,
                        input: c.caller.1,
                    },
                );
            }
        }
        self.snarl = snarl;
    }

    /// Tries to join output `callee` to input `caller` as a dragged wire would; returns the
    /// commands sent (none when refused, with the reason in [`GraphEditor::refusal`]).
    pub fn connect(
        &mut self,
        snap: &GraphSnapshot,
        callee: (&str, usize),
        caller: (&str, usize),
    ) -> Vec<Command> {
        self.sync(snap);
        let find = |n: &str| {
            self.snarl
                .node_ids()
                .find(|(_, m)| m.eq_ignore_ascii_case(n))
                .map(|(id, _)| id)
        };
        let (Some(from), Some(to)) = (find(callee.0), find(caller.0)) else {
            self.refusal = Some("no such module".into());
            return Vec::new();
        };
        let mut v = Viewer {
            snap,
            commands: Vec::new(),
            refusal: None,
            add_search: &mut self.add_search,
            rename: &mut self.rename,
            positions: &mut self.positions,
        };
        v.try_connect(
            OutPinId {
                node: from,
                output: callee.1,
            },
            InPinId {
                node: to,
                input: caller.1,
            },
            &mut self.snarl,
        );
        let (cmds, refusal) = (v.commands, v.refusal);
        self.refusal = refusal;
        cmds
    }
}

impl ViewerApp {
    /// Sends commands from the editor.
    fn editor_commands(&mut self, cmds: Vec<Command>) {
        for c in cmds {
            self.command(c);
        }
    }

    /// Joins two slots as the editor does (the path a dragged wire takes).
    pub fn editor_connect(&mut self, callee: (&str, usize), caller: (&str, usize)) {
        let snap = std::sync::Arc::clone(&self.snapshot);
        let cmds = self.ui_state.graph_editor.connect(&snap, callee, caller);
        if let Some(r) = self.ui_state.graph_editor.refusal.clone() {
            self.log.push(self.now, true, r);
        }
        self.editor_commands(cmds);
    }

    pub(crate) fn graph_editor(&mut self, ui: &mut egui::Ui) {
        let snap = std::sync::Arc::clone(&self.snapshot);
        let ed = &mut self.ui_state.graph_editor;
        ed.sync(&snap);
        let mut save = false;
        let mut load = false;
        ui.horizontal(|ui| {
            save = ui.button("Save project (Ctrl+S)").clicked();
            load = ui.button("Load project (Ctrl+L)").clicked();
            ui.label("Right-click the background to add a module, a node to rename or delete it; drag between pins to connect.");
        });
        let mut bar_commands = module_bar(ui, &snap, &mut ed.chosen);
        if let Some(r) = &ed.refusal {
            ui.colored_label(ui.visuals().error_fg_color, r);
        }
        let mut v = Viewer {
            snap: &snap,
            commands: Vec::new(),
            refusal: None,
            add_search: &mut ed.add_search,
            rename: &mut ed.rename,
            positions: &mut ed.positions,
        };
        let style = SnarlStyle::new();
        SnarlWidget::new()
            .id_salt("graph")
            .style(style)
            .show(&mut ed.snarl, &mut v, ui);
        let (mut cmds, refusal) = (v.commands, v.refusal);
        cmds.append(&mut bar_commands);
        if let Some(r) = refusal {
            self.log.push(self.now, true, r.clone());
            self.ui_state.graph_editor.refusal = Some(r);
        }
        self.editor_commands(cmds);
        if save {
            self.ui_state.file_dialog =
                Some(super::FileBrowser::new(super::BrowsePurpose::SaveProject));
        }
        if load {
            self.ui_state.file_dialog =
                Some(super::FileBrowser::new(super::BrowsePurpose::LoadProject));
        }
    }
}

/// A bar over the editor that renames or deletes a module chosen from a list (the same
/// commands as the node menu, reachable without finding the node).
fn module_bar(
    ui: &mut egui::Ui,
    snap: &GraphSnapshot,
    chosen: &mut Option<(String, String)>,
) -> Vec<Command> {
    if chosen
        .as_ref()
        .is_some_and(|(m, _)| snap.module(m).is_none())
    {
        *chosen = None;
    }
    let mut cmds = Vec::new();
    ui.horizontal(|ui| {
        ui.label("module");
        let shown = chosen.as_ref().map_or(CHOOSE_MODULE, |(m, _)| m.as_str());
        egui::ComboBox::from_id_salt("editor_module")
            .selected_text(shown.to_string())
            .show_ui(ui, |ui| {
                for m in &snap.modules {
                    let on = chosen.as_ref().is_some_and(|(c, _)| c == &m.name);
                    if ui.selectable_label(on, m.name.as_str()).clicked() {
                        *chosen = Some((m.name.clone(), m.name.clone()));
                    }
                }
            });
        let Some((name, typed)) = chosen.as_mut() else {
            return;
        };
        let label = ui.label("new name");
        ui.add(egui::TextEdit::singleline(typed).desired_width(140.0))
            .labelled_by(label.id);
        let fresh = !typed.trim().is_empty() && typed != name;
        if ui
            .add_enabled(fresh, egui::Button::new("Rename module"))
            .clicked()
        {
            cmds.push(Command::RenameModule {
                from: name.clone(),
                to: typed.trim().to_string(),
            });
            *name = typed.trim().to_string();
        }
        if ui.button("Delete module").clicked() {
            cmds.push(Command::DeleteModule { name: name.clone() });
        }
    });
    cmds
}
