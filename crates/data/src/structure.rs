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
