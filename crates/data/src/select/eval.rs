//! Evaluation of a selection tree over a structure: one boolean per atom.

use std::collections::{HashMap, HashSet};

use super::parser::{Flag, IntRange};
use super::parser::{FloatField, FloatTest, IntField, Level, Node, TextField};
use super::spatial::PointGrid;
use crate::residue::{self, ResidueKind};
use crate::structure::{Element, Structure};

/// Per-structure facts shared by all nodes of one evaluation.
pub(crate) struct Context<'a> {
    s: &'a Structure,
    positions: &'a [[f32; 3]],
    n: usize,
    /// Residue index per atom (`usize::MAX` when out of range).
    residue: Vec<usize>,
    /// Chain index per residue.
    res_chain: Vec<usize>,
    /// Model index per chain.
    chain_model: Vec<usize>,
    /// Classification per residue.
    kind: Vec<ResidueKind>,
}

const NONE: usize = usize::MAX;

impl<'a> Context<'a> {
    pub fn new(s: &'a Structure, positions: &'a [[f32; 3]]) -> Context<'a> {
        let n = s.atom_count();
        let nres = s.residue_count();
        let residue = (0..n)
            .map(|i| match s.atoms.residue.get(i) {
                Some(&r) if (r as usize) < nres => r as usize,
                _ => NONE,
            })
            .collect();
        let res_chain = (0..nres)
            .map(|r| match s.residues.chain.get(r) {
                Some(&c) if (c as usize) < s.chain_count() => c as usize,
                _ => NONE,
            })
            .collect();
        let chain_model = (0..s.chain_count())
            .map(|c| match s.chains.model.get(c) {
                Some(&m) if (m as usize) < s.model_count() => m as usize,
                _ => NONE,
            })
            .collect();
        let kind = s
            .residues
            .name
            .iter()
            .map(|r| residue::classify(r))
            .collect();
        Context {
            s,
            positions,
            n,
            residue,
            res_chain,
            chain_model,
            kind,
        }
    }

    fn chain_of(&self, i: usize) -> usize {
        self.res_chain.get(self.residue[i]).copied().unwrap_or(NONE)
    }

    fn model_of(&self, i: usize) -> usize {
        self.chain_model
            .get(self.chain_of(i))
            .copied()
            .unwrap_or(NONE)
    }

    fn kind_of(&self, i: usize) -> ResidueKind {
        self.kind
            .get(self.residue[i])
            .copied()
            .unwrap_or(ResidueKind::Other)
    }

    fn name(&self, i: usize) -> &str {
        self.s.atoms.name.get(i).map_or("", |n| n.trim())
    }

    fn position(&self, i: usize) -> [f32; 3] {
        self.positions.get(i).copied().unwrap_or([f32::NAN; 3])
    }

    fn per_atom(&self, f: impl Fn(usize) -> bool) -> Vec<bool> {
        (0..self.n).map(f).collect()
    }

    /// Evaluates a node to one flag per atom.
    pub fn eval(&self, node: &Node) -> Vec<bool> {
        match node {
            Node::All => vec![true; self.n],
            Node::Nothing => vec![false; self.n],
            Node::Flag(f) => self.per_atom(|i| self.flag(*f, i)),
            Node::Text(field, patterns) => self.per_atom(|i| self.text(*field, i, patterns)),
            Node::Int(field, ranges) => self.per_atom(|i| self.int(*field, i, ranges)),
            Node::Float(field, test) => self.per_atom(|i| {
                let v = self.float(*field, i);
                match test {
                    FloatTest::Compare(op, x) => op.test(v, *x),
                    FloatTest::Ranges(rs) => rs.iter().any(|(lo, hi)| *lo <= v && v <= *hi),
                }
            }),
            Node::Not(a) => self.eval(a).into_iter().map(|v| !v).collect(),
            Node::And(a, b) => zip(self.eval(a), self.eval(b), |x, y| x && y),
            Node::Or(a, b) => zip(self.eval(a), self.eval(b), |x, y| x || y),
            Node::Within {
                distance,
                exclude,
                inner,
            } => {
                let target = self.eval(inner);
                let mut out = self.within(&target, *distance);
                if *exclude {
                    out.iter_mut().zip(&target).for_each(|(o, t)| *o &= !t);
                }
                out
            }
            Node::Same(level, inner) => self.same(*level, &self.eval(inner)),
        }
    }

    fn flag(&self, f: Flag, i: usize) -> bool {
        match f {
            Flag::Protein => self.kind_of(i) == ResidueKind::AminoAcid,
            Flag::Nucleic => self.kind_of(i) == ResidueKind::Nucleotide,
            Flag::Water => self.kind_of(i) == ResidueKind::Water,
            Flag::Ion => self.kind_of(i) == ResidueKind::Ion,
            Flag::Hetero => self
                .s
                .residues
                .hetero
                .get(self.residue[i])
                .copied()
                .unwrap_or(false),
            Flag::Backbone => residue::is_backbone_atom(self.kind_of(i), self.name(i)),
            Flag::Sidechain => {
                let name = self.name(i);
                self.kind_of(i) == ResidueKind::AminoAcid
                    && !residue::PROTEIN_BACKBONE.contains(&name)
                    && !residue::PROTEIN_BACKBONE_HYDROGENS.contains(&name)
            }
            Flag::Hydrogen => match self.s.atoms.element.get(i).copied() {
                Some(e) if e != Element::UNKNOWN => e == Element::H,
                // No element recorded: fall back on the name, as VMD does.
                _ => self
                    .name(i)
                    .trim_start_matches(|c: char| c.is_ascii_digit())
                    .starts_with('H'),
            },
        }
    }

    fn text(&self, field: TextField, i: usize, patterns: &[super::pattern::Pattern]) -> bool {
        let mut buf = [0u8; 4];
        let value: &str = match field {
            TextField::Name => self.name(i),
            TextField::ResName => self
                .s
                .residues
                .name
                .get(self.residue[i])
                .map_or("", |n| n.trim()),
            TextField::Chain => {
                let c = self.chain_of(i);
                let author = self.s.chains.author.get(c).map_or("", |a| a.as_str());
                if author.is_empty() {
                    self.s.chains.label.get(c).map_or("", |l| l.as_str())
                } else {
                    author
                }
            }
            TextField::Segment => self
                .s
                .chains
                .segment
                .get(self.chain_of(i))
                .map_or("", |g| g.trim()),
            TextField::Element => {
                let e = self.s.atoms.element.get(i).copied().unwrap_or_default();
                return patterns.iter().any(|p| p.matches_ignore_case(e.symbol()));
            }
            TextField::AltLoc => match self.s.atoms.alt_loc.get(i).copied() {
                None | Some(' ') | Some('\0') => "",
                Some(c) => c.encode_utf8(&mut buf),
            },
        };
        patterns.iter().any(|p| p.matches(value))
    }

    fn int(&self, field: IntField, i: usize, ranges: &[IntRange]) -> bool {
        let r = self.residue[i];
        let (value, icode) = match field {
            IntField::ResId => match self.s.residues.seq_id.get(r) {
                Some(&v) => (
                    v as i64,
                    self.s
                        .residues
                        .insertion_code
                        .get(r)
                        .copied()
                        .unwrap_or(' '),
                ),
                None => return false,
            },
            IntField::Index => (i as i64, ' '),
            IntField::Serial => match self.s.atoms.serial.get(i) {
                Some(&v) => (v, ' '),
                None => return false,
            },
            IntField::Model => match self.s.models.number.get(self.model_of(i)) {
                Some(&v) => (v as i64, ' '),
                None => return false,
            },
            IntField::ResidueIndex if r != NONE => (r as i64, ' '),
            IntField::ResidueIndex => return false,
        };
        ranges
            .iter()
            .any(|rg| rg.lo <= value && value <= rg.hi && rg.icode.is_none_or(|c| c == icode))
    }

    fn float(&self, field: FloatField, i: usize) -> f64 {
        let v = match field {
            FloatField::X => self.position(i)[0],
            FloatField::Y => self.position(i)[1],
            FloatField::Z => self.position(i)[2],
            FloatField::Occupancy => self.s.atoms.occupancy.get(i).copied().unwrap_or(f32::NAN),
            FloatField::Beta => self.s.atoms.b_factor.get(i).copied().unwrap_or(f32::NAN),
        };
        v as f64
    }

    /// Atoms within `d` of any target atom of the same model.
    fn within(&self, target: &[bool], d: f32) -> Vec<bool> {
        let mut by_model: HashMap<usize, Vec<usize>> = HashMap::new();
        for i in (0..self.n).filter(|&i| target[i]) {
            by_model.entry(self.model_of(i)).or_default().push(i);
        }
        let grids: HashMap<usize, PointGrid> = by_model
            .into_iter()
            .map(|(m, atoms)| {
                (
                    m,
                    PointGrid::new(atoms.iter().map(|&i| self.position(i)), d),
                )
            })
            .collect();
        self.per_atom(|i| {
            target[i]
                || grids
                    .get(&self.model_of(i))
                    .is_some_and(|g| g.any_within(self.position(i), d))
        })
    }

    /// Atoms sharing the residue / chain / segment / model of any selected atom.
    fn same(&self, level: Level, selected: &[bool]) -> Vec<bool> {
        let key: Vec<usize> = match level {
            Level::Residue => self.residue.clone(),
            Level::Chain => (0..self.n).map(|i| self.chain_of(i)).collect(),
            Level::Model => (0..self.n).map(|i| self.model_of(i)).collect(),
            Level::Segment => {
                let mut ids: HashMap<&str, usize> = HashMap::new();
                let chain_seg: Vec<usize> = self
                    .s
                    .chains
                    .segment
                    .iter()
                    .map(|g| {
                        let next = ids.len();
                        *ids.entry(g.trim()).or_insert(next)
                    })
                    .collect();
                (0..self.n)
                    .map(|i| chain_seg.get(self.chain_of(i)).copied().unwrap_or(NONE))
                    .collect()
            }
        };
        let mut marked: HashSet<usize> = HashSet::new();
        for i in (0..self.n).filter(|&i| selected[i] && key[i] != NONE) {
            marked.insert(key[i]);
        }
        self.per_atom(|i| selected[i] || marked.contains(&key[i]))
    }
}

fn zip(a: Vec<bool>, b: Vec<bool>, f: impl Fn(bool, bool) -> bool) -> Vec<bool> {
    a.into_iter().zip(b).map(|(x, y)| f(x, y)).collect()
}
