//! The sequence panel: each chain's residues as one-letter codes; clicking selects.

use crate::app::ViewerApp;

/// Residues shown per chain at most (a long chain is cut, with a note).
const MAX_RESIDUES: usize = 3000;
/// Chains shown at most.
const MAX_CHAINS: usize = 24;

/// The one-letter code of an amino acid or nucleotide, or `None` for anything else.
pub fn one_letter(name: &str) -> Option<char> {
    Some(match name {
        "ALA" => 'A',
        "ARG" => 'R',
        "ASN" => 'N',
        "ASP" => 'D',
        "CYS" => 'C',
        "GLN" => 'Q',
        "GLU" => 'E',
        "GLY" => 'G',
        "HIS" | "HID" | "HIE" | "HIP" => 'H',
        "ILE" => 'I',
        "LEU" => 'L',
        "LYS" => 'K',
        "MET" | "MSE" => 'M',
        "PHE" => 'F',
        "PRO" => 'P',
        "SER" => 'S',
        "THR" => 'T',
        "TRP" => 'W',
        "TYR" => 'Y',
        "VAL" => 'V',
        "SEC" => 'U',
        "PYL" => 'O',
        "A" | "DA" => 'A',
        "C" | "DC" => 'C',
        "G" | "DG" => 'G',
        "U" => 'U',
        "DT" => 'T',
        _ => return None,
    })
}

/// The accessible name of a residue in the sequence panel (`A PRO 1`).
pub fn residue_label(chain: &str, name: &str, seq_id: i32) -> String {
    format!("{chain} {name} {seq_id}")
}

impl ViewerApp {
    pub(crate) fn sequence_panel(&mut self, ui: &mut egui::Ui) {
        let Some(src) = self.pick_source.clone() else {
            return;
        };
        let s = &src.structure;
        let mut clicked = None;
        let model0 = s
            .models
            .chains
            .first()
            .cloned()
            .unwrap_or(0..s.chain_count() as u32);
        // Floating scroll bars would lie over the lower half of each chain's letters and take
        // their clicks; solid ones get their own room below the row.
        ui.spacing_mut().scroll = egui::style::ScrollStyle::solid();
        egui::ScrollArea::vertical()
            .id_salt("sequence")
            .max_height(110.0)
            .show(ui, |ui| {
                for c in model0.clone().take(MAX_CHAINS) {
                    let residues = s.chains.residues[c as usize].clone();
                    // Waters clutter a sequence view; Mol* leaves them out too.
                    if residues.clone().all(|r| {
                        matches!(s.residues.name[r as usize].as_str(), "HOH" | "WAT" | "SOL")
                    }) {
                        continue;
                    }
                    egui::ScrollArea::horizontal()
                        .id_salt(("chain", c))
                        .show(ui, |ui| {
                            ui.horizontal(|ui| {
                                ui.spacing_mut().item_spacing.x = 1.0;
                                ui.strong(format!("{} ", s.chains.author[c as usize]));
                                for r in residues.clone().take(MAX_RESIDUES) {
                                    let name = &s.residues.name[r as usize];
                                    let text = match one_letter(name) {
                                        Some(ch) => ch.to_string(),
                                        None => format!("[{name}]"),
                                    };
                                    let selected = self.selection.has_residue(s, r);
                                    let chain = &s.chains.author[c as usize];
                                    let seq = s.residues.seq_id[r as usize];
                                    let resp = ui
                                        .selectable_label(
                                            selected,
                                            egui::RichText::new(text).monospace(),
                                        )
                                        .on_hover_text(format!("{name} {seq} · chain {chain}"));
                                    // Named for screen readers (and tests) by what it is.
                                    ui.ctx().accesskit_node_builder(resp.id, |b| {
                                        b.set_label(residue_label(chain, name, seq))
                                    });
                                    if resp.clicked() {
                                        clicked = Some((r, ui.input(|i| i.modifiers.shift)));
                                    }
                                }
                                if residues.len() > MAX_RESIDUES {
                                    ui.label(format!("… {} more", residues.len() - MAX_RESIDUES));
                                }
                            });
                        });
                }
            });
        if let Some((r, extend)) = clicked {
            if extend && self.selection.has_residue(s, r) {
                let range = s.residues.atoms[r as usize].clone();
                for a in range {
                    self.selection.atoms.remove(&a);
                }
            } else {
                self.selection.select_residue(s, r, extend);
            }
            self.publish_selection();
            self.update_overlay();
        }
    }
}
