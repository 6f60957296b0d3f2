//! SDF / MOL (V2000, V3000) reader against real and hand-made files.

mod common;
use common::*;

use std::path::Path;

use ferromol_data::{BondOrder, Element};
use ferromol_io::sdf;

#[test]
fn molecule_sdf() {
    let r = sdf::read(&load("smallmol/molecule.sdf"), Path::new("molecule.sdf")).unwrap();
    assert_eq!(r.len(), 1);
    let s = &r[0].structure;
    assert_eq!(s.atom_count(), 49);
    assert_eq!(s.bonds.len(), 49);
    assert!(s.bonds_from_file);
    assert_eq!(s.residue_count(), 1);
    assert_eq!(s.model_count(), 1);
    assert_eq!(s.atoms.element[0], Element::C);
    assert_eq!(s.atoms.element[6], Element::O);
    assert_eq!(s.atoms.position[0], [4.1617, -6.6571, -4.2692]);
    // Atom 8 (N) has atom-block charge code 3 = +1 and there is no M  CHG line.
    assert_eq!(s.atoms.formal_charge[7], 1);
    assert_eq!(s.bonds[5].order, BondOrder::Double);
    assert!(r[0].program.contains("Mrv1906"));
}

#[test]
fn cdk2_multi_record() {
    let r = sdf::read(&load("smallmol/cdk2.sdf"), Path::new("cdk2.sdf")).unwrap();
    assert_eq!(r.len(), 47);
    let counts: Vec<usize> = r.iter().map(|m| m.structure.atom_count()).collect();
    assert_eq!(*counts.iter().min().unwrap(), 29);
    assert_eq!(*counts.iter().max().unwrap(), 62);
    assert_eq!(counts.iter().sum::<usize>(), 1968);
    assert_eq!(
        r.iter().map(|m| m.structure.bonds.len()).sum::<usize>(),
        2089
    );
    assert_eq!(r[0].structure.title, "ZINC03814457");
    assert_eq!(r[0].property("id"), Some("ZINC03814457"));
    assert_eq!(r[0].property("Cluster"), Some("1"));
    assert_eq!(r[1].property("Cluster"), Some("2"));
    // M  CHG lines: at least one record carries a +1 and a −1.
    let charged = r
        .iter()
        .find(|m| m.structure.atoms.formal_charge.contains(&-1))
        .expect("a record with a negative charge");
    assert!(charged.structure.atoms.formal_charge.contains(&1));
}

#[test]
fn handmade_v2000_charges_aromatic_items() {
    let r = sdf::read(
        &load("smallmol/acetate_v2000.sdf"),
        Path::new("acetate_v2000.sdf"),
    )
    .unwrap();
    assert_eq!(r.len(), 2);
    let a = &r[0].structure;
    assert_eq!(a.atoms.formal_charge, vec![0, 0, 0, -1, 0, 0, 0]);
    assert_eq!(r[0].property("note"), Some("line one\nline two"));
    assert_eq!(r[0].property("formula"), Some("C2H3O2-"));
    let b = &r[1].structure;
    assert_eq!(b.title, "benzene ring");
    assert!(b.bonds.iter().all(|x| x.order == BondOrder::Aromatic));
    assert_eq!(b.bonds[5].a, 0);
    assert_eq!(b.bonds[5].b, 5);
    assert_eq!(b.atoms.element[5], Element::N);
    assert_eq!(b.atoms.formal_charge[5], 1);
}

#[test]
fn v3000_matches_v2000() {
    let v2 = sdf::read(&load("smallmol/acetate_v2000.sdf"), Path::new("a2.sdf")).unwrap();
    let v3 = sdf::read(&load("smallmol/acetate_v3000.sdf"), Path::new("a3.sdf")).unwrap();
    assert_eq!(v3.len(), 1);
    assert!(v3[0].v3000 && !v2[0].v3000);
    let (a, b) = (&v2[0].structure, &v3[0].structure);
    assert_eq!(a.atoms.element, b.atoms.element);
    assert_eq!(a.atoms.formal_charge, b.atoms.formal_charge);
    assert_eq!(a.bonds, b.bonds);
    for (p, q) in a.atoms.position.iter().zip(&b.atoms.position) {
        assert_eq!(p, q);
    }
    assert_eq!(v3[0].property("formula"), Some("C2H3O2-"));
}

#[test]
fn writer_round_trip_v2000_and_v3000() {
    let r = sdf::read(&load("smallmol/cdk2.sdf"), Path::new("cdk2.sdf")).unwrap();
    let back = sdf::read(sdf::write(&r).as_bytes(), Path::new("rt.sdf")).unwrap();
    assert_eq!(back.len(), r.len());
    for (a, b) in r.iter().zip(&back) {
        assert_eq!(a.structure, b.structure);
        assert_eq!(a.properties, b.properties);
    }
    let mut v3 = sdf::read(&load("smallmol/acetate_v2000.sdf"), Path::new("a.sdf")).unwrap();
    v3.iter_mut().for_each(|m| m.v3000 = true);
    let back = sdf::read(sdf::write(&v3).as_bytes(), Path::new("rt3.sdf")).unwrap();
    assert!(back.iter().all(|m| m.v3000));
    for (a, b) in v3.iter().zip(&back) {
        assert_eq!(a.structure, b.structure);
    }
}

#[test]
fn crlf_line_endings() {
    let text = String::from_utf8(load("smallmol/acetate_v2000.sdf"))
        .unwrap()
        .replace('\n', "\r\n");
    let r = sdf::read(text.as_bytes(), Path::new("crlf.sdf")).unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r[0].structure.atoms.formal_charge[3], -1);
    assert_eq!(r[0].property("note"), Some("line one\nline two"));
}

#[test]
fn errors_name_line() {
    let t = b"t\np\nc\n  2  1  0  0  0  0  0  0  0  0999 V2000\n    0.0000    0.0000    0.0000 C   0  0\n    1.0000    0.0000    0.0000 C   0  0\n  1  3  1  0\nM  END\n";
    let e = sdf::read(t, Path::new("bad.sdf")).unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(7));
    let t = b"t\np\nc\n999999999  0  0  0  0  0  0  0  0  0999 V2000\n";
    assert!(sdf::read(t, Path::new("huge.sdf")).is_err());
    assert!(sdf::read(b"", Path::new("empty.sdf")).is_err());
}

#[test]
fn robustness() {
    for f in [
        "smallmol/molecule.sdf",
        "smallmol/acetate_v2000.sdf",
        "smallmol/acetate_v3000.sdf",
    ] {
        fuzz(&load(f), b"$", |b| sdf::read(b, Path::new(f)));
    }
    let big = load("smallmol/cdk2.sdf");
    fuzz(&big[..20000], b"$", |b| sdf::read(b, Path::new("cdk2.sdf")));
}
