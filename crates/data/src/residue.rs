//! Residue classification tables: amino acids, nucleotides, waters, ions and backbone atom names.
//!
//! Names follow the PDB chemical component dictionary plus the variants written by the common
//! force fields (CHARMM `HSD`, AMBER `HIE`, GROMACS `SOL`…), so that files from simulations and
//! from the PDB classify alike.

/// What kind of residue a residue name denotes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ResidueKind {
    /// A standard or common modified amino acid.
    AminoAcid,
    /// A ribo- or deoxyribonucleotide.
    Nucleotide,
    /// A water molecule.
    Water,
    /// A monatomic ion.
    Ion,
    /// Anything else (ligands, caps, lipids…).
    Other,
}

/// Classifies a residue name (surrounding blanks ignored, case-sensitive as files write them).
pub fn classify(name: &str) -> ResidueKind {
    let name = name.trim();
    if is_amino_acid(name) {
        ResidueKind::AminoAcid
    } else if is_nucleotide(name) {
        ResidueKind::Nucleotide
    } else if is_water(name) {
        ResidueKind::Water
    } else if is_ion(name) {
        ResidueKind::Ion
    } else {
        ResidueKind::Other
    }
}

/// The 20 standard amino acids, the rarer genetically encoded SEC and PYL, then force-field
/// protonation variants and common modified residues that sit inside a peptide chain.
const AMINO_ACIDS: &[&str] = &[
    "ALA", "ARG", "ASN", "ASP", "CYS", "GLN", "GLU", "GLY", "HIS", "ILE", "LEU", "LYS", "MET",
    "PHE", "PRO", "SER", "THR", "TRP", "TYR", "VAL", "SEC", "PYL", // variants:
    "HSD", "HSE", "HSP", "HID", "HIE", "HIP", "HIS1", "HIS2", "HISA", "HISB", "HISD", "HISE",
    "HISH", "HSC", "CYX", "CYM", "CYS1", "CYS2", "ASH", "GLH", "LYN", "LSN", "LYSH", "ARN", "ASPH",
    "GLUH", "ASX", "GLX", // modified residues commonly found inside chains:
    "MSE", "SEP", "TPO", "PTR", "HYP", "CSO", "CSD", "CME", "KCX", "MLY", "M3L", "PCA", "SME",
    "ALY", "CSX", "OCS", "FME", "NLE", "ORN", "AIB", "DAL", "UNK",
];

/// Returns whether a residue name is an amino acid (standard, protonation variant, AMBER
/// terminal `NALA`/`CALA` form, or common modified residue).
pub fn is_amino_acid(name: &str) -> bool {
    let name = name.trim();
    if AMINO_ACIDS.contains(&name) {
        return true;
    }
    // AMBER writes terminal residues as NALA/CALA; the rest must be a standard name.
    name.len() == 4
        && (name.starts_with('N') || name.starts_with('C'))
        && AMINO_ACIDS[..22].contains(&&name[1..])
}

/// Nucleotide names: PDB one/two-letter codes, AMBER (`RA5`, `DA3`…) and CHARMM (`ADE`…) forms.
const NUCLEOTIDES: &[&str] = &[
    "A", "C", "G", "U", "T", "I", "N", "DA", "DC", "DG", "DT", "DU", "DI", "DN", "RA", "RC", "RG",
    "RU", "RT", "ADE", "CYT", "GUA", "THY", "URA", "URI", "PSU", "5MC", "OMC", "OMG", "2MG", "M2G",
    "1MA", "5MU", "H2U", "7MG", "A5", "A3", "C5", "C3", "G5", "G3", "U5", "U3", "DA5", "DA3",
    "DC5", "DC3", "DG5", "DG3", "DT5", "DT3", "RA5", "RA3", "RC5", "RC3", "RG5", "RG3", "RU5",
    "RU3",
];

/// Returns whether a residue name is a nucleotide.
pub fn is_nucleotide(name: &str) -> bool {
    // Free nucleotide phosphates (ATP…) are ligands, not chain members: left out on purpose.
    NUCLEOTIDES.contains(&name.trim())
}

/// Water residue names from the PDB and the common simulation packages.
const WATERS: &[&str] = &[
    "HOH", "WAT", "H2O", "SOL", "TIP", "TIP2", "TIP3", "TIP3P", "TIP4", "TIP4P", "TIP5", "TIP5P",
    "T3P", "T4P", "T5P", "SPC", "SPCE", "SPC/E", "DOD", "D2O", "OH2", "HO4", "TP3", "TP4", "W",
    "PW",
];

/// Returns whether a residue name is a water.
pub fn is_water(name: &str) -> bool {
    WATERS.contains(&name.trim())
}

/// Monatomic ion residue names (PDB component ids and force-field names).
const IONS: &[&str] = &[
    "NA", "K", "LI", "RB", "CS", "MG", "CA", "SR", "BA", "ZN", "FE", "FE2", "MN", "MN3", "CU",
    "CU1", "CO", "3CO", "NI", "CD", "HG", "PB", "AG", "AU", "PT", "AL", "GA", "TL", "CL", "BR",
    "IOD", "F", "I", "SOD", "POT", "CLA", "CAL", "CES", "LIT", "RUB", "MG2", "ZN2", "NA+", "K+",
    "CL-", "CA2", "Na+", "Cl-", "Na", "Cl", "Mg", "Zn", "Ca",
];

/// Returns whether a residue name is a monatomic ion.
pub fn is_ion(name: &str) -> bool {
    IONS.contains(&name.trim())
}

/// Protein backbone atom names, including C-terminal oxygens as PDB, CHARMM and GROMACS write them.
pub const PROTEIN_BACKBONE: &[&str] = &["N", "CA", "C", "O", "OXT", "OT1", "OT2", "OC1", "OC2"];

/// Hydrogens bound to protein backbone atoms (amide, α and N-terminal hydrogens).
pub const PROTEIN_BACKBONE_HYDROGENS: &[&str] = &[
    "H", "HN", "H1", "H2", "H3", "HT1", "HT2", "HT3", "HA", "HA1", "HA2", "HA3", "HXT",
];

/// Nucleic acid backbone atom names (phosphate and the sugar atoms of the chain), old `*` forms too.
pub const NUCLEIC_BACKBONE: &[&str] = &[
    "P", "OP1", "OP2", "OP3", "O1P", "O2P", "O3P", "O5'", "C5'", "C4'", "C3'", "O3'", "O5*", "C5*",
    "C4*", "C3*", "O3*",
];

/// Returns whether an atom name is a backbone atom for a residue of the given kind.
pub fn is_backbone_atom(kind: ResidueKind, atom_name: &str) -> bool {
    let name = atom_name.trim();
    match kind {
        ResidueKind::AminoAcid => PROTEIN_BACKBONE.contains(&name),
        ResidueKind::Nucleotide => NUCLEIC_BACKBONE.contains(&name),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classifies_common_names() {
        assert_eq!(classify("ALA"), ResidueKind::AminoAcid);
        assert_eq!(classify(" HSD"), ResidueKind::AminoAcid);
        assert_eq!(classify("NALA"), ResidueKind::AminoAcid);
        assert_eq!(classify("DA"), ResidueKind::Nucleotide);
        assert_eq!(classify("U"), ResidueKind::Nucleotide);
        assert_eq!(classify("ATP"), ResidueKind::Other);
        assert_eq!(classify("HOH"), ResidueKind::Water);
        assert_eq!(classify("TIP3"), ResidueKind::Water);
        assert_eq!(classify("SOD"), ResidueKind::Ion);
        assert_eq!(classify("ZN"), ResidueKind::Ion);
        assert_eq!(classify("XK2"), ResidueKind::Other);
        assert_eq!(classify("NAG"), ResidueKind::Other);
        assert!(is_backbone_atom(ResidueKind::AminoAcid, "CA"));
        assert!(!is_backbone_atom(ResidueKind::AminoAcid, "CB"));
        assert!(is_backbone_atom(ResidueKind::Nucleotide, "O3'"));
        assert!(!is_backbone_atom(ResidueKind::Water, "O"));
    }
}
