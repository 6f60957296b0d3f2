//! Every PDB file of the DSSP reference set (gzipped, some deliberately awkward) reads through
//! transparent decompression, and survives a write/read round trip.

mod structures_common;

use std::path::Path;

use ferromol_io::{compress, pdb};

#[test]
fn dssp_set_reads() {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/dssp"
    ));
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut n = 0;
    for e in entries {
        let p = e.unwrap().path();
        if !p.to_string_lossy().ends_with(".pdb.gz") {
            continue;
        }
        let raw = compress::decompress(std::fs::read(&p).unwrap(), &p).unwrap();
        let s = pdb::read(&raw, &p).unwrap_or_else(|e| panic!("{e}"));
        structures_common::check_hierarchy(&s);
        assert!(s.atom_count() > 0, "{}", p.display());
        let again = pdb::read(pdb::write(&s).as_bytes(), Path::new("rt.pdb")).unwrap();
        assert_eq!(again.atoms.name, s.atoms.name);
        assert_eq!(again.residues.atoms, s.residues.atoms);
        assert_eq!(again.chains.residues, s.chains.residues);
        println!(
            "{}: {} atoms {} residues {} models",
            p.display(),
            s.atom_count(),
            s.residue_count(),
            s.model_count()
        );
        n += 1;
    }
    assert!(n > 0);
}
