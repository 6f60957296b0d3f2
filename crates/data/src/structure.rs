//! Molecular structures stored as flat arrays (struct of arrays), models → chains → residues → atoms.

use std::ops::Range;

/// Chemical element, by atomic number (0 = unknown).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, PartialOrd, Ord)]
pub struct Element(pub u8);

/// Bond order as files record it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum BondOrder {
    /// Order not known (computed bonds, CONECT records).
    #[default]
    Unknown,
    /// Single bond.
    Single,
    /// Double bond.
    Double,
    /// Triple bond.
    Triple,
    /// Aromatic bond.
    Aromatic,
}

/// A bond between two atoms, by atom index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Bond {
    /// First atom index (always smaller than `b` once normalised).
    pub a: u32,
    /// Second atom index.
    pub b: u32,
    /// Bond order.
    pub order: BondOrder,
}

/// Secondary structure class of a residue.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SecondaryStructure {
    /// Coil, turn, bend or unknown.
    #[default]
    Coil,
    /// α helix.
    Helix,
    /// 3₁₀ helix.
    Helix310,
    /// π helix.
    HelixPi,
    /// β strand.
    Strand,
    /// Isolated β bridge.
    Bridge,
    /// Hydrogen-bonded turn.
    Turn,
    /// Bend.
    Bend,
}

/// Unit cell: lengths in Å and angles in degrees, plus space group name.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct UnitCell {
    /// a, b, c in Å.
    pub lengths: [f32; 3],
    /// α, β, γ in degrees.
    pub angles: [f32; 3],
    /// Hermann–Mauguin space group symbol as written in the file.
    pub space_group: String,
}

/// A 3×4 affine operator (rotation/scale in the first three columns, translation in the last), row-major.
pub type Operator = [[f32; 4]; 3];

/// A biological assembly: operator lists applied to chains.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Assembly {
    /// Assembly id as written in the file.
    pub id: String,
    /// Free-text details.
    pub details: String,
    /// Each generator applies its operators to the chains (label asym ids) it names.
    pub generators: Vec<AssemblyGenerator>,
}

/// One generator of an assembly.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AssemblyGenerator {
    /// Chains (label asym ids) the operators apply to.
    pub chains: Vec<String>,
    /// Operators, each with its id (products already expanded).
    pub operators: Vec<(String, Operator)>,
}

/// An entity (a distinct molecule type).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Entity {
    /// Entity id.
    pub id: String,
    /// polymer, non-polymer, water, branched…
    pub kind: String,
    /// Description.
    pub description: String,
}

/// Per-atom columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Atoms {
    /// Cartesian position in Å.
    pub position: Vec<[f32; 3]>,
    /// Element.
    pub element: Vec<Element>,
    /// Atom name (e.g. `CA`).
    pub name: Vec<String>,
    /// Alternate location indicator (`\0`/' ' when none).
    pub alt_loc: Vec<char>,
    /// Occupancy.
    pub occupancy: Vec<f32>,
    /// B-factor.
    pub b_factor: Vec<f32>,
    /// Formal charge.
    pub formal_charge: Vec<i8>,
    /// Serial number as in the file.
    pub serial: Vec<i64>,
    /// Index of the residue the atom belongs to.
    pub residue: Vec<u32>,
}

/// Per-residue columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Residues {
    /// Residue name (e.g. `ALA`).
    pub name: Vec<String>,
    /// Residue sequence number (author numbering).
    pub seq_id: Vec<i32>,
    /// Insertion code (' ' when none).
    pub insertion_code: Vec<char>,
    /// Whether the residue came from HETATM records (or is non-polymer).
    pub hetero: Vec<bool>,
    /// Secondary structure.
    pub secondary: Vec<SecondaryStructure>,
    /// Atom index range of the residue.
    pub atoms: Vec<Range<u32>>,
    /// Index of the chain the residue belongs to.
    pub chain: Vec<u32>,
}

/// Per-chain columns.
///
/// A chain is a contiguous run of residues in file order: PDB readers start one at each TER,
/// chain id or segment id change, mmCIF readers at each `label_asym_id` change. Several chains
/// may share an author id (a protein and its ligands); see [`Structure::author_chain_names`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Chains {
    /// Label asym id (mmCIF `label_asym_id`; PDB chain id otherwise).
    pub label: Vec<String>,
    /// Author chain id.
    pub author: Vec<String>,
    /// Entity index, if known.
    pub entity: Vec<Option<u32>>,
    /// Residue index range of the chain.
    pub residues: Vec<Range<u32>>,
    /// Index of the model the chain belongs to.
    pub model: Vec<u32>,
    /// Segment id (PDB columns 73–76, PSF segid), empty when none.
    pub segment: Vec<String>,
}

/// Per-model columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Models {
    /// Model number as in the file.
    pub number: Vec<i32>,
    /// Chain index range of the model.
    pub chains: Vec<Range<u32>>,
}

/// A molecular structure: hierarchy plus bonds, cell, entities and assemblies.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Structure {
    /// Title or identifier.
    pub title: String,
    /// Atom columns.
    pub atoms: Atoms,
    /// Residue columns.
    pub residues: Residues,
    /// Chain columns.
    pub chains: Chains,
    /// Model columns.
    pub models: Models,
    /// Bonds.
    pub bonds: Vec<Bond>,
    /// Whether `bonds` came from the file (true) or are empty/computed.
    pub bonds_from_file: bool,
    /// Entities.
    pub entities: Vec<Entity>,
    /// Unit cell and space group.
    pub cell: Option<UnitCell>,
    /// Biological assemblies.
    pub assemblies: Vec<Assembly>,
    /// Crystal symmetry operators in fractional coordinates, as the file lists them
    /// (`space_group_symop` / `symmetry_equiv`); empty when it lists none.
    pub crystal_operators: Vec<Operator>,
    /// Copies to draw (an assembly or crystal symmetry, see [`crate::symmetry`]); `None`
    /// draws the coordinates once.
    pub instancing: Option<crate::symmetry::Instancing>,
}

impl Structure {
    /// Number of atoms over all models.
    pub fn atom_count(&self) -> usize {
        self.atoms.position.len()
    }

    /// Number of residues over all models.
    pub fn residue_count(&self) -> usize {
        self.residues.name.len()
    }

    /// Number of chains over all models.
    pub fn chain_count(&self) -> usize {
        self.chains.label.len()
    }

    /// Number of models.
    pub fn model_count(&self) -> usize {
        self.models.number.len()
    }

    /// Axis-aligned bounds of all atom positions, or `None` for an empty structure.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        bounds_of(&self.atoms.position)
    }
}

/// Axis-aligned bounds of a point set, or `None` when empty.
pub fn bounds_of(points: &[[f32; 3]]) -> Option<([f32; 3], [f32; 3])> {
    let first = *points.first()?;
    let mut lo = first;
    let mut hi = first;
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    Some((lo, hi))
}

impl Structure {
    /// Atom index range of model `m` (empty when out of range).
    pub fn model_atoms(&self, m: usize) -> Range<u32> {
        let Some(chains) = self.models.chains.get(m) else {
            return 0..0;
        };
        if chains.is_empty() {
            return 0..0;
        }
        let first = self.chains.residues[chains.start as usize].start;
        let last = self.chains.residues[chains.end as usize - 1].end;
        if first >= last {
            return 0..0;
        }
        self.residues.atoms[first as usize].start..self.residues.atoms[last as usize - 1].end
    }

    /// Residue index range of model `m` (empty when out of range).
    pub fn model_residues(&self, m: usize) -> Range<u32> {
        match self.models.chains.get(m) {
            Some(c) if !c.is_empty() => {
                self.chains.residues[c.start as usize].start
                    ..self.chains.residues[c.end as usize - 1].end
            }
            _ => 0..0,
        }
    }

    /// Distinct author chain ids of model `m`, in order of first appearance.
    ///
    /// Chains are contiguous segments (a PDB chain's ligands after `TER` form their own segment),
    /// so this is the figure gemmi and the PDB call "chains".
    pub fn author_chain_names(&self, m: usize) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        if let Some(r) = self.models.chains.get(m) {
            for c in r.start..r.end {
                let name = self.chains.author[c as usize].as_str();
                if !out.contains(&name) {
                    out.push(name);
                }
            }
        }
        out
    }

    /// Atom index range of chain `c` (empty when out of range).
    pub fn chain_atoms(&self, c: usize) -> Range<u32> {
        match self.chains.residues.get(c) {
            Some(r) if !r.is_empty() => {
                self.residues.atoms[r.start as usize].start
                    ..self.residues.atoms[r.end as usize - 1].end
            }
            _ => 0..0,
        }
    }

    /// Chain index of atom `i`.
    pub fn atom_chain(&self, i: usize) -> u32 {
        self.residues.chain[self.atoms.residue[i] as usize]
    }

    /// Sorts bonds, puts the smaller index first and removes duplicates and self-bonds.
    pub fn normalize_bonds(&mut self) {
        for b in &mut self.bonds {
            if b.a > b.b {
                std::mem::swap(&mut b.a, &mut b.b);
            }
        }
        self.bonds.retain(|b| b.a != b.b);
        self.bonds.sort_by_key(|b| (b.a, b.b));
        self.bonds.dedup_by(|x, y| {
            if x.a == y.a && x.b == y.b {
                // Keep a known order over an unknown one.
                if y.order == BondOrder::Unknown {
                    y.order = x.order;
                }
                true
            } else {
                false
            }
        });
    }

    /// Marks the residues between each range's first and last residue (inclusive, same chain).
    pub fn apply_secondary(&mut self, ranges: &[SecondaryRange]) {
        let (by_label, by_author): (Vec<_>, Vec<_>) =
            ranges.iter().cloned().partition(|r| r.by_label);
        self.apply_secondary_group(&by_label);
        self.apply_secondary_group(&by_author);
    }

    /// [`Structure::apply_secondary`] for ranges that all name chains the same way.
    fn apply_secondary_group(&mut self, ranges: &[SecondaryRange]) {
        if ranges.is_empty() {
            return;
        }
        let mut index: std::collections::HashMap<(&str, i32, char), Vec<u32>> =
            std::collections::HashMap::new();
        let by_label = ranges[0].by_label;
        for r in 0..self.residue_count() {
            let c = self.residues.chain[r] as usize;
            let name = if by_label {
                self.chains.label[c].as_str()
            } else {
                self.chains.author[c].as_str()
            };
            index
                .entry((
                    name,
                    self.residues.seq_id[r],
                    self.residues.insertion_code[r],
                ))
                .or_default()
                .push(r as u32);
        }
        let mut marks: Vec<(u32, u32, SecondaryStructure)> = Vec::new();
        for range in ranges {
            let Some(begins) = index.get(&(range.chain.as_str(), range.begin.0, range.begin.1))
            else {
                continue;
            };
            let Some(ends) = index.get(&(range.chain.as_str(), range.end.0, range.end.1)) else {
                continue;
            };
            for &b in begins {
                let chain = self.residues.chain[b as usize];
                if let Some(&e) = ends
                    .iter()
                    .find(|&&e| e >= b && self.residues.chain[e as usize] == chain)
                {
                    marks.push((b, e, range.kind));
                }
            }
        }
        for (b, e, kind) in marks {
            for r in b..=e {
                self.residues.secondary[r as usize] = kind;
            }
        }
    }
}

/// A secondary-structure element as files record it: first and last residue of one chain.
#[derive(Debug, Clone, PartialEq)]
pub struct SecondaryRange {
    /// Chain name (label asym id when `by_label`, author chain id otherwise).
    pub chain: String,
    /// Whether `chain` is a label asym id rather than an author chain id.
    pub by_label: bool,
    /// First residue: author sequence number and insertion code.
    pub begin: (i32, char),
    /// Last residue: author sequence number and insertion code.
    pub end: (i32, char),
    /// Class assigned to the residues.
    pub kind: SecondaryStructure,
}

/// One atom handed to [`StructureBuilder::add_atom`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewAtom<'a> {
    /// Atom name.
    pub name: &'a str,
    /// Element.
    pub element: Element,
    /// Position in Å.
    pub position: [f32; 3],
    /// Alternate location (' ' when none).
    pub alt_loc: char,
    /// Occupancy.
    pub occupancy: f32,
    /// B-factor.
    pub b_factor: f32,
    /// Formal charge.
    pub formal_charge: i8,
    /// Serial number as in the file.
    pub serial: i64,
}

/// Builds a [`Structure`] in file order: models, chains, residues and atoms are appended and
/// their index ranges kept consistent, so readers need not track them.
#[derive(Debug, Default)]
pub struct StructureBuilder {
    s: Structure,
}

impl StructureBuilder {
    /// An empty builder.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty builder with room reserved for `atoms` atoms.
    pub fn with_capacity(atoms: usize) -> Self {
        let mut b = Self::default();
        let a = &mut b.s.atoms;
        a.position.reserve(atoms);
        a.element.reserve(atoms);
        a.name.reserve(atoms);
        a.alt_loc.reserve(atoms);
        a.occupancy.reserve(atoms);
        a.b_factor.reserve(atoms);
        a.formal_charge.reserve(atoms);
        a.serial.reserve(atoms);
        a.residue.reserve(atoms);
        b
    }

    /// The structure being built, for the parts outside the hierarchy (title, cell, bonds…).
    pub fn structure_mut(&mut self) -> &mut Structure {
        &mut self.s
    }

    /// The structure being built, read-only.
    pub fn structure(&self) -> &Structure {
        &self.s
    }

    /// Starts a new model.
    pub fn begin_model(&mut self, number: i32) {
        let c = self.s.chains.label.len() as u32;
        self.s.models.number.push(number);
        self.s.models.chains.push(c..c);
    }

    /// Starts a new chain in the current model (starting model 1 if there is none).
    pub fn begin_chain(&mut self, label: &str, author: &str, segment: &str, entity: Option<u32>) {
        if self.s.models.number.is_empty() {
            self.begin_model(1);
        }
        let r = self.s.residues.name.len() as u32;
        let ch = &mut self.s.chains;
        ch.label.push(label.to_string());
        ch.author.push(author.to_string());
        ch.segment.push(segment.to_string());
        ch.entity.push(entity);
        ch.residues.push(r..r);
        ch.model.push(self.s.models.number.len() as u32 - 1);
        let n = ch.label.len() as u32;
        if let Some(m) = self.s.models.chains.last_mut() {
            m.end = n;
        }
    }

    /// Starts a new residue in the current chain (starting an unnamed chain if there is none).
    pub fn begin_residue(&mut self, name: &str, seq_id: i32, insertion_code: char, hetero: bool) {
        if self.s.chains.label.is_empty()
            || self.s.models.chains.last().is_none_or(|m| m.is_empty())
        {
            self.begin_chain("", "", "", None);
        }
        let a = self.s.atoms.position.len() as u32;
        let res = &mut self.s.residues;
        res.name.push(name.to_string());
        res.seq_id.push(seq_id);
        res.insertion_code.push(insertion_code);
        res.hetero.push(hetero);
        res.secondary.push(SecondaryStructure::Coil);
        res.atoms.push(a..a);
        let chain = self.s.chains.label.len() as u32 - 1;
        res.chain.push(chain);
        let n = res.name.len() as u32;
        self.s.chains.residues[chain as usize].end = n;
    }

    /// Whether the current model has a chain to which residues can be appended.
    pub fn has_chain(&self) -> bool {
        self.s.models.chains.last().is_some_and(|m| !m.is_empty())
    }

    /// Appends an atom to the current residue (starting an `UNK` residue if there is none).
    pub fn add_atom(&mut self, atom: NewAtom<'_>) {
        if self.s.residues.name.is_empty()
            || self.s.chains.residues.last().is_none_or(|r| r.is_empty())
            || !self.has_chain()
        {
            self.begin_residue("UNK", 0, ' ', false);
        }
        let a = &mut self.s.atoms;
        a.position.push(atom.position);
        a.element.push(atom.element);
        a.name.push(atom.name.to_string());
        a.alt_loc.push(atom.alt_loc);
        a.occupancy.push(atom.occupancy);
        a.b_factor.push(atom.b_factor);
        a.formal_charge.push(atom.formal_charge);
        a.serial.push(atom.serial);
        let r = self.s.residues.name.len() as u32 - 1;
        a.residue.push(r);
        let n = a.position.len() as u32;
        self.s.residues.atoms[r as usize].end = n;
    }

    /// Number of atoms added so far.
    pub fn atom_count(&self) -> usize {
        self.s.atoms.position.len()
    }

    /// The finished structure.
    pub fn finish(self) -> Structure {
        self.s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atom(name: &str) -> NewAtom<'_> {
        NewAtom {
            name,
            element: Element(6),
            position: [0.0; 3],
            alt_loc: ' ',
            occupancy: 1.0,
            b_factor: 0.0,
            formal_charge: 0,
            serial: 0,
        }
    }

    #[test]
    fn builder_keeps_ranges() {
        let mut b = StructureBuilder::new();
        b.add_atom(atom("X")); // implicit model, chain and residue
        b.begin_chain("B", "B", "", None);
        b.begin_residue("ALA", 1, ' ', false);
        b.add_atom(atom("N"));
        b.add_atom(atom("CA"));
        b.begin_model(2);
        b.begin_residue("GLY", 2, 'A', false);
        b.add_atom(atom("N"));
        let s = b.finish();
        assert_eq!(
            (
                s.atom_count(),
                s.residue_count(),
                s.chain_count(),
                s.model_count()
            ),
            (4, 3, 3, 2)
        );
        assert_eq!(s.model_atoms(0), 0..3);
        assert_eq!(s.model_atoms(1), 3..4);
        assert_eq!(s.chain_atoms(1), 1..3);
        assert_eq!(s.model_residues(1), 2..3);
        assert_eq!(s.chains.model, vec![0, 0, 1]);
        assert_eq!(s.atom_chain(3), 2);
        assert_eq!(s.author_chain_names(0), vec!["", "B"]);
    }

    #[test]
    fn bonds_and_secondary() {
        let mut b = StructureBuilder::new();
        b.begin_chain("A", "P", "", None);
        for k in 1..=4 {
            b.begin_residue("ALA", k, ' ', false);
            b.add_atom(atom("CA"));
        }
        let mut s = b.finish();
        s.bonds = vec![
            Bond {
                a: 1,
                b: 0,
                order: BondOrder::Unknown,
            },
            Bond {
                a: 0,
                b: 1,
                order: BondOrder::Single,
            },
            Bond {
                a: 2,
                b: 2,
                order: BondOrder::Unknown,
            },
        ];
        s.normalize_bonds();
        assert_eq!(
            s.bonds,
            vec![Bond {
                a: 0,
                b: 1,
                order: BondOrder::Single
            }]
        );
        s.apply_secondary(&[
            SecondaryRange {
                chain: "P".into(),
                by_label: false,
                begin: (2, ' '),
                end: (3, ' '),
                kind: SecondaryStructure::Helix,
            },
            SecondaryRange {
                chain: "A".into(),
                by_label: true,
                begin: (4, ' '),
                end: (4, ' '),
                kind: SecondaryStructure::Strand,
            },
        ]);
        use SecondaryStructure::*;
        assert_eq!(s.residues.secondary, vec![Coil, Helix, Helix, Strand]);
    }
}
