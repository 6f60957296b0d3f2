//! Intra-residue heavy-atom bond templates for the standard amino acids and nucleotides.
//!
//! Only heavy atoms are listed: hydrogens are attached to their nearest heavy atom, which works for
//! every naming convention (PDB, CHARMM, AMBER) without per-convention hydrogen tables. Common
//! alternative heavy-atom names (CHARMM `CD` of ILE, `OT1`/`OT2` termini, old `O1P`, `*` sugars)
//! are listed next to the PDB ones; a residue only ever has one of each.

use std::collections::HashMap;
use std::sync::OnceLock;

/// One residue template: atom names and, per atom, a bit mask of its bonded partners.
#[derive(Debug)]
pub(crate) struct Template {
    names: Vec<&'static str>,
    adjacency: Vec<u64>,
    /// Whether this is a nucleotide (links O3'(i)–P(i+1)) rather than an amino acid (C(i)–N(i+1)).
    pub nucleic: bool,
}

impl Template {
    fn build(nucleic: bool, specs: &[&'static str]) -> Template {
        let mut t = Template {
            names: Vec::new(),
            adjacency: Vec::new(),
            nucleic,
        };
        for spec in specs {
            for pair in spec.split_whitespace() {
                let (a, b) = pair.split_once('-').expect("template pair is `A-B`");
                let ia = t.intern(a);
                let ib = t.intern(b);
                t.adjacency[ia] |= 1 << ib;
                t.adjacency[ib] |= 1 << ia;
            }
        }
        t
    }

    fn intern(&mut self, name: &'static str) -> usize {
        if let Some(i) = self.names.iter().position(|n| *n == name) {
            return i;
        }
        assert!(self.names.len() < 64, "template too large for u64 masks");
        self.names.push(name);
        self.adjacency.push(0);
        self.names.len() - 1
    }

    /// Template-local id of an atom name (`*` read as `'`), or `None` when the template lacks it.
    pub fn atom_id(&self, name: &str) -> Option<u8> {
        let name = name.trim();
        let pos = if name.contains('*') {
            let primed = name.replace('*', "'");
            self.names.iter().position(|n| *n == primed)
        } else {
            self.names.iter().position(|n| *n == name)
        };
        pos.map(|p| p as u8)
    }

    /// Whether template atoms `a` and `b` are bonded.
    pub fn bonded(&self, a: u8, b: u8) -> bool {
        self.adjacency[a as usize] & (1 << b) != 0
    }

    /// Template id of the atom that links to the next residue (C or O3').
    pub fn next_link_atom(&self) -> Option<u8> {
        self.atom_id(if self.nucleic { "O3'" } else { "C" })
    }

    /// Template id of the atom that links to the previous residue (N or P).
    pub fn prev_link_atom(&self) -> Option<u8> {
        self.atom_id(if self.nucleic { "P" } else { "N" })
    }

    /// Template id of a cysteine sulfur, for disulfide bridges.
    pub fn disulfide_atom(&self) -> Option<u8> {
        self.atom_id("SG")
    }
}

const AA_BACKBONE: &str = "N-CA CA-C C-O C-OXT C-OT1 C-OT2 C-OC1 C-OC2";
const PHOSPHATE_SUGAR: &str = "P-OP1 P-OP2 P-OP3 P-O1P P-O2P P-O3P P-O5' O5'-C5' C5'-C4' \
    C4'-O4' C4'-C3' C3'-O3' C3'-C2' C2'-O2' C2'-C1' C1'-O4'";
const PURINE: &str = "C1'-N9 N9-C8 C8-N7 N7-C5 C5-C6 C6-N1 N1-C2 C2-N3 N3-C4 C4-C5 C4-N9";
const PYRIMIDINE: &str = "C1'-N1 N1-C2 C2-O2 C2-N3 N3-C4 C4-C5 C5-C6 C6-N1";

/// Side chains (heavy atoms beyond CA) by template key.
const SIDE_CHAINS: &[(&str, &str)] = &[
    ("ALA", "CA-CB"),
    ("ARG", "CA-CB CB-CG CG-CD CD-NE NE-CZ CZ-NH1 CZ-NH2"),
    ("ASN", "CA-CB CB-CG CG-OD1 CG-ND2"),
    ("ASP", "CA-CB CB-CG CG-OD1 CG-OD2"),
    ("CYS", "CA-CB CB-SG"),
    ("GLN", "CA-CB CB-CG CG-CD CD-OE1 CD-NE2"),
    ("GLU", "CA-CB CB-CG CG-CD CD-OE1 CD-OE2"),
    ("GLY", ""),
    ("HIS", "CA-CB CB-CG CG-ND1 ND1-CE1 CE1-NE2 NE2-CD2 CD2-CG"),
    ("ILE", "CA-CB CB-CG1 CB-CG2 CG1-CD1 CG1-CD"),
    ("LEU", "CA-CB CB-CG CG-CD1 CG-CD2"),
    ("LYS", "CA-CB CB-CG CG-CD CD-CE CE-NZ"),
    ("MET", "CA-CB CB-CG CG-SD SD-CE"),
    ("MSE", "CA-CB CB-CG CG-SE SE-CE"),
    (
        "PHE",
        "CA-CB CB-CG CG-CD1 CD1-CE1 CE1-CZ CZ-CE2 CE2-CD2 CD2-CG",
    ),
    ("PRO", "CA-CB CB-CG CG-CD CD-N"),
    ("SER", "CA-CB CB-OG"),
    ("THR", "CA-CB CB-OG1 CB-CG2"),
    (
        "TRP",
        "CA-CB CB-CG CG-CD1 CD1-NE1 NE1-CE2 CE2-CD2 CD2-CG CD2-CE3 CE3-CZ3 CZ3-CH2 CH2-CZ2 CZ2-CE2",
    ),
    (
        "TYR",
        "CA-CB CB-CG CG-CD1 CD1-CE1 CE1-CZ CZ-CE2 CE2-CD2 CD2-CG CZ-OH",
    ),
    ("VAL", "CA-CB CB-CG1 CB-CG2"),
    ("SEC", "CA-CB CB-SE"),
];

/// Bases by template key.
const BASES: &[(&str, &str, bool)] = &[
    ("A", "C6-N6", true),
    ("G", "C6-O6 C2-N2", true),
    ("I", "C6-O6", true),
    ("C", "C4-N4", false),
    ("U", "C4-O4", false),
    ("T", "C4-O4 C5-C7 C5-C5M", false),
];

fn templates() -> &'static HashMap<&'static str, Template> {
    static TEMPLATES: OnceLock<HashMap<&'static str, Template>> = OnceLock::new();
    TEMPLATES.get_or_init(|| {
        let mut map = HashMap::new();
        for (key, side) in SIDE_CHAINS {
            map.insert(*key, Template::build(false, &[AA_BACKBONE, side]));
        }
        for (key, extra, purine) in BASES {
            let ring = if *purine { PURINE } else { PYRIMIDINE };
            map.insert(*key, Template::build(true, &[PHOSPHATE_SUGAR, ring, extra]));
        }
        map
    })
}

/// Maps a residue name (with force-field variants) to its template key.
fn template_key(name: &str) -> Option<&'static str> {
    let name = name.trim();
    let key = match name {
        "HIS" | "HSD" | "HSE" | "HSP" | "HID" | "HIE" | "HIP" | "HIS1" | "HIS2" | "HISA"
        | "HISB" | "HISD" | "HISE" | "HISH" | "HSC" => "HIS",
        "CYS" | "CYX" | "CYM" | "CYS1" | "CYS2" => "CYS",
        "ASP" | "ASH" | "ASPH" => "ASP",
        "GLU" | "GLH" | "GLUH" => "GLU",
        "LYS" | "LYN" | "LSN" | "LYSH" => "LYS",
        "ARG" | "ARN" => "ARG",
        "A" | "DA" | "RA" | "ADE" | "A5" | "A3" | "DA5" | "DA3" | "RA5" | "RA3" => "A",
        "G" | "DG" | "RG" | "GUA" | "G5" | "G3" | "DG5" | "DG3" | "RG5" | "RG3" => "G",
        "C" | "DC" | "RC" | "CYT" | "C5" | "C3" | "DC5" | "DC3" | "RC5" | "RC3" => "C",
        "U" | "DU" | "RU" | "URA" | "URI" | "U5" | "U3" | "RU5" | "RU3" => "U",
        "T" | "DT" | "RT" | "THY" | "DT5" | "DT3" => "T",
        "I" | "DI" => "I",
        other => {
            // AMBER terminal forms NALA / CALA.
            if other.len() == 4 && (other.starts_with('N') || other.starts_with('C')) {
                return template_key(&other[1..]).filter(|k| k.len() == 3);
            }
            return templates().get_key_value(other).map(|(k, _)| *k);
        }
    };
    Some(key)
}

/// The template for a residue name, if it is a standard amino acid or nucleotide.
pub(crate) fn template_for(name: &str) -> Option<&'static Template> {
    template_key(name).and_then(|k| templates().get(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn templates_resolve_variants() {
        let his = template_for("HSD").unwrap();
        let (cg, nd1) = (his.atom_id("CG").unwrap(), his.atom_id("ND1").unwrap());
        assert!(his.bonded(cg, nd1));
        assert!(!his.bonded(cg, his.atom_id("N").unwrap()));
        assert!(template_for("NALA").is_some());
        assert!(template_for("XK2").is_none());
        let dna = template_for("DA").unwrap();
        assert!(dna.nucleic);
        assert!(dna.bonded(dna.atom_id("C3*").unwrap(), dna.atom_id("O3'").unwrap()));
        assert!(template_for("TRP").unwrap().names.len() == 19);
    }
}
