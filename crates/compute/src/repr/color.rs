//! Colour themes: one RGBA colour per atom, by element, chain, entity, residue, secondary
//! structure, B-factor, occupancy, hydrophobicity, sequence position, molecule type, model or
//! one colour. Palettes are colour-blind safe ([`super::palette`]).

use super::palette::{blue_white_red, category, hex, purple_white_orange, rgba, viridis};
use super::residue_scales::{kyte_doolittle, residue_name_color};
use ferromol_data::residue::{classify, is_amino_acid, is_nucleotide, ResidueKind};
use ferromol_data::{Element, SecondaryStructure, Structure};

/// The chain palette (the colour-blind-safe category palette), under its former name.
pub use super::palette::CATEGORY_PALETTE as CHAIN_PALETTE;

/// How atoms are coloured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColorTheme {
    /// Like Mol*'s default: polymer atoms by chain, everything else by element with carbons
    /// in their chain's colour.
    Auto,
    /// CPK element colours, carbons in their chain's colour.
    Element,
    /// One colour per chain.
    Chain,
    /// One colour per entity (falling back to the chain where the file names none).
    Entity,
    /// By residue name (amino acids by chemical class, nucleotides by base).
    ResidueName,
    /// By the residue's secondary structure (Mol*'s palette), DSSP's where the file has none.
    SecondaryStructure,
    /// By B-factor, blue (lowest in the structure) to red (highest).
    BFactor,
    /// By occupancy, viridis from 0 to 1.
    Occupancy,
    /// By the residue's Kyte–Doolittle hydropathy, purple (hydrophilic) to orange.
    Hydrophobicity,
    /// By position along each chain, viridis from the first residue to the last.
    SequenceId,
    /// Protein, DNA, RNA, water, ion or other (ligand).
    MoleculeType,
    /// One colour per model.
    ModelIndex,
    /// One colour per assembly or symmetry operator of each drawn copy (the colour-blind-safe
    /// category palette, [`operator_colors`]); without instancing every atom takes the first.
    Operator,
    /// One colour for all.
    Uniform([f32; 4]),
}

/// The names of the colour themes, as parameters and the CLI spell them.
pub const THEME_NAMES: &[&str] = &[
    "auto",
    "element",
    "chain",
    "entity",
    "residue-name",
    "secondary-structure",
    "b-factor",
    "occupancy",
    "hydrophobicity",
    "sequence-id",
    "molecule-type",
    "model-index",
    "operator",
    "uniform",
];

impl ColorTheme {
    /// The theme a name of [`THEME_NAMES`] denotes (`uniform` takes `uniform`'s colour).
    pub fn from_name(name: &str, uniform: [f32; 4]) -> Option<ColorTheme> {
        use ColorTheme::*;
        Some(match name {
            "auto" => Auto,
            "element" => Element,
            "chain" | "chain-id" => Chain,
            "entity" => Entity,
            "residue-name" => ResidueName,
            "secondary-structure" => SecondaryStructure,
            "b-factor" | "uncertainty" => BFactor,
            "occupancy" => Occupancy,
            "hydrophobicity" => Hydrophobicity,
            "sequence-id" | "rainbow" => SequenceId,
            "molecule-type" => MoleculeType,
            "model-index" => ModelIndex,
            "operator" | "operator-name" => Operator,
            "uniform" => Uniform(uniform),
            _ => return None,
        })
    }
}

/// Index of each chain's author id in order of first appearance, so copies in other models
/// (and label-split chains of one author chain) share a colour.
fn chain_colour_index(s: &Structure) -> Vec<usize> {
    let mut names: Vec<&str> = Vec::new();
    (0..s.chain_count())
        .map(|c| {
            let name = if s.chains.author[c].is_empty() {
                &s.chains.label[c]
            } else {
                &s.chains.author[c]
            };
            names.iter().position(|n| n == name).unwrap_or_else(|| {
                names.push(name);
                names.len() - 1
            })
        })
        .collect()
}

/// Mol*'s secondary-structure colours; nucleotides in Mol*'s DNA/RNA colours, other residues
/// (ligands, water) `None`.
fn secondary_color(name: &str, ss: SecondaryStructure) -> Option<[f32; 4]> {
    use SecondaryStructure::*;
    if is_nucleotide(name) {
        // Deoxy names (DA, DC…) are DNA.
        return Some(hex(if name.starts_with('D') {
            0xAE00FE
        } else {
            0xFD0162
        }));
    }
    if !is_amino_acid(name) {
        return None;
    }
    Some(hex(match ss {
        Helix => 0xFF0080,
        Helix310 => 0xA00080,
        HelixPi => 0x600080,
        Strand | Bridge => 0xFFC800,
        Turn => 0x6080FF,
        Bend | Coil => 0xFFFFFF,
    }))
}

/// The colour of a secondary-structure class in the secondary-structure theme (amino acids).
pub fn secondary_structure_color(ss: SecondaryStructure) -> [f32; 4] {
    secondary_color("ALA", ss).expect("amino acids have colours")
}

/// The molecule type of a residue as a category index: protein, DNA, RNA, water, ion, other.
fn molecule_type(name: &str) -> usize {
    match classify(name) {
        ResidueKind::AminoAcid => 0,
        ResidueKind::Nucleotide if name.trim().starts_with('D') => 1,
        ResidueKind::Nucleotide => 2,
        ResidueKind::Water => 3,
        ResidueKind::Ion => 4,
        ResidueKind::Other => 5,
    }
}

/// Colours of [`ColorTheme::MoleculeType`], in [`molecule_type`] order.
pub const MOLECULE_TYPE_COLORS: [[u8; 3]; 6] = [
    [0, 114, 178],
    [204, 121, 167],
    [230, 159, 0],
    [86, 180, 233],
    [240, 228, 66],
    [0, 158, 115],
];

/// Per chain: the smallest and largest residue index of its polymer residues (all residues
/// when it has none), for sequence-position ramps.
fn chain_residue_spans(s: &Structure) -> Vec<(u32, u32)> {
    (0..s.chain_count())
        .map(|c| {
            let all = s.chains.residues[c].clone();
            let polymer: Vec<u32> = all
                .clone()
                .filter(|&r| {
                    let n = &s.residues.name[r as usize];
                    is_amino_acid(n) || is_nucleotide(n)
                })
                .collect();
            match (polymer.first(), polymer.last()) {
                (Some(&a), Some(&b)) => (a, b),
                _ => (all.start, all.end.saturating_sub(1).max(all.start)),
            }
        })
        .collect()
}

/// The finite range of `values`, `(0, 1)` when there is none.
fn finite_range(values: &[f32]) -> (f32, f32) {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if lo <= hi {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

/// `v` scaled into `[0, 1]` over `(lo, hi)`; the middle when the range is empty.
fn normalized(v: f32, (lo, hi): (f32, f32)) -> f32 {
    if hi > lo {
        (v - lo) / (hi - lo)
    } else {
        0.5
    }
}

/// The colours of `n` operators in the operator theme: the colour-blind-safe category
/// palette, repeating past its end.
pub fn operator_colors(n: usize) -> Vec<[f32; 4]> {
    (0..n).map(category).collect()
}

/// The neutral grey of atoms a theme has no value for (ligands under hydrophobicity…).
const NEUTRAL: [f32; 4] = [0.6, 0.6, 0.6, 1.0];

/// One RGBA colour per atom.
pub fn atom_colors(s: &Structure, theme: ColorTheme) -> Vec<[f32; 4]> {
    let chain_index = chain_colour_index(s);
    let residue_of = |atom: usize| s.atoms.residue[atom] as usize;
    let chain_of = |atom: usize| s.residues.chain[residue_of(atom)] as usize;
    let chain_color = |atom: usize| category(chain_index[chain_of(atom)]);
    let element_color = |atom: usize| {
        let e = s.atoms.element[atom];
        if e == Element::C {
            chain_color(atom)
        } else {
            rgba(e.cpk_rgb())
        }
    };
    let name_of = |atom: usize| s.residues.name[residue_of(atom)].as_str();
    let n = s.atom_count();
    match theme {
        ColorTheme::Uniform(c) => vec![c; n],
        ColorTheme::Chain => (0..n).map(chain_color).collect(),
        ColorTheme::Element => (0..n).map(element_color).collect(),
        ColorTheme::Auto => (0..n)
            .map(|i| {
                let res = name_of(i);
                if is_amino_acid(res) || is_nucleotide(res) {
                    chain_color(i)
                } else {
                    element_color(i)
                }
            })
            .collect(),
        ColorTheme::Entity => (0..n)
            .map(
                |i| match s.chains.entity.get(chain_of(i)).copied().flatten() {
                    Some(e) => category(e as usize),
                    None => chain_color(i),
                },
            )
            .collect(),
        ColorTheme::ResidueName => (0..n)
            .map(|i| residue_name_color(name_of(i)).unwrap_or_else(|| element_color(i)))
            .collect(),
        ColorTheme::SecondaryStructure => {
            let ss = crate::cartoon::effective_secondary(s, true);
            (0..n)
                .map(|i| {
                    let state = ss.get(residue_of(i)).copied().unwrap_or_default();
                    secondary_color(name_of(i).trim(), state).unwrap_or_else(|| element_color(i))
                })
                .collect()
        }
        ColorTheme::BFactor => {
            let range = finite_range(&s.atoms.b_factor);
            s.atoms
                .b_factor
                .iter()
                .map(|&b| blue_white_red(normalized(b, range)))
                .collect()
        }
        ColorTheme::Occupancy => s.atoms.occupancy.iter().map(|&o| viridis(o)).collect(),
        ColorTheme::Hydrophobicity => (0..n)
            .map(|i| match kyte_doolittle(name_of(i)) {
                Some(h) => purple_white_orange((h + 4.5) / 9.0),
                None => NEUTRAL,
            })
            .collect(),
        ColorTheme::SequenceId => {
            let spans = chain_residue_spans(s);
            (0..n)
                .map(|i| {
                    let r = residue_of(i) as u32;
                    let (a, b) = spans[chain_of(i)];
                    if r < a || r > b {
                        return element_color(i);
                    }
                    viridis(normalized(r as f32, (a as f32, b as f32)))
                })
                .collect()
        }
        ColorTheme::MoleculeType => (0..n)
            .map(|i| rgba(MOLECULE_TYPE_COLORS[molecule_type(name_of(i))]))
            .collect(),
        // Renderers give each copy its colour as per-instance colours.
        ColorTheme::Operator => vec![category(0); n],
        ColorTheme::ModelIndex => {
            let mut model_of_chain = vec![0usize; s.chain_count()];
            for (m, range) in s.models.chains.iter().enumerate() {
                for c in range.clone() {
                    model_of_chain[c as usize] = m;
                }
            }
            (0..n)
                .map(|i| category(model_of_chain[chain_of(i)]))
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_parses() {
        for name in THEME_NAMES {
            assert!(ColorTheme::from_name(name, [1.0; 4]).is_some(), "{name}");
        }
        assert_eq!(ColorTheme::from_name("bogus", [1.0; 4]), None);
    }
}
