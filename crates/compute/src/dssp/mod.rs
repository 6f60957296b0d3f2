//! Secondary structure assignment by DSSP (Kabsch & Sander 1983) as mkdssp implements it.
//!
//! Per model, the protein residues with N, CA, C and O form a backbone; the amide H is placed
//! 1 Å from N opposite the previous C=O (none for prolines and after chain breaks, where
//! C(i)–N(i+1) > 2.5 Å); H-bonds are the electrostatic energies below −0.5 kcal/mol among
//! residues with Cα–Cα < 9 Å, each donor keeping its two best acceptors. From them come
//! n-turns, α (H), 3₁₀ (G) and π (I) helices, bridges (B) and ladders (E, merged over β-bulges),
//! turns (T) and bends (S), with DSSP's priority H > B/E > G > I > T > S (I over H, see below).
//! mkdssp 4's polyproline class (P) is not assigned: such residues stay coil or bend.
//!
//! Convention: by default π helices win over α helices as in mkdssp ≥ 4 (with it the eight-state
//! strings equal mkdssp 4.2's on the 34 files of `shared/data/dssp`); [`DsspOptions::pi_priority`]
//! = false gives the original DSSP / mkdssp 2.x α-first rule. [`Flavour::Pydssp`] instead
//! reproduces pydssp / MDAnalysis's simplified rules, whose three-state strings differ from
//! mkdssp's on about 3 % of residues.

mod assign;
mod hbond;

use rayon::prelude::*;

use ferromol_data::{SecondaryStructure, Structure};

pub use hbond::energy as hbond_energy;

/// Which implementation's rules to follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Flavour {
    /// mkdssp (4.x): eight states, chain breaks, two best H-bonds per donor, β-bulges.
    #[default]
    Mkdssp,
    /// pydssp / MDAnalysis `DSSP(guess_hydrogens=True)`: H on the C–N–CA bisector at 1.01 Å,
    /// every H-bond below −0.5 kcal/mol, no break tests, strands = residues in any bridge.
    Pydssp,
}

/// Options of the DSSP assignment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DsspOptions {
    /// Let π helices (I) override α helices, as mkdssp ≥ 4 does (default true).
    pub pi_priority: bool,
    /// Rules to follow (default mkdssp).
    pub flavour: Flavour,
}

impl Default for DsspOptions {
    fn default() -> Self {
        DsspOptions {
            pi_priority: true,
            flavour: Flavour::Mkdssp,
        }
    }
}

/// One assigned model: structure residue indices of the protein residues and their classes.
struct ModelResult {
    residues: Vec<u32>,
    classes: Vec<SecondaryStructure>,
}

/// Runs DSSP on every model (models in parallel).
fn run(s: &Structure, opts: DsspOptions) -> Vec<ModelResult> {
    (0..s.model_count().max(1))
        .into_par_iter()
        .map(|m| {
            let bb = if s.model_count() == 0 {
                hbond::Backbone::default()
            } else {
                hbond::backbone(s, m, opts.flavour)
            };
            let acc = hbond::hbonds(&bb, opts.flavour);
            let classes = match opts.flavour {
                Flavour::Mkdssp => assign::assign(&bb, &acc, opts.pi_priority),
                Flavour::Pydssp => assign::assign_pydssp(&bb, &acc),
            };
            ModelResult {
                residues: bb.residue,
                classes,
            }
        })
        .collect()
}

/// DSSP class of every residue of `s` (non-protein residues and those without a backbone: Coil).
pub fn dssp(s: &Structure) -> Vec<SecondaryStructure> {
    dssp_with(s, DsspOptions::default())
}

/// [`dssp`] with explicit options.
pub fn dssp_with(s: &Structure, opts: DsspOptions) -> Vec<SecondaryStructure> {
    let mut out = vec![SecondaryStructure::Coil; s.residue_count()];
    for m in run(s, opts) {
        for (r, c) in m.residues.iter().zip(m.classes) {
            out[*r as usize] = c;
        }
    }
    out
}

/// One DSSP letter per protein residue (all models in order): H B E G I T S, `-` for coil.
pub fn dssp_codes(s: &Structure) -> String {
    dssp_codes_with(s, DsspOptions::default())
}

/// [`dssp_codes`] with explicit options.
pub fn dssp_codes_with(s: &Structure, opts: DsspOptions) -> String {
    run(s, opts)
        .into_iter()
        .flat_map(|m| m.classes.into_iter().map(code))
        .collect()
}

/// The DSSP letter of a class (`-` for coil).
pub fn code(c: SecondaryStructure) -> char {
    match c {
        SecondaryStructure::Coil => '-',
        SecondaryStructure::Helix => 'H',
        SecondaryStructure::Helix310 => 'G',
        SecondaryStructure::HelixPi => 'I',
        SecondaryStructure::Strand => 'E',
        SecondaryStructure::Bridge => 'B',
        SecondaryStructure::Turn => 'T',
        SecondaryStructure::Bend => 'S',
    }
}

/// Three-state reduction of a DSSP letter: H, G, I → `H`; E, B → `E`; everything else → `-`.
pub fn three_state(c: char) -> char {
    match c {
        'H' | 'G' | 'I' => 'H',
        'E' | 'B' => 'E',
        _ => '-',
    }
}

/// Fills `s.residues.secondary` from DSSP when the file gave none (all Coil) or `recompute` is set.
pub fn assign_secondary(s: &mut Structure, recompute: bool) {
    let n = s.residue_count();
    let has_any = s.residues.secondary.len() == n
        && s.residues
            .secondary
            .iter()
            .any(|&c| c != SecondaryStructure::Coil);
    if has_any && !recompute {
        return;
    }
    s.residues.secondary = dssp(s);
}
