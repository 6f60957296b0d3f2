//! MOL2 reader against real files.

mod common;
use common::*;

use std::path::Path;

use ferromol_data::{BondOrder, Element};
use ferromol_io::mol2;

#[test]
fn single_molecule() {
    let r = mol2::read(&load("smallmol/Molecule.mol2"), Path::new("Molecule.mol2")).unwrap();
    assert_eq!(r.len(), 1);
    let m = &r[0];
    let s = &m.structure;
    assert_eq!(s.title, "FXA101_1");
    assert_eq!(s.atom_count(), 49);
    assert_eq!(s.bonds.len(), 51);
    assert_eq!(s.residue_count(), 1);
    assert_eq!(s.residues.name[0], "Q101");
    assert_eq!(s.residues.seq_id[0], 1);
    assert_eq!(m.mol_type, "SMALL");
    assert_eq!(m.charge_type, "USER_CHARGES");
    assert_eq!(m.atom_types[0], "N.am");
    assert_eq!(s.atoms.element[0], Element::N);
    assert_eq!(s.atoms.element[1], Element::S);
    assert_eq!(s.atoms.name[1], "S1");
    assert_eq!(s.atoms.position[0], [6.842, 9.99, 22.743]);
    assert!((m.partial_charges[0] + 0.896).abs() < 1e-6);
}

#[test]
fn many_molecules() {
    let r = mol2::read(
        &load_shared("smallmol/Molecules.mol2"),
        Path::new("Molecules.mol2"),
    )
    .unwrap();
    assert_eq!(r.len(), 200);
    assert!(r.iter().all(|m| m.structure.atom_count() == 49));
    assert_eq!(
        r.iter().map(|m| m.structure.bonds.len()).sum::<usize>(),
        10200
    );
    let orders: Vec<BondOrder> = r
        .iter()
        .flat_map(|m| m.structure.bonds.iter().map(|b| b.order))
        .collect();
    let count = |o| orders.iter().filter(|x| **x == o).count();
    // 7000 `1` + 600 `am` are single, 1400 double, 1200 aromatic.
    assert_eq!(count(BondOrder::Single), 7600);
    assert_eq!(count(BondOrder::Double), 1400);
    assert_eq!(count(BondOrder::Aromatic), 1200);
    assert_ne!(r[0].structure.atoms.position, r[1].structure.atoms.position);
}

#[test]
fn caffeine() {
    let r = mol2::read(&load("smallmol/caffeine.mol2"), Path::new("caffeine.mol2")).unwrap();
    assert_eq!(r.len(), 2);
    for m in &r {
        assert_eq!(m.structure.atom_count(), 24);
        assert_eq!(m.structure.bonds.len(), 25);
        assert_eq!(m.structure.residues.name[0], "<0>");
    }
    assert_eq!(r[0].structure.title, "ZINC00001084");
    assert_eq!(r[1].structure.title, "ZINC00001085");
    assert_eq!(
        r[0].structure
            .atoms
            .element
            .iter()
            .filter(|e| **e == Element::N)
            .count(),
        4
    );
    assert!(r[0]
        .structure
        .bonds
        .iter()
        .any(|b| b.order == BondOrder::Single));
}

#[test]
fn errors_name_line() {
    let t = b"@<TRIPOS>MOLECULE\nm\n2 1\nSMALL\nNO_CHARGES\n@<TRIPOS>ATOM\n1 C1 0 0 0 C.3\n2 C2 1 x 0 C.3\n";
    let e = mol2::read(t, Path::new("bad.mol2")).unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(8));
    let t = b"@<TRIPOS>MOLECULE\nm\n2 1\nSMALL\nNO_CHARGES\n@<TRIPOS>ATOM\n1 C1 0 0 0 C.3\n2 C2 1 0 0 C.3\n@<TRIPOS>BOND\n1 1 3 1\n";
    let e = mol2::read(t, Path::new("bond.mol2")).unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(10));
    assert!(mol2::read(b"", Path::new("empty.mol2")).is_err());
}

#[test]
fn robustness() {
    for f in ["smallmol/Molecule.mol2", "smallmol/caffeine.mol2"] {
        fuzz(&load(f), b"@", |b| mol2::read(b, Path::new(f)));
    }
}
