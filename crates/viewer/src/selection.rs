//! What the user picked: atoms of the pick structure, described, and marked for the
//! renderer's marking pass (group ids of the representations are atom indices).

use ferromol_data::Structure;
use ferromol_render::{MARK_HIGHLIGHT, MARK_SELECT};
use std::collections::BTreeSet;

/// Groups (atom indices) the renderer marks: hovered ones highlighted, selected ones
/// selected; applied to every object of the scene, only the mark buffer changes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GroupMarks {
    /// Hovered groups.
    pub highlight: Vec<u32>,
    /// Selected groups.
    pub select: Vec<u32>,
}

impl GroupMarks {
    /// Whether nothing is marked.
    pub fn is_empty(&self) -> bool {
        self.highlight.is_empty() && self.select.is_empty()
    }

    /// The mark bits of an object of `count` groups (groups beyond it are ignored).
    pub fn object_marks(&self, count: u32) -> Vec<u8> {
        let mut m = vec![0u8; count as usize];
        for (groups, bit) in [
            (&self.select, MARK_SELECT),
            (&self.highlight, MARK_HIGHLIGHT),
        ] {
            for &g in groups.iter().filter(|&&g| g < count) {
                m[g as usize] |= bit;
            }
        }
        m
    }
}

/// Selected atoms (indices into the pick structure).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Selection {
    /// The atoms.
    pub atoms: BTreeSet<u32>,
}

/// Where a picked atom sits in the hierarchy, for the hover label.
#[derive(Debug, Clone, PartialEq)]
pub struct AtomInfo {
    /// Atom index.
    pub atom: u32,
    /// Atom name (`CA`).
    pub name: String,
    /// Element symbol.
    pub element: String,
    /// Residue index.
    pub residue: u32,
    /// Residue name and number (`ASP 25`).
    pub residue_label: String,
    /// Chain index.
    pub chain: u32,
    /// Author chain name.
    pub chain_label: String,
    /// Position in Å.
    pub position: [f32; 3],
}

impl AtomInfo {
    /// One line as Mol* shows it: `ASP 25 CA (C) · chain A · (x, y, z)`.
    pub fn label(&self) -> String {
        let p = self.position;
        format!(
            "{} {} ({}) · chain {} · ({:.2}, {:.2}, {:.2}) Å",
            self.residue_label, self.name, self.element, self.chain_label, p[0], p[1], p[2]
        )
    }
}

/// Describes atom `i` of `s`.
pub fn atom_info(s: &Structure, i: u32) -> Option<AtomInfo> {
    let a = &s.atoms;
    let iu = i as usize;
    let position = *a.position.get(iu)?;
    let residue = a.residue[iu];
    let r = residue as usize;
    let chain = s.residues.chain[r];
    Some(AtomInfo {
        atom: i,
        name: a.name[iu].clone(),
        element: a.element[iu].symbol().to_string(),
        residue,
        residue_label: format!("{} {}", s.residues.name[r], s.residues.seq_id[r]),
        chain,
        // Files without chain ids (MD output) still have a label or a segment.
        chain_label: [&s.chains.author, &s.chains.label, &s.chains.segment]
            .iter()
            .map(|c| c[chain as usize].trim())
            .find(|c| !c.is_empty())
            .unwrap_or("?")
            .to_string(),
        position,
    })
}

/// The atom nearest to `p` (within 4 Å: a pick point lies on an atom's or cartoon's surface).
pub fn nearest_atom(s: &Structure, p: [f32; 3]) -> Option<u32> {
    let mut best = (f32::INFINITY, None);
    for (i, q) in s.atoms.position.iter().enumerate() {
        let d = (0..3).map(|k| (q[k] - p[k]).powi(2)).sum::<f32>();
        if d < best.0 {
            best = (d, Some(i as u32));
        }
    }
    (best.0 <= 16.0).then_some(best.1).flatten()
}

impl Selection {
    /// Selects `atoms`, or adds them when `extend` (shift-click).
    pub fn select(&mut self, atoms: impl IntoIterator<Item = u32>, extend: bool) {
        if !extend {
            self.atoms.clear();
        }
        self.atoms.extend(atoms);
    }

    /// Selects (or adds) every atom of residue `r`.
    pub fn select_residue(&mut self, s: &Structure, r: u32, extend: bool) {
        let range = s.residues.atoms[r as usize].clone();
        self.select(range, extend);
    }

    /// Whether any atom of residue `r` is selected.
    pub fn has_residue(&self, s: &Structure, r: u32) -> bool {
        let range = s.residues.atoms[r as usize].clone();
        self.atoms.range(range).next().is_some()
    }

    /// The marks of this selection with the residue of `hover` highlighted (Mol*'s
    /// residue granularity: a click selects the same residue).
    pub fn marks(&self, s: &Structure, hover: Option<&AtomInfo>) -> GroupMarks {
        let highlight = hover
            .and_then(|h| s.residues.atoms.get(h.residue as usize))
            .map_or_else(Vec::new, |r| r.clone().collect());
        GroupMarks {
            highlight,
            select: self.atoms.iter().copied().collect(),
        }
    }

    /// Centre and radius of the selected atoms (for focusing).
    pub fn bounds(&self, s: &Structure) -> Option<([f32; 3], f32)> {
        let pts: Vec<[f32; 3]> = self
            .atoms
            .iter()
            .filter_map(|&i| s.atoms.position.get(i as usize).copied())
            .collect();
        let (lo, hi) = ferromol_data::structure::bounds_of(&pts)?;
        let c = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
        let r = 0.5 * (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f32>().sqrt();
        Some((c, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferromol_modules::{load_structure, BondMode};
    use std::path::Path;

    fn hvr() -> Structure {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/structures/1hvr.pdb");
        load_structure(&p, BondMode::None)
            .expect("1hvr.pdb loads")
            .0
    }

    #[test]
    fn pick_point_names_the_atom_and_selects_its_residue() {
        let s = hvr();
        let i = 100u32;
        let p = s.atoms.position[i as usize];
        // A point on the atom's surface still finds the atom.
        let near = [p[0] + 0.3, p[1], p[2]];
        assert_eq!(nearest_atom(&s, near), Some(i));
        assert_eq!(nearest_atom(&s, [1e4, 1e4, 1e4]), None);
        let info = atom_info(&s, i).unwrap();
        assert!(info.label().contains(&info.residue_label));
        assert!(info.label().contains("chain"));
        let mut sel = Selection::default();
        sel.select_residue(&s, info.residue, false);
        let range = s.residues.atoms[info.residue as usize].clone();
        assert_eq!(sel.atoms.len(), range.len());
        assert!(sel.has_residue(&s, info.residue));
        // Shift-click adds; a plain click replaces.
        sel.select_residue(&s, info.residue + 1, true);
        assert!(sel.has_residue(&s, info.residue) && sel.has_residue(&s, info.residue + 1));
        sel.select_residue(&s, info.residue + 1, false);
        assert!(!sel.has_residue(&s, info.residue));
        let marks = sel.marks(&s, Some(&info));
        assert_eq!(marks.select.len(), sel.atoms.len());
        assert_eq!(marks.highlight.len(), range.len());
        let bits = marks.object_marks(s.atoms.position.len() as u32);
        assert_eq!(bits[range.start as usize], MARK_HIGHLIGHT);
        let sel_atom = *sel.atoms.iter().next().unwrap() as usize;
        assert_eq!(bits[sel_atom], MARK_SELECT);
        assert_eq!(
            bits.iter().filter(|&&b| b != 0).count(),
            sel.atoms.len() + range.len()
        );
        assert_eq!(marks.object_marks(2).len(), 2);
        let (c, r) = sel.bounds(&s).unwrap();
        assert!(r > 0.0 && c.iter().all(|v| v.is_finite()));
    }
}
