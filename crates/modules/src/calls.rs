//! The call types of the module library.

use ferromol_core::{call::DATA_INTENTS, CallType, DataCall};
use ferromol_data::Structure;
use serde_json::json;

/// A molecular structure (models, chains, residues, atoms, bonds) per frame.
pub struct StructureCall;

impl CallType for StructureCall {
    const NAME: &'static str = "StructureCall";
    const DESCRIPTION: &'static str = "a molecular structure: atoms, residues, chains, models, bonds";
    const INTENTS: &'static [&'static str] = DATA_INTENTS;
}

impl DataCall for StructureCall {
    type Data = Structure;

    fn summarize(s: &Structure) -> serde_json::Value {
        let bounds = s.bounds().map(|(lo, hi)| json!({ "min": lo, "max": hi }));
        json!({
            "title": s.title,
            "atoms": s.atom_count(),
            "residues": s.residue_count(),
            "chains": s.chain_count(),
            "models": s.model_count(),
            "bonds": s.bonds.len(),
            "bounds": bounds,
        })
    }
}

/// The bounds of a structure as an extent's box.
pub(crate) fn aabb_of(s: &Structure) -> Option<ferromol_core::Aabb> {
    s.bounds().map(|(min, max)| ferromol_core::Aabb { min, max })
}
