//! Colour themes: per-atom colours by element, chain, or one colour.

use ferromol_data::residue::{is_amino_acid, is_nucleotide};
use ferromol_data::{Element, Structure};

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
    /// One colour for all.
    Uniform([f32; 4]),
    /// By the residue's secondary structure (Mol*'s palette).
    SecondaryStructure,
}

/// A colour-blind-safe qualitative palette (Okabe–Ito, then Paul Tol's muted set) for chains.
pub const CHAIN_PALETTE: [[u8; 3]; 16] = [
    [0, 114, 178],
    [230, 159, 0],
    [0, 158, 115],
    [204, 121, 167],
    [86, 180, 233],
    [213, 94, 0],
    [240, 228, 66],
    [136, 34, 85],
    [68, 170, 153],
    [153, 153, 51],
    [51, 34, 136],
    [221, 204, 119],
    [17, 119, 51],
    [136, 204, 238],
    [170, 68, 153],
    [204, 102, 119],
];

fn rgba(c: [u8; 3]) -> [f32; 4] {
    [
        c[0] as f32 / 255.0,
        c[1] as f32 / 255.0,
        c[2] as f32 / 255.0,
        1.0,
    ]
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

/// One RGBA colour per atom.
pub fn atom_colors(s: &Structure, theme: ColorTheme) -> Vec<[f32; 4]> {
    if theme == ColorTheme::SecondaryStructure {
        return super::cartoon::secondary_structure_colors(s);
    }
    let chain_index = chain_colour_index(s);
    let chain_color = |atom: usize| {
        let chain = s.residues.chain[s.atoms.residue[atom] as usize] as usize;
        rgba(CHAIN_PALETTE[chain_index[chain] % CHAIN_PALETTE.len()])
    };
    let element_color = |atom: usize| {
        let e = s.atoms.element[atom];
        if e == Element::C {
            chain_color(atom)
        } else {
            rgba(e.cpk_rgb())
        }
    };
    (0..s.atom_count())
        .map(|i| match theme {
            ColorTheme::Uniform(c) => c,
            ColorTheme::SecondaryStructure => unreachable!("handled above"),
            ColorTheme::Chain => chain_color(i),
            ColorTheme::Element => element_color(i),
            ColorTheme::Auto => {
                let res = &s.residues.name[s.atoms.residue[i] as usize];
                if is_amino_acid(res) || is_nucleotide(res) {
                    chain_color(i)
                } else {
                    element_color(i)
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_is_distinct() {
        for (i, a) in CHAIN_PALETTE.iter().enumerate() {
            for b in &CHAIN_PALETTE[i + 1..] {
                let d: i32 = (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).sum();
                assert!(d > 60, "{a:?} vs {b:?}");
            }
        }
    }
}
