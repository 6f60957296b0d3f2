//! Solvent-accessible surface area by Shrake & Rupley (1973), with freesasa's default radii.
//!
//! Each atom's sphere, enlarged by the probe radius, carries `points` test points on a golden
//! spiral; a point is exposed when no neighbouring enlarged sphere contains it, and the atom's
//! area is its sphere's area times the exposed fraction. Atoms are processed in parallel and
//! occluders come from a [`NeighbourGrid`]; models never occlude each other.
//!
//! Radii ([`protor_radius`]) follow freesasa 2.x's default classifier, the ProtOr set of Tsai et
//! al. (1999), keyed by residue and atom name for the 20 standard amino acids plus SEC, PYL,
//! MSE, ASX, GLX and the ACE/NH2 caps (for ASX/GLX only their backbone and the atoms they share
//! with ASN/GLN), and the nucleotides A C G U I, DA DC DG DT DU DI, T (P 1.80 Å, the rest by the
//! same types):
//!
//! | ProtOr type | Radius (Å) | Atoms |
//! |---|---|---|
//! | C4H1/C4H2/C4H3 | 1.88 | CA, aliphatic side-chain carbons |
//! | C3H0 | 1.61 | carbonyl C, CG of ASN/ASP/PHE/TYR/TRP/HIS, CD of GLN/GLU, CZ of ARG/TYR, CD2/CE2 of TRP |
//! | C3H1 | 1.76 | aromatic CH carbons (PHE, TYR, TRP, HIS ring CH), ACE C |
//! | N3H0–N4H3 | 1.64 | every nitrogen |
//! | O1H0 | 1.42 | carbonyl O, OD1 of ASN/ASP, OE1 of GLN/GLU |
//! | O2H1 | 1.46 | OXT, OD2 of ASP, OE2 of GLU, OG, OG1, OH |
//! | S2H0/S2H1 | 1.77 | SG, SD |
//! | Se | 1.90 | SE |
//!
//! Every other atom (ligands, nucleic acids, force-field names such as CHARMM's ILE `CD` or
//! `OT1`, residue names like `HSD`) gets its element's van der Waals radius, as freesasa's
//! fallback does (C 1.70, N 1.55, O 1.52, S 1.80, P 1.80…).

use rayon::prelude::*;

use ferromol_data::residue::is_water;
use ferromol_data::{Element, Structure};

pub(crate) mod occlusion;

use occlusion::{Cells, Occluders, Points};

/// Above this many atoms the per-atom loop runs in parallel.
const PARALLEL_MIN: usize = 512;

/// Options of [`sasa_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SasaOptions {
    /// Probe (solvent) radius in Å.
    pub probe: f32,
    /// Test points per atom.
    pub points: usize,
    /// Include hydrogen atoms (freesasa: off by default).
    pub include_hydrogens: bool,
    /// Include HETATM residues other than water (freesasa: off by default).
    pub include_hetero: bool,
    /// Include waters (off by default).
    pub include_water: bool,
    /// Compute every model (each on its own); by default only the first, as freesasa does.
    pub all_models: bool,
}

impl Default for SasaOptions {
    fn default() -> Self {
        SasaOptions {
            probe: 1.4,
            points: 100,
            include_hydrogens: false,
            include_hetero: false,
            include_water: false,
            all_models: false,
        }
    }
}

/// Areas in Å²: per atom (0 for skipped atoms and models not computed), per residue and in total.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SasaResult {
    /// Solvent-accessible area of each atom.
    pub per_atom: Vec<f32>,
    /// Sum over each residue's atoms.
    pub per_residue: Vec<f32>,
    /// Sum over all atoms.
    pub total: f64,
}

/// Shrake–Rupley SASA with `probe` Å and `points` test points, freesasa's default atom selection.
pub fn sasa(s: &Structure, probe: f32, points: usize) -> SasaResult {
    sasa_with(
        s,
        &SasaOptions {
            probe,
            points,
            ..SasaOptions::default()
        },
    )
}

/// Unit test points on a golden spiral (the same construction as freesasa's).
pub fn golden_spiral(n: usize) -> Vec<[f32; 3]> {
    let dlong = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let dz = 2.0 / n as f64;
    (0..n)
        .map(|k| {
            let z = 1.0 - dz / 2.0 - k as f64 * dz;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let lon = k as f64 * dlong;
            [(lon.cos() * r) as f32, (lon.sin() * r) as f32, z as f32]
        })
        .collect()
}

/// ProtOr radius (Å) of an atom of a standard residue, as freesasa's default classifier gives.
pub fn protor_radius(residue: &str, atom: &str) -> Option<f32> {
    const C4: f32 = 1.88;
    const C3H0: f32 = 1.61;
    const C3H1: f32 = 1.76;
    const N: f32 = 1.64;
    const O1: f32 = 1.42;
    const O2: f32 = 1.46;
    const S: f32 = 1.77;
    const SE: f32 = 1.90;
    let res = residue.trim();
    let atom = atom.trim();
    match res {
        "ACE" => {
            return match atom {
                "C" => Some(C3H1),
                "O" => Some(O1),
                "CH3" => Some(C4),
                _ => None,
            }
        }
        "NH2" => return (atom == "N").then_some(N),
        "A" | "C" | "G" | "U" | "I" | "DA" | "DC" | "DG" | "DT" | "DU" | "DI" | "T" => {
            return nucleotide_radius(res, atom)
        }
        _ => {}
    }
    let side: &[(&str, f32)] = match res {
        "ALA" => &[("CB", C4)],
        "ARG" => &[
            ("CB", C4),
            ("CG", C4),
            ("CD", C4),
            ("NE", N),
            ("CZ", C3H0),
            ("NH1", N),
            ("NH2", N),
        ],
        "ASN" => &[("CB", C4), ("CG", C3H0), ("OD1", O1), ("ND2", N)],
        "ASP" => &[("CB", C4), ("CG", C3H0), ("OD1", O1), ("OD2", O2)],
        "CYS" => &[("CB", C4), ("SG", S)],
        "GLN" => &[
            ("CB", C4),
            ("CG", C4),
            ("CD", C3H0),
            ("OE1", O1),
            ("NE2", N),
        ],
        "GLU" => &[
            ("CB", C4),
            ("CG", C4),
            ("CD", C3H0),
            ("OE1", O1),
            ("OE2", O2),
        ],
        "GLY" => &[],
        "HIS" => &[
            ("CB", C4),
            ("CG", C3H0),
            ("ND1", N),
            ("CD2", C3H1),
            ("CE1", C3H1),
            ("NE2", N),
        ],
        "ILE" => &[("CB", C4), ("CG1", C4), ("CG2", C4), ("CD1", C4)],
        "LEU" => &[("CB", C4), ("CG", C4), ("CD1", C4), ("CD2", C4)],
        "LYS" => &[("CB", C4), ("CG", C4), ("CD", C4), ("CE", C4), ("NZ", N)],
        "MET" => &[("CB", C4), ("CG", C4), ("SD", S), ("CE", C4)],
        "MSE" => &[("CB", C4), ("CG", C4), ("SE", SE), ("CE", C4)],
        "PHE" => &[
            ("CB", C4),
            ("CG", C3H0),
            ("CD1", C3H1),
            ("CD2", C3H1),
            ("CE1", C3H1),
            ("CE2", C3H1),
            ("CZ", C3H1),
        ],
        "PRO" => &[("CB", C4), ("CG", C4), ("CD", C4)],
        "SER" => &[("CB", C4), ("OG", O2)],
        "THR" => &[("CB", C4), ("OG1", O2), ("CG2", C4)],
        "TRP" => &[
            ("CB", C4),
            ("CG", C3H0),
            ("CD1", C3H1),
            ("CD2", C3H0),
            ("NE1", N),
            ("CE2", C3H0),
            ("CE3", C3H1),
            ("CZ2", C3H1),
            ("CZ3", C3H1),
            ("CH2", C3H1),
        ],
        "TYR" => &[
            ("CB", C4),
            ("CG", C3H0),
            ("CD1", C3H1),
            ("CD2", C3H1),
            ("CE1", C3H1),
            ("CE2", C3H1),
            ("CZ", C3H0),
            ("OH", O2),
        ],
        "VAL" => &[("CB", C4), ("CG1", C4), ("CG2", C4)],
        "SEC" => &[("CB", C4), ("SE", SE)],
        "PYL" => &[
            ("CB", C4),
            ("CG", C4),
            ("CD", C4),
            ("CE", C4),
            ("NZ", N),
            ("CD2", C4),
            ("CE2", C3H1),
        ],
        "ASX" => &[("CB", C4), ("CG", C3H0)],
        "GLX" => &[("CB", C4), ("CG", C4), ("CD", C3H0)],
        _ => return None,
    };
    match atom {
        "N" => Some(N),
        "CA" => Some(C4),
        "C" => Some(C3H0),
        "O" => Some(O1),
        "OXT" => Some(O2),
        _ => side.iter().find(|(a, _)| *a == atom).map(|&(_, r)| r),
    }
}

/// ProtOr radius of a nucleotide atom (freesasa's default classifier covers A C G U I and the
/// deoxy forms DA DC DG DT DU DI T).
fn nucleotide_radius(res: &str, atom: &str) -> Option<f32> {
    const C4: f32 = 1.88;
    const C3H0: f32 = 1.61;
    const C3H1: f32 = 1.76;
    const N: f32 = 1.64;
    const O1: f32 = 1.42;
    const O2: f32 = 1.46;
    let rna = matches!(res, "A" | "C" | "G" | "U" | "I");
    let base = res.trim_start_matches('D');
    let purine = matches!(base, "A" | "G" | "I");
    let r = match atom {
        "P" => 1.80,
        "OP1" => O1,
        "OP2" | "OP3" | "O5'" | "O4'" | "O3'" => O2,
        "O2'" if rna => O2,
        "C5'" | "C4'" | "C3'" | "C2'" | "C1'" => C4,
        "N1" | "N3" => N,
        "C4" => C3H0,
        _ if purine => match atom {
            "N9" | "N7" => N,
            "C8" => C3H1,
            "C5" | "C6" => C3H0,
            "C2" if base == "G" => C3H0,
            "C2" => C3H1,
            "N6" if base == "A" => N,
            "O6" if base != "A" => O1,
            "N2" if base == "G" => N,
            _ => return None,
        },
        _ => match atom {
            "C2" => C3H0,
            "O2" => O1,
            "C6" => C3H1,
            "C5" if base == "T" => C3H0,
            "C5" => C3H1,
            "N4" if base == "C" => N,
            "O4" if base != "C" => O1,
            "C7" if base == "T" => C4,
            _ => return None,
        },
    };
    Some(r)
}

/// Radius of atom `i` of `s`: ProtOr where known, the element's van der Waals radius otherwise.
pub fn atom_radius(s: &Structure, i: usize) -> f32 {
    let r = s.atoms.residue[i] as usize;
    protor_radius(&s.residues.name[r], &s.atoms.name[i])
        .unwrap_or_else(|| s.atoms.element[i].vdw_radius())
}

/// Alternate-location label of atom `a`, `None` when blank.
fn alt_of(s: &Structure, a: usize) -> Option<char> {
    match s.atoms.alt_loc.get(a).copied() {
        None | Some(' ') | Some('\0') => None,
        c => c,
    }
}

/// Which atoms take part: hydrogens, HETATM residues and waters as the options say, and one
/// conformer per residue position: the file's first alternate-location label where the position
/// has it (so microheterogeneous residues, split into one residue per name, count once), else
/// the position's first label.
fn selected(s: &Structure, opts: &SasaOptions) -> Vec<bool> {
    let n = s.atom_count();
    let mut keep = vec![false; n];
    let global_first = (0..n).find_map(|a| alt_of(s, a));
    let atoms_of = |r: usize| {
        let a = &s.residues.atoms[r];
        a.start as usize..(a.end as usize).min(n)
    };
    let position = |r: usize| {
        (
            s.residues.chain[r],
            s.residues.seq_id[r],
            s.residues.insertion_code[r],
        )
    };
    let mut r = 0;
    while r < s.residue_count() {
        // Consecutive residues at the same chain position are alternates of one another.
        let mut end = r + 1;
        while end < s.residue_count() && position(end) == position(r) {
            end += 1;
        }
        let labels = (r..end).flat_map(atoms_of).filter_map(|a| alt_of(s, a));
        let mut first = None;
        let mut has_global = false;
        for l in labels {
            first.get_or_insert(l);
            has_global |= Some(l) == global_first;
        }
        let chosen = if has_global { global_first } else { first };
        for res in r..end {
            let water = is_water(&s.residues.name[res]);
            if (water && !opts.include_water)
                || (!water && s.residues.hetero[res] && !opts.include_hetero)
            {
                continue;
            }
            for a in atoms_of(res) {
                if !opts.include_hydrogens && s.atoms.element[a] == Element(1) {
                    continue;
                }
                if !s.atoms.position[a].iter().all(|v| v.is_finite()) {
                    continue;
                }
                let alt = alt_of(s, a);
                keep[a] = alt.is_none() || alt == chosen;
            }
        }
        r = end;
    }
    keep
}

/// Shrake–Rupley SASA with explicit options.
pub fn sasa_with(s: &Structure, opts: &SasaOptions) -> SasaResult {
    let n_atoms = s.atom_count();
    let mut per_atom = vec![0.0f32; n_atoms];
    let keep = selected(s, opts);
    let points = Points::new(&golden_spiral(opts.points));
    let probe = if opts.probe.is_finite() {
        opts.probe.max(0.0)
    } else {
        0.0
    };
    let models = if opts.all_models {
        s.model_count()
    } else {
        s.model_count().min(1)
    };
    for m in 0..models {
        let range = s.model_atoms(m);
        let idx: Vec<u32> = (range.start..range.end)
            .filter(|&a| keep[a as usize])
            .collect();
        if idx.is_empty() {
            continue;
        }
        let pos: Vec<[f32; 3]> = idx.iter().map(|&a| s.atoms.position[a as usize]).collect();
        let rad: Vec<f32> = idx
            .iter()
            .map(|&a| atom_radius(s, a as usize) + probe)
            .collect();
        let cells = Cells::new(&pos, &rad);
        // Atoms in cell order, so that neighbouring atoms read neighbouring memory.
        let area = |a: usize, scratch: &mut Occluders| -> f32 {
            crate::simd::dispatch(|| cells.area(a, &points, scratch))
        };
        let sorted: Vec<f32> = if idx.len() >= PARALLEL_MIN {
            (0..idx.len())
                .into_par_iter()
                .map_init(Occluders::default, |s, a| area(a, s))
                .collect()
        } else {
            let mut scratch = Occluders::default();
            (0..idx.len()).map(|a| area(a, &mut scratch)).collect()
        };
        let mut areas = vec![0.0f32; idx.len()];
        for (&k, v) in cells.order.iter().zip(sorted) {
            areas[k as usize] = v;
        }
        for (&a, v) in idx.iter().zip(areas) {
            per_atom[a as usize] = v;
        }
    }
    let mut per_residue = vec![0.0f32; s.residue_count()];
    let mut total = 0.0f64;
    for (a, &v) in per_atom.iter().enumerate() {
        per_residue[s.atoms.residue[a] as usize] += v;
        total += v as f64;
    }
    SasaResult {
        per_atom,
        per_residue,
        total,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radii_follow_freesasa_classifier() {
        // Values read from freesasa 2.2.1's `Classifier().radius(residue, atom)`.
        let cases = [
            ("ALA", "CB", Some(1.88)),
            ("PHE", "CG", Some(1.61)),
            ("PHE", "CZ", Some(1.76)),
            ("TYR", "CZ", Some(1.61)),
            ("ASP", "OD2", Some(1.46)),
            ("GLU", "OE1", Some(1.42)),
            ("TRP", "CE2", Some(1.61)),
            ("HIS", "CE1", Some(1.76)),
            ("ALA", "OXT", Some(1.46)),
            ("ACE", "C", Some(1.76)),
            ("MSE", "SE", Some(1.90)),
            ("DT", "C7", Some(1.88)),
            ("DT", "C5", Some(1.61)),
            ("U", "C5", Some(1.76)),
            ("A", "C2", Some(1.76)),
            ("G", "C2", Some(1.61)),
            ("G", "O6", Some(1.42)),
            ("A", "O2'", Some(1.46)),
            ("DA", "O2'", None),
            ("ILE", "CD", None),
            ("HSD", "CB", None),
        ];
        for (r, a, want) in cases {
            assert_eq!(protor_radius(r, a), want, "{r} {a}");
        }
    }

    #[test]
    fn spiral_points_are_unit_and_balanced() {
        let pts = golden_spiral(100);
        assert_eq!(pts.len(), 100);
        let mut c = [0.0f64; 3];
        for p in &pts {
            let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!((l - 1.0).abs() < 1e-5);
            for k in 0..3 {
                c[k] += p[k] as f64 / 100.0;
            }
        }
        assert!(c.iter().all(|v| v.abs() < 0.02), "{c:?}");
    }
}
