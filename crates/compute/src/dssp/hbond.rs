//! Backbone extraction, amide hydrogen placement and the Kabsch–Sander electrostatic H-bond energy.

use rayon::prelude::*;

use ferromol_data::residue::is_amino_acid;
use ferromol_data::Structure;

use super::Flavour;
use crate::NeighbourGrid;

/// q1·q2·f = 0.42 e · 0.20 e · 332 kcal Å/mol: the coupling constant of the DSSP energy.
const COUPLING: f32 = 0.084 * 332.0;
/// Energies below this (kcal/mol) count as an H-bond.
pub const HBOND_CUTOFF: f32 = -0.5;
/// Floor of the energy, also used when two atoms nearly coincide.
const MIN_ENERGY: f32 = -9.9;
/// Atoms closer than this (Å) give the floor energy instead of a near-singular one.
const MIN_DISTANCE: f32 = 0.5;
/// Only residue pairs with CA–CA closer than this (Å) are evaluated, as in mkdssp.
const CA_CUTOFF: f32 = 9.0;
/// A C(i)–N(i+1) distance above this (Å) is a chain break.
const PEPTIDE_BREAK: f32 = 2.5;
/// Above this many residues the energy evaluation runs in parallel.
const PARALLEL_MIN: usize = 256;

/// Backbone of the protein residues of one model, in file order.
#[derive(Debug, Clone, Default)]
pub struct Backbone {
    /// Structure residue index of each backbone residue.
    pub residue: Vec<u32>,
    /// Structure chain index of each backbone residue.
    pub chain: Vec<u32>,
    /// Amide nitrogen.
    pub n: Vec<[f32; 3]>,
    /// Cα.
    pub ca: Vec<[f32; 3]>,
    /// Carbonyl carbon.
    pub c: Vec<[f32; 3]>,
    /// Carbonyl oxygen.
    pub o: Vec<[f32; 3]>,
    /// Amide hydrogen; `None` for prolines and residues that start a chain or follow a break.
    pub h: Vec<Option<[f32; 3]>>,
    /// Whether a chain break (new chain or long C–N gap) precedes the residue.
    pub break_before: Vec<bool>,
    /// `breaks[k]`: number of breaks before residues `1..=k`, for O(1) break tests.
    breaks: Vec<u32>,
}

impl Backbone {
    /// Number of backbone residues.
    pub fn len(&self) -> usize {
        self.residue.len()
    }

    /// Whether residues `a..=b` (a ≤ b) form one unbroken stretch.
    pub fn no_break(&self, a: usize, b: usize) -> bool {
        a <= b && b < self.len() && self.breaks[b] == self.breaks[a]
    }
}

/// Collects the residues of model `m` that carry N, CA, C and O and look like amino acids.
pub fn backbone(s: &Structure, m: usize, flavour: Flavour) -> Backbone {
    let mut bb = Backbone::default();
    let res = s.model_residues(m);
    for r in res.start as usize..res.end as usize {
        let name = s.residues.name[r].as_str();
        // ATOM-record residues with a full backbone count even when the name is unusual
        // (mkdssp reads every ATOM residue); ligands must also have a known amino-acid name.
        if s.residues.hetero[r] && !is_amino_acid(name) {
            continue;
        }
        let mut found: [Option<[f32; 3]>; 4] = [None; 4];
        let atoms = &s.residues.atoms[r];
        for a in atoms.start as usize..atoms.end.min(s.atoms.position.len() as u32) as usize {
            let slot = match s.atoms.name[a].trim() {
                "N" => 0,
                "CA" => 1,
                "C" => 2,
                "O" => 3,
                _ => continue,
            };
            // The first alternate location wins, as in mkdssp.
            if found[slot].is_none() {
                let p = s.atoms.position[a];
                if p.iter().all(|v| v.is_finite()) {
                    found[slot] = Some(p);
                }
            }
        }
        let [Some(n), Some(ca), Some(c), Some(o)] = found else {
            continue;
        };
        let chain = s.residues.chain[r];
        let k = bb.len();
        // A second residue at the same position is a microheterogeneity alternate (PRO 22 A /
        // SER 22 B): like mkdssp, keep the first.
        if k > 0 {
            let p = bb.residue[k - 1] as usize;
            if bb.chain[k - 1] == chain
                && s.residues.seq_id[p] == s.residues.seq_id[r]
                && s.residues.insertion_code[p] == s.residues.insertion_code[r]
            {
                continue;
            }
        }
        let brk = k == 0 || bb.chain[k - 1] != chain || dist(bb.c[k - 1], n) > PEPTIDE_BREAK;
        let new_chain = k == 0 || bb.chain[k - 1] != chain;
        let h = if name.trim() == "PRO" {
            None
        } else {
            match flavour {
                Flavour::Mkdssp if !brk => {
                    // 1 Å from N, antiparallel to the previous residue's C=O.
                    unit(sub(bb.c[k - 1], bb.o[k - 1])).map(|d| add(n, d, 1.0))
                }
                Flavour::Pydssp if !new_chain => {
                    // 1.01 Å from N along the bisector of C(i−1)→N and CA→N (120° angles).
                    let a = unit(sub(n, bb.c[k - 1]));
                    let b = unit(sub(n, ca));
                    match (a, b) {
                        (Some(a), Some(b)) => unit(add(a, b, 1.0)).map(|d| add(n, d, 1.01)),
                        _ => None,
                    }
                }
                _ => None,
            }
        };
        let prev_breaks = if k == 0 { 0 } else { bb.breaks[k - 1] };
        bb.residue.push(r as u32);
        bb.chain.push(chain);
        bb.n.push(n);
        bb.ca.push(ca);
        bb.c.push(c);
        bb.o.push(o);
        bb.h.push(h);
        bb.break_before.push(brk);
        bb.breaks.push(prev_breaks + brk as u32);
    }
    bb
}

/// DSSP's H-bond energy in kcal/mol of donor N–H `(n, h)` to acceptor C=O `(c, o)`.
pub fn energy(n: [f32; 3], h: [f32; 3], c: [f32; 3], o: [f32; 3]) -> f32 {
    ((raw_energy(n, h, c, o) * 1000.0).round() / 1000.0).max(MIN_ENERGY)
}

/// The energy before mkdssp's rounding to 0.001 kcal/mol (pydssp uses it as is).
fn raw_energy(n: [f32; 3], h: [f32; 3], c: [f32; 3], o: [f32; 3]) -> f32 {
    let r_on = dist(o, n);
    let r_ch = dist(c, h);
    let r_oh = dist(o, h);
    let r_cn = dist(c, n);
    if r_on < MIN_DISTANCE || r_ch < MIN_DISTANCE || r_oh < MIN_DISTANCE || r_cn < MIN_DISTANCE {
        return MIN_ENERGY;
    }
    // mkdssp then rounds to 0.001 kcal/mol ("DSSP compatibility"), which settles near-ties alike.
    COUPLING * (1.0 / r_on + 1.0 / r_ch - 1.0 / r_oh - 1.0 / r_cn)
}

/// For each backbone residue as donor (N–H), the acceptors (C=O) it is H-bonded to.
///
/// mkdssp flavour: of all acceptors the two lowest-energy ones are kept (visited in index order,
/// a new one only when strictly lower, as mkdssp does), then those below −0.5 kcal/mol count;
/// the donor's own C=O and that of the residue before are skipped. pydssp flavour: every
/// acceptor below −0.5 kcal/mol counts except residues i, i−1, i−2 and the model's last residue.
pub fn hbonds(bb: &Backbone, flavour: Flavour) -> Vec<Vec<u32>> {
    let n = bb.len();
    if n == 0 {
        return Vec::new();
    }
    let grid = NeighbourGrid::new(&bb.ca, CA_CUTOFF);
    let one = |d: usize| -> Vec<u32> {
        let Some(h) = bb.h[d] else {
            return Vec::new();
        };
        let mut cand: Vec<u32> = Vec::new();
        grid.for_each_within(bb.ca[d], CA_CUTOFF, |j, d2| {
            let j_ = j as usize;
            let local = match flavour {
                Flavour::Mkdssp => j_ == d || j_ + 1 == d,
                Flavour::Pydssp => j_ <= d && j_ + 2 >= d || j_ + 1 == n,
            };
            if d2 < CA_CUTOFF * CA_CUTOFF && !local {
                cand.push(j);
            }
        });
        cand.sort_unstable();
        match flavour {
            Flavour::Mkdssp => {
                let mut best = [(u32::MAX, 0.0f32); 2];
                for a in cand {
                    let a_ = a as usize;
                    let e = energy(bb.n[d], h, bb.c[a_], bb.o[a_]);
                    if e < best[0].1 {
                        best[1] = best[0];
                        best[0] = (a, e);
                    } else if e < best[1].1 {
                        best[1] = (a, e);
                    }
                }
                let mut out: Vec<u32> = best
                    .iter()
                    .filter(|&&(a, e)| a != u32::MAX && e < HBOND_CUTOFF)
                    .map(|&(a, _)| a)
                    .collect();
                out.sort_unstable();
                out
            }
            Flavour::Pydssp => cand
                .into_iter()
                .filter(|&a| {
                    let a_ = a as usize;
                    let e = raw_energy(bb.n[d], h, bb.c[a_], bb.o[a_]).max(MIN_ENERGY);
                    e < HBOND_CUTOFF
                })
                .collect(),
        }
    };
    if n >= PARALLEL_MIN {
        (0..n).into_par_iter().map(one).collect()
    } else {
        (0..n).map(one).collect()
    }
}

fn add(a: [f32; 3], b: [f32; 3], scale: f32) -> [f32; 3] {
    [
        a[0] + scale * b[0],
        a[1] + scale * b[1],
        a[2] + scale * b[2],
    ]
}

fn unit(a: [f32; 3]) -> Option<[f32; 3]> {
    let l = norm(a);
    (l > 1e-6).then(|| [a[0] / l, a[1] / l, a[2] / l])
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f32; 3]) -> f32 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Euclidean distance.
pub fn dist(a: [f32; 3], b: [f32; 3]) -> f32 {
    norm(sub(a, b))
}
