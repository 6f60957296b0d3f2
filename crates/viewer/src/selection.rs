//! What the user picked: atoms of the pick structure, described and drawn as an overlay.

use ferromol_data::scene::{ObjectFlags, Primitive, RenderObject, Style};
use ferromol_data::Structure;
use std::collections::BTreeSet;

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

    /// The highlight drawn over the scene: green glowing spheres on the selected atoms.
    pub fn overlay(&self, s: &Structure) -> Option<RenderObject> {
        let centers: Vec<[f32; 3]> = self
            .atoms
            .iter()
            .filter_map(|&i| s.atoms.position.get(i as usize).copied())
            .collect();
        if centers.is_empty() {
            return None;
        }
        let mut o = RenderObject::new(Primitive::Spheres {
            centers,
            radii: vec![0.55],
            groups: None,
        })
        .with_style(Style {
            emissive: 0.5,
            ..Style::uniform([0.25, 0.95, 0.3, 1.0])
        });
        o.flags = ObjectFlags {
            pickable: false,
            ..ObjectFlags::default()
        };
        Some(o)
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
        let overlay = sel.overlay(&s).unwrap();
        assert_eq!(overlay.primitive.element_count(), sel.atoms.len());
        assert!(!overlay.flags.pickable);
        let (c, r) = sel.bounds(&s).unwrap();
        assert!(r > 0.0 && c.iter().all(|v| v.is_finite()));
    }
}
