//! Bond perception from coordinates, covalent radii and standard residue templates.
//!
//! Rules, in the spirit of Mol* and VMD:
//! * heavy atoms bond when `min_distance < d < r_a + r_b + tolerance` (covalent radii);
//! * inside a standard amino acid or nucleotide only template bonds are kept, and between two
//!   standard residues only the chain links (C–N, O3'–P between consecutive residues of one chain,
//!   closer than `link_cutoff`) and disulfides; atoms a template does not know fall back on distance;
//! * each hydrogen bonds once, to its nearest eligible heavy atom (same residue preferred);
//! * waters bond only inside themselves; atoms of different models never bond, nor atoms of two
//!   different non-blank alternate locations;
//! * the generous tolerance's artefacts are pruned: a stretched bond (longer than `r_a + r_b +
//!   0.1`) closing a triangle with two shorter bonds is a 1–3 contact, and C/N beyond 4 and O
//!   beyond 2 partners lose their longest bonds.
//!
//! Atoms without a recorded element get one guessed from the first letter of their name.

use ferromol_data::residue::{self, ResidueKind};
use ferromol_data::{Bond, BondOrder, Element, Structure};
use rayon::prelude::*;

use crate::grid::NeighbourGrid;
use crate::templates::{template_for, Template};

/// Above this many atoms the hydrogen pass runs in parallel.
const PARALLEL_MIN_ATOMS: usize = 4096;

/// Tunable parameters of [`compute_bonds_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BondOptions {
    /// Added to the sum of covalent radii, in Å.
    pub tolerance: f32,
    /// Pairs closer than this (Å) are overlapping atoms, not bonds.
    pub min_distance: f32,
    /// Longest accepted peptide / phosphodiester link between consecutive residues, in Å.
    pub link_cutoff: f32,
    /// Whether standard residues use templates (false: pure distance criterion everywhere).
    pub use_templates: bool,
}

impl Default for BondOptions {
    fn default() -> Self {
        BondOptions {
            tolerance: 0.45,
            min_distance: 0.4,
            link_cutoff: 2.0,
            use_templates: true,
        }
    }
}

/// Computes bonds with the default [`BondOptions`]; sorted by `(a, b)`, `a < b`, order unknown.
pub fn compute_bonds(structure: &Structure) -> Vec<Bond> {
    compute_bonds_with(structure, &BondOptions::default())
}

/// How a residue's atoms bond.
#[derive(Clone, Copy)]
enum ResidueRule {
    /// A standard residue with a template.
    Template(&'static Template),
    /// A water: only bonds inside the residue.
    Water,
    /// Everything else: pure distance criterion.
    Distance,
}

/// Per-atom facts the pair test needs, gathered once.
struct Context<'a> {
    s: &'a Structure,
    opts: BondOptions,
    /// Recorded element, or the one guessed from the atom name when none is recorded.
    element: Vec<Element>,
    radius: Vec<f32>,
    hydrogen: Vec<bool>,
    alt: Vec<char>,
    model: Vec<u32>,
    rules: Vec<ResidueRule>,
    /// Template-local atom id, `u8::MAX` when the atom's residue has no template or lacks the name.
    tid: Vec<u8>,
}

const NO_TID: u8 = u8::MAX;

/// Computes bonds with explicit options; sorted by `(a, b)`, `a < b`, order unknown.
pub fn compute_bonds_with(structure: &Structure, options: &BondOptions) -> Vec<Bond> {
    let n = structure.atom_count();
    if n == 0 {
        return Vec::new();
    }
    let ctx = Context::new(structure, *options);
    let max_radius = ctx.radius.iter().cloned().fold(0.0f32, f32::max);
    let cutoff = (2.0 * max_radius + options.tolerance).max(options.link_cutoff);
    let positions = &structure.atoms.position;
    let grid = NeighbourGrid::new(positions, cutoff);

    let mut pairs: Vec<(u32, u32)> = grid.pairs_within_map(cutoff, |i, j, d2| {
        ctx.heavy_pair(i, j, d2).then_some((i, j))
    });

    let h_reach = Element::H.covalent_radius() + max_radius + options.tolerance;
    let attach = |i: usize| ctx.hydrogen_partner(&grid, i, h_reach);
    let hydrogens: Vec<(u32, u32)> = if n >= PARALLEL_MIN_ATOMS {
        (0..n)
            .into_par_iter()
            .with_min_len(256)
            .filter_map(attach)
            .collect()
    } else {
        (0..n).filter_map(attach).collect()
    };
    pairs.par_sort_unstable();
    pairs.dedup();
    let mut pairs = ctx.prune(pairs);
    pairs.extend(hydrogens);
    pairs.par_sort_unstable();
    pairs.dedup();
    pairs
        .into_iter()
        .map(|(a, b)| Bond {
            a,
            b,
            order: BondOrder::Unknown,
        })
        .collect()
}

impl<'a> Context<'a> {
    fn new(s: &'a Structure, opts: BondOptions) -> Context<'a> {
        let atoms = &s.atoms;
        let n = s.atom_count();
        let element: Vec<Element> = (0..n)
            .map(|i| {
                effective_element(
                    atoms.element.get(i).copied().unwrap_or_default(),
                    atoms.name.get(i).map(String::as_str).unwrap_or(""),
                )
            })
            .collect();
        let radius = element.iter().map(|e| e.covalent_radius()).collect();
        let hydrogen: Vec<bool> = element.iter().map(|&e| e == Element::H).collect();
        let alt = (0..n)
            .map(|i| match atoms.alt_loc.get(i).copied().unwrap_or(' ') {
                '\0' => ' ',
                c => c,
            })
            .collect();
        let rules: Vec<ResidueRule> = s
            .residues
            .name
            .iter()
            .map(|name| match residue::classify(name) {
                ResidueKind::Water => ResidueRule::Water,
                ResidueKind::AminoAcid | ResidueKind::Nucleotide if opts.use_templates => {
                    template_for(name).map_or(ResidueRule::Distance, ResidueRule::Template)
                }
                _ => ResidueRule::Distance,
            })
            .collect();
        let model_of_residue: Vec<u32> = s
            .residues
            .chain
            .iter()
            .map(|&c| s.chains.model.get(c as usize).copied().unwrap_or(0))
            .collect();
        let (model, tid): (Vec<u32>, Vec<u8>) = hydrogen
            .iter()
            .enumerate()
            .map(|(i, &is_h)| {
                let r = atoms.residue.get(i).map_or(usize::MAX, |&r| r as usize);
                let id = match (rules.get(r), atoms.name.get(i)) {
                    (Some(ResidueRule::Template(t)), Some(name)) if !is_h => {
                        t.atom_id(name).unwrap_or(NO_TID)
                    }
                    _ => NO_TID,
                };
                (model_of_residue.get(r).copied().unwrap_or(0), id)
            })
            .unzip();
        Context {
            s,
            opts,
            element,
            radius,
            hydrogen,
            alt,
            model,
            rules,
            tid,
        }
    }

    fn residue(&self, i: usize) -> usize {
        self.s
            .atoms
            .residue
            .get(i)
            .map_or(usize::MAX, |&r| r as usize)
    }

    fn rule(&self, r: usize) -> ResidueRule {
        self.rules.get(r).copied().unwrap_or(ResidueRule::Distance)
    }

    /// The checks every bond needs: same model, compatible altlocs, distance window.
    fn compatible(&self, i: usize, j: usize, d2: f32) -> bool {
        let (ai, aj) = (self.alt[i], self.alt[j]);
        let limit = self.radius[i] + self.radius[j] + self.opts.tolerance;
        self.model[i] == self.model[j]
            && (ai == ' ' || aj == ' ' || ai == aj)
            && d2 > self.opts.min_distance * self.opts.min_distance
            && d2 < limit * limit
    }

    /// Whether two heavy atoms (a grid pair) bond.
    fn heavy_pair(&self, i: u32, j: u32, d2: f32) -> bool {
        let (i, j) = (i as usize, j as usize);
        if self.hydrogen[i] || self.hydrogen[j] {
            return false;
        }
        let (ri, rj) = (self.residue(i), self.residue(j));
        if self.model[i] != self.model[j] {
            return false;
        }
        let (ti, tj) = (self.tid[i], self.tid[j]);
        if ri == rj {
            return match self.rule(ri) {
                ResidueRule::Template(t) if ti != NO_TID && tj != NO_TID => {
                    t.bonded(ti, tj) && self.compatible(i, j, d2)
                }
                _ => self.compatible(i, j, d2),
            };
        }
        match (self.rule(ri), self.rule(rj)) {
            (ResidueRule::Water, _) | (_, ResidueRule::Water) => false,
            (ResidueRule::Template(a), ResidueRule::Template(b))
                if ti != NO_TID && tj != NO_TID =>
            {
                self.template_link(i, j, ri, rj, a, b, d2)
            }
            _ => self.compatible(i, j, d2),
        }
    }

    /// Bonds between two standard residues: chain links and disulfides only.
    #[allow(clippy::too_many_arguments)]
    fn template_link(
        &self,
        i: usize,
        j: usize,
        ri: usize,
        rj: usize,
        a: &Template,
        b: &Template,
        d2: f32,
    ) -> bool {
        let (ti, tj) = (self.tid[i], self.tid[j]);
        if a.disulfide_atom() == Some(ti) && b.disulfide_atom() == Some(tj) {
            return self.compatible(i, j, d2);
        }
        let chain = &self.s.residues.chain;
        if a.nucleic != b.nucleic || chain.get(ri) != chain.get(rj) || ri.abs_diff(rj) != 1 {
            return false;
        }
        // Orient as (earlier residue's link atom, later residue's link atom).
        let (first, second, tf, ts) = if ri < rj {
            (a, b, ti, tj)
        } else {
            (b, a, tj, ti)
        };
        let linked = first.next_link_atom() == Some(tf) && second.prev_link_atom() == Some(ts);
        let (ai, aj) = (self.alt[i], self.alt[j]);
        linked
            && (ai == ' ' || aj == ' ' || ai == aj)
            && d2 > self.opts.min_distance * self.opts.min_distance
            && d2 < self.opts.link_cutoff * self.opts.link_cutoff
    }

    /// The bond of hydrogen `i` to its nearest eligible heavy atom, if any.
    fn hydrogen_partner(&self, grid: &NeighbourGrid, i: usize, reach: f32) -> Option<(u32, u32)> {
        if !self.hydrogen[i] {
            return None;
        }
        let ri = self.residue(i);
        let water_i = matches!(self.rule(ri), ResidueRule::Water);
        let mut best: Option<(bool, f32, u32)> = None;
        grid.for_each_within(self.s.atoms.position[i], reach, |j, d2| {
            let ju = j as usize;
            if self.hydrogen[ju] || !self.compatible(i, ju, d2) {
                return;
            }
            let rj = self.residue(ju);
            let same = ri == rj;
            if !same && (water_i || matches!(self.rule(rj), ResidueRule::Water)) {
                return;
            }
            // Prefer the own residue, then the shorter distance, then the lower index.
            let better = match best {
                None => true,
                Some((bs, bd, bj)) => {
                    (same, -d2, std::cmp::Reverse(j)) > (bs, -bd, std::cmp::Reverse(bj))
                }
            };
            if better {
                best = Some((same, d2, j));
            }
        });
        best.map(|(_, _, j)| {
            let i = i as u32;
            (i.min(j), i.max(j))
        })
    }
}

/// Bonds longer than `r_a + r_b + STRETCHED` Å are suspect: kept only when no shorter path closes
/// a triangle with them (real three-membered rings have normal bond lengths).
const STRETCHED: f32 = 0.1;

impl Context<'_> {
    fn dist2(&self, a: u32, b: u32) -> f32 {
        let (p, q) = (
            self.s.atoms.position[a as usize],
            self.s.atoms.position[b as usize],
        );
        (0..3).map(|k| (p[k] - q[k]) * (p[k] - q[k])).sum()
    }

    fn stretched(&self, a: u32, b: u32) -> bool {
        let limit = self.radius[a as usize] + self.radius[b as usize] + STRETCHED;
        self.dist2(a, b) > limit * limit
    }

    /// Removes the artefacts of the generous distance tolerance among heavy-atom bonds (sorted,
    /// unique): stretched bonds that close a triangle (the 1–3 contact C…P across a C–O–P angle in
    /// a squeezed snapshot) and, past the usual valence of C, N and O, the longest extra bonds.
    fn prune(&self, pairs: Vec<(u32, u32)>) -> Vec<(u32, u32)> {
        let n = self.radius.len();
        let adjacency = Adjacency::new(n, &pairs);
        let keep: Vec<bool> = pairs
            .par_iter()
            .map(|&(a, b)| {
                if !self.stretched(a, b) {
                    return true;
                }
                let d = self.dist2(a, b);
                // A common neighbour joined to both by shorter bonds makes (a, b) a 1–3 contact.
                !adjacency.of(a).iter().any(|&c| {
                    c != b
                        && self.dist2(a, c) < d
                        && self.dist2(b, c) < d
                        && adjacency.of(b).binary_search(&c).is_ok()
                })
            })
            .collect();
        let mut pairs: Vec<(u32, u32)> = pairs
            .into_iter()
            .zip(keep)
            .filter_map(|(p, k)| k.then_some(p))
            .collect();
        let adjacency = Adjacency::new(n, &pairs);
        let mut removed: Vec<(u32, u32)> = Vec::new();
        for atom in 0..n as u32 {
            let cap = match self.element[atom as usize].number() {
                6 | 7 => 4,
                8 => 2,
                _ => continue,
            };
            let mut partners: Vec<u32> = adjacency
                .of(atom)
                .iter()
                .copied()
                .filter(|&o| removed.binary_search(&(atom.min(o), atom.max(o))).is_err())
                .collect();
            if partners.len() <= cap {
                continue;
            }
            partners.sort_by(|&x, &y| self.dist2(atom, x).total_cmp(&self.dist2(atom, y)));
            for &o in &partners[cap..] {
                let key = (atom.min(o), atom.max(o));
                let at = removed.binary_search(&key).unwrap_or_else(|e| e);
                removed.insert(at, key);
            }
        }
        if !removed.is_empty() {
            pairs.retain(|p| removed.binary_search(p).is_err());
        }
        pairs
    }
}

/// Compressed adjacency lists (sorted neighbours per atom) of a bond list.
struct Adjacency {
    starts: Vec<u32>,
    neighbours: Vec<u32>,
}

impl Adjacency {
    fn new(n: usize, pairs: &[(u32, u32)]) -> Adjacency {
        let mut starts = vec![0u32; n + 1];
        for &(a, b) in pairs {
            starts[a as usize + 1] += 1;
            starts[b as usize + 1] += 1;
        }
        for i in 0..n {
            starts[i + 1] += starts[i];
        }
        let mut fill = starts.clone();
        let mut neighbours = vec![0u32; 2 * pairs.len()];
        for &(a, b) in pairs {
            neighbours[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
            neighbours[fill[b as usize] as usize] = a;
            fill[b as usize] += 1;
        }
        for i in 0..n {
            neighbours[starts[i] as usize..starts[i + 1] as usize].sort_unstable();
        }
        Adjacency { starts, neighbours }
    }

    fn of(&self, atom: u32) -> &[u32] {
        &self.neighbours
            [self.starts[atom as usize] as usize..self.starts[atom as usize + 1] as usize]
    }
}

/// The element to use for radii: the recorded one, else a guess from the atom name's first letter.
fn effective_element(element: Element, name: &str) -> Element {
    if element != Element::UNKNOWN {
        return element;
    }
    match name
        .trim()
        .trim_start_matches(|c: char| c.is_ascii_digit())
        .chars()
        .next()
    {
        Some('H') => Element::H,
        Some('C') => Element::C,
        Some('N') => Element::N,
        Some('O') => Element::O,
        Some('S') => Element::S,
        Some('P') => Element::P,
        _ => Element::UNKNOWN,
    }
}
