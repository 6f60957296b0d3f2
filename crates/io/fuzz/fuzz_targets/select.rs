#![no_main]
//! Fuzzes `Selection::parse`, then evaluates what parses on a small real structure: any input
//! must give `Ok` or a `SelectError`, never a panic or a hang.

use ferromol_data::select::Selection;
use ferromol_data::Structure;
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use std::sync::OnceLock;

/// The first residues of HIV protease 1HVR and some ligand atoms, so most keywords match atoms.
const PDB: &[u8] = include_bytes!("../corpus/pdb/1hvr_head.pdb");

fn structure() -> &'static Structure {
    static S: OnceLock<Structure> = OnceLock::new();
    S.get_or_init(|| ferromol_io::pdb::read(PDB, Path::new("seed.pdb")).expect("seed PDB parses"))
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(sel) = Selection::parse(text) {
        let _ = sel.count(structure());
    }
});
