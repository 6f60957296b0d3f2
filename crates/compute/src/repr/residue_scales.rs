//! Per-residue tables for colour themes: hydrophobicity and residue-name colours.

use super::palette::{hex, rgba};

/// Kyte–Doolittle hydropathy index (Kyte & Doolittle 1982, J. Mol. Biol. 157:105) of a
/// standard amino acid: positive is hydrophobic, from −4.5 (ARG) to 4.5 (ILE).
pub fn kyte_doolittle(name: &str) -> Option<f32> {
    Some(match name.trim() {
        "ILE" => 4.5,
        "VAL" => 4.2,
        "LEU" => 3.8,
        "PHE" => 2.8,
        "CYS" => 2.5,
        "MET" | "MSE" => 1.9,
        "ALA" => 1.8,
        "GLY" => -0.4,
        "THR" => -0.7,
        "SER" => -0.8,
        "TRP" => -0.9,
        "TYR" => -1.3,
        "PRO" => -1.6,
        "HIS" | "HSD" | "HSE" | "HSP" | "HID" | "HIE" | "HIP" => -3.2,
        "GLU" | "GLN" | "ASP" | "ASN" => -3.5,
        "LYS" => -3.9,
        "ARG" => -4.5,
        _ => return None,
    })
}

/// Mixes `c` towards white (`f > 0`) or black (`f < 0`) by `|f|`.
fn shade(c: [f32; 4], f: f32) -> [f32; 4] {
    let target = if f > 0.0 { 1.0 } else { 0.0 };
    let f = f.abs();
    [
        c[0] + (target - c[0]) * f,
        c[1] + (target - c[1]) * f,
        c[2] + (target - c[2]) * f,
        1.0,
    ]
}

/// The colour of a residue name: amino acids by chemical class in Okabe–Ito colours
/// (acidic vermillion, basic blue, polar green, aromatic purple, aliphatic orange, CYS yellow,
/// GLY grey, PRO sky blue), members of one class told apart by lightness; nucleotides in
/// Tol's muted colours by base. `None` for other residues.
pub fn residue_name_color(name: &str) -> Option<[f32; 4]> {
    const ACIDIC: [u8; 3] = [213, 94, 0];
    const BASIC: [u8; 3] = [0, 114, 178];
    const POLAR: [u8; 3] = [0, 158, 115];
    const AROMATIC: [u8; 3] = [204, 121, 167];
    const ALIPHATIC: [u8; 3] = [230, 159, 0];
    let (base, f) = match name.trim() {
        "ASP" => (ACIDIC, 0.0),
        "GLU" => (ACIDIC, -0.3),
        "LYS" => (BASIC, 0.0),
        "ARG" => (BASIC, -0.35),
        "HIS" | "HSD" | "HSE" | "HSP" | "HID" | "HIE" | "HIP" => (BASIC, 0.4),
        "SER" => (POLAR, 0.0),
        "THR" => (POLAR, -0.35),
        "ASN" => (POLAR, 0.35),
        "GLN" => (POLAR, 0.6),
        "PHE" => (AROMATIC, 0.0),
        "TYR" => (AROMATIC, -0.35),
        "TRP" => (AROMATIC, 0.4),
        "ALA" => (ALIPHATIC, 0.5),
        "VAL" => (ALIPHATIC, 0.0),
        "LEU" => (ALIPHATIC, -0.3),
        "ILE" => (ALIPHATIC, -0.55),
        "MET" | "MSE" => (ALIPHATIC, 0.25),
        "CYS" => ([240, 228, 66], 0.0),
        "GLY" => ([200, 200, 200], 0.0),
        "PRO" => ([86, 180, 233], 0.0),
        "A" | "DA" | "RA" | "ADE" => return Some(hex(0x44AA99)),
        "C" | "DC" | "RC" | "CYT" => return Some(hex(0x882255)),
        "G" | "DG" | "RG" | "GUA" => return Some(hex(0x999933)),
        "U" | "DU" | "RU" | "URA" => return Some(hex(0x332288)),
        "T" | "DT" | "RT" | "THY" => return Some(hex(0x6699CC)),
        _ => return None,
    };
    Some(shade(rgba(base), f))
}

#[cfg(test)]
mod tests {
    use super::*;

    const STANDARD: [&str; 20] = [
        "ALA", "ARG", "ASN", "ASP", "CYS", "GLN", "GLU", "GLY", "HIS", "ILE", "LEU", "LYS", "MET",
        "PHE", "PRO", "SER", "THR", "TRP", "TYR", "VAL",
    ];

    #[test]
    fn every_standard_amino_acid_has_a_distinct_colour_and_a_hydropathy() {
        for (i, a) in STANDARD.iter().enumerate() {
            assert!(kyte_doolittle(a).is_some(), "{a}");
            let ca = residue_name_color(a).unwrap();
            for b in &STANDARD[i + 1..] {
                let cb = residue_name_color(b).unwrap();
                let d: f32 = (0..3).map(|k| (ca[k] - cb[k]).abs()).sum();
                assert!(d > 0.1, "{a} and {b} look alike: {ca:?} {cb:?}");
            }
        }
        assert_eq!(kyte_doolittle("ILE"), Some(4.5));
        assert_eq!(kyte_doolittle("ARG"), Some(-4.5));
        assert_eq!(kyte_doolittle("HOH"), None);
    }
}
