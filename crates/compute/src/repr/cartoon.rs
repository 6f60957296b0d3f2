//! Cartoon representation: the ribbon/tube/arrow mesh coloured per residue trace atom.

use super::color::ColorTheme;
use super::surface::mesh_object;
use crate::cartoon::{cartoon_mesh, CartoonParams};
use ferromol_data::residue::is_nucleotide;
use ferromol_data::scene::RenderObject;
use ferromol_data::{SecondaryStructure, Structure};

/// The cartoon of the first model as a mesh object; group ids are trace atoms (CA, C4'), so
/// the per-atom colours of `theme` apply and picking reports the residue.
pub fn cartoon_object(s: &Structure, p: &CartoonParams, theme: ColorTheme) -> RenderObject {
    mesh_object(s, cartoon_mesh(s, p), theme)
}

fn rgb(hex: u32) -> [f32; 4] {
    [
        ((hex >> 16) & 255) as f32 / 255.0,
        ((hex >> 8) & 255) as f32 / 255.0,
        (hex & 255) as f32 / 255.0,
        1.0,
    ]
}

/// One colour per atom by its residue's secondary structure (Mol*'s palette; nucleotides in
/// Mol*'s DNA/RNA colours), for [`ferromol_data::scene::ColorSource::PerGroup`].
pub fn secondary_structure_colors(s: &Structure) -> Vec<[f32; 4]> {
    use SecondaryStructure::*;
    (0..s.atom_count())
        .map(|a| {
            let r = s.atoms.residue[a] as usize;
            let name = s.residues.name[r].trim();
            if is_nucleotide(name) {
                // Deoxy names (DA, DC…) are DNA.
                return rgb(if name.starts_with('D') {
                    0xAE00FE
                } else {
                    0xFD0162
                });
            }
            match s.residues.secondary.get(r).copied().unwrap_or_default() {
                Helix => rgb(0xFF0080),
                Helix310 => rgb(0xA00080),
                HelixPi => rgb(0x600080),
                Strand | Bridge => rgb(0xFFC800),
                Turn => rgb(0x6080FF),
                Bend | Coil => rgb(0xFFFFFF),
            }
        })
        .collect()
}
