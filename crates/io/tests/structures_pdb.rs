//! PDB reader and writer tests on real files, checked against the MANIFEST figures.

mod structures_common;

use std::path::Path;

use ferromol_data::{Element, SecondaryStructure, Structure};
use ferromol_io::pdb;
use structures_common::*;

fn load(path: &Path) -> Structure {
    let s = pdb::read(&bytes(path), path).unwrap_or_else(|e| panic!("{e}"));
    check_hierarchy(&s);
    s
}

fn parse(text: &str) -> Structure {
    let s = pdb::read(text.as_bytes(), Path::new("<test>.pdb")).unwrap_or_else(|e| panic!("{e}"));
    check_hierarchy(&s);
    s
}

#[test]
fn manifest_figures() {
    // (file, atoms in model 1, residues, author chains, altloc atoms, insertion codes)
    let cases = [
        ("1hvr.pdb", 1890, 199, 2, 0, 0),
        ("4E43.pdb", 1877, 408, 3, 68, 0),
        ("pdb1ejg.pdb", 831, 48, 1, 363, 0),
        ("1orc.pdb", 559, 121, 1, 12, 5),
        ("pdb3mht.pdb", 3211, 423, 3, 0, 0),
        ("adk_open.pdb", 3341, 214, 1, 0, 0),
    ];
    for (f, atoms, residues, chains, alt, ins) in cases {
        let s = load(&testdata(f));
        assert_eq!(model1(&s), (atoms, residues, chains), "{f}");
        assert_eq!(altlocs(&s), alt, "{f}");
        assert_eq!(insertions(&s), ins, "{f}");
        assert_eq!(s.model_count(), 1, "{f}");
        assert!(
            s.atoms.element.iter().all(|e| e.0 != 0),
            "{f}: unknown elements"
        );
    }
}

#[test]
fn header_cell_secondary_bonds_1hvr() {
    let s = load(&testdata("1hvr.pdb"));
    assert!(
        s.title.starts_with("RATIONAL DESIGN OF POTENT"),
        "{}",
        s.title
    );
    assert!(s.title.ends_with("HIV PROTEASE INHIBITORS"));
    let cell = s.cell.as_ref().expect("CRYST1");
    assert!(cell.lengths[0] > 1.0 && !cell.space_group.is_empty());
    assert!(s.bonds_from_file && !s.bonds.is_empty());
    let helix = |chain: &str, seq: i32| {
        (0..s.residue_count()).find(|&r| {
            s.residues.seq_id[r] == seq && s.chains.author[s.residues.chain[r] as usize] == chain
        })
    };
    let r = helix("A", 90).unwrap();
    assert_eq!(s.residues.secondary[r], SecondaryStructure::Helix);
    let r = helix("A", 45).unwrap();
    assert_eq!(s.residues.secondary[r], SecondaryStructure::Strand);
    let r = helix("A", 6).unwrap();
    assert_eq!(s.residues.secondary[r], SecondaryStructure::Coil);
    // HETATM ligands are hetero residues.
    assert!((0..s.residue_count()).any(|r| s.residues.hetero[r]));
}

#[test]
fn adk_no_chain_no_element() {
    let s = load(&testdata("adk_open.pdb"));
    assert_eq!(s.author_chain_names(0), vec![""]);
    assert_eq!(s.atoms.element[0], Element::N);
    let ca = s.atoms.name.iter().position(|n| n == "CA").unwrap();
    assert_eq!(s.atoms.element[ca], Element::C); // CA of MET is carbon
    assert_eq!(s.atoms.element[1], Element::H); // HT1
    assert!(s.atoms.element.contains(&Element::H));
    assert_eq!(s.chains.segment[0], "4AKE");
}

#[test]
fn nmr_models() {
    let p = shared("nmr_neopetrosiamide.pdb");
    let s = load(&p);
    assert_eq!(s.model_count(), 24);
    assert_eq!(model1(&s), (392, 28, 1));
    for m in 0..24 {
        assert_eq!(s.model_atoms(m).len(), 392);
    }
    assert_eq!(s.models.number[23], 24);
}

#[test]
fn rho_large() {
    let p = shared("rho.pdb");
    let data = bytes(&p);
    let t = std::time::Instant::now();
    let s = pdb::read(&data, &p).unwrap();
    println!("rho.pdb: {} atoms in {:?}", s.atom_count(), t.elapsed());
    check_hierarchy(&s);
    assert_eq!(s.atom_count(), 51983);
    assert_eq!(s.author_chain_names(0).len(), 1);
    // Residue numbers wrap past 9999: each wrap starts new residues, as MDAnalysis reads it
    // (gemmi instead merges equal numbers of a chain, which gives the MANIFEST's 10645).
    assert_eq!(s.residue_count(), 13295);
    assert!(s.cell.is_some());
}

#[test]
fn synthetic_records() {
    #[allow(clippy::too_many_arguments)]
    fn atom(
        rec: &str,
        serial: &str,
        name: &str,
        alt: char,
        res: &str,
        chain: char,
        seq: &str,
        x: f32,
        tail: &str,
    ) -> String {
        format!("{rec:<6}{serial:>5} {name:<4}{alt}{res:>3} {chain}{seq:>4}    {x:8.3}{:8.3}{:8.3}{tail}\n", 2.0, 3.0)
    }
    let mut text =
        String::from("HEADER    TEST                                    01-JAN-00   1ABC\n");
    text += &atom(
        "ATOM",
        "A0000",
        " N",
        ' ',
        "ALA",
        'A',
        "A000",
        1.0,
        "  1.00 10.00           N",
    );
    text += &atom("ATOM", "A0001", " CA", ' ', "ALA", 'A', "A000", 2.0, "");
    text += &atom(
        "ATOM",
        "*****",
        " C",
        ' ',
        "ALA",
        'A',
        "A000",
        3.0,
        "  1.00 10.00",
    );
    text += &atom(
        "ATOM",
        "A0003",
        " CA",
        'A',
        "GLY",
        'A',
        "9999",
        4.0,
        "  0.50 10.00",
    );
    text += &atom(
        "ATOM",
        "A0004",
        " CA",
        'B',
        "GLY",
        'A',
        "9999",
        4.1,
        "  0.50 10.00",
    );
    text += &atom(
        "ATOM",
        "A0005",
        " CA",
        ' ',
        "GLY",
        'A',
        "0",
        5.0,
        "  1.00 10.00",
    );
    text += "TER\n";
    text += &atom(
        "HETATM",
        "A0006",
        "CA",
        ' ',
        "CA",
        'A',
        "1",
        9.0,
        "  1.00 10.00            2+",
    );
    text += &atom(
        "HETATM",
        "A0007",
        "ZN",
        ' ',
        "ZN",
        'B',
        "1",
        9.0,
        "  1.00 10.00",
    );
    text += &atom(
        "HETATM",
        "A0008",
        "FE",
        ' ',
        "HEM",
        'B',
        "2",
        9.0,
        "  1.00 10.00",
    );
    text += &atom("HETATM", "A0009", " O", ' ', "HOH", ' ', "3", 1.0, "");
    text += "CONECTA0000A0001A0001\nCONECTA0001A0000\nEND\n";
    let s = parse(&text);
    assert_eq!(s.title, "1ABC");
    assert_eq!(s.atom_count(), 10);
    assert_eq!(s.atoms.serial[0], 100000);
    assert_eq!(s.atoms.serial[2], 100002);
    assert_eq!(s.residues.seq_id[0], 10000);
    // ALA 10000, GLY 9999 (altlocs A and B), GLY 0, then CA, ZN, HEM, HOH.
    assert_eq!(s.residue_count(), 7);
    assert_eq!(s.atoms.alt_loc[3], 'A');
    assert_eq!(s.atoms.alt_loc[4], 'B');
    // Chains: A (polymer), A after TER, B, blank.
    assert_eq!(s.chain_count(), 4);
    assert_eq!(s.author_chain_names(0), vec!["A", "B", ""]);
    let el: Vec<Element> = s.atoms.element.clone();
    assert_eq!(el[1], Element::C);
    assert_eq!(el[6], Element::from_symbol("Ca").unwrap());
    assert_eq!(el[7], Element::from_symbol("Zn").unwrap());
    assert_eq!(el[8], Element::from_symbol("Fe").unwrap());
    assert_eq!(el[9], Element::O);
    assert_eq!(s.atoms.formal_charge[6], 2);
    assert!(s.residues.hetero[3] && !s.residues.hetero[0]);
    assert_eq!(s.bonds.len(), 1);
    assert!(s.bonds_from_file);
    assert_eq!(s.atoms.occupancy[1], 1.0);
}

#[test]
fn errors_name_the_line() {
    let e = pdb::read(
        b"REMARK\nATOM      1  N   ALA A   1      1.000   x.000   3.000\n",
        Path::new("bad.pdb"),
    )
    .unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(2));
    assert!(e.to_string().contains("bad.pdb:2"), "{e}");
    assert!(pdb::read(b"ATOM      1  N   ALA A   1      1.000", Path::new("x")).is_err());
}

fn assert_same(a: &Structure, b: &Structure) {
    assert_eq!(a.atom_count(), b.atom_count());
    assert_eq!(a.residue_count(), b.residue_count());
    assert_eq!(a.chain_count(), b.chain_count());
    assert_eq!(a.model_count(), b.model_count());
    for i in 0..a.atom_count() {
        for k in 0..3 {
            let d = (a.atoms.position[i][k] - b.atoms.position[i][k]).abs();
            assert!(d < 1.5e-3, "atom {i}: {d}");
        }
    }
    assert_eq!(a.atoms.name, b.atoms.name);
    assert_eq!(a.atoms.element, b.atoms.element);
    assert_eq!(a.atoms.alt_loc, b.atoms.alt_loc);
    assert_eq!(a.residues.name, b.residues.name);
    assert_eq!(a.residues.seq_id, b.residues.seq_id);
    assert_eq!(a.residues.insertion_code, b.residues.insertion_code);
    assert_eq!(a.residues.atoms, b.residues.atoms);
    assert_eq!(a.chains.author, b.chains.author);
    assert_eq!(a.chains.residues, b.chains.residues);
    assert_eq!(a.models.chains, b.models.chains);
}

#[test]
fn round_trip() {
    for f in [
        "1hvr.pdb",
        "4E43.pdb",
        "pdb1ejg.pdb",
        "1orc.pdb",
        "pdb3mht.pdb",
        "adk_open.pdb",
    ] {
        let a = load(&testdata(f));
        let text = pdb::write(&a);
        let b = parse(&text);
        assert_same(&a, &b);
        assert_eq!(a.bonds, b.bonds, "{f}");
        assert_eq!(a.residues.secondary, b.residues.secondary, "{f}");
        assert_eq!(a.cell, b.cell, "{f}");
        assert_eq!(a.residues.hetero, b.residues.hetero, "{f}");
    }
    let a = load(&shared("nmr_neopetrosiamide.pdb"));
    assert_same(&a, &parse(&pdb::write(&a)));
}

#[test]
fn robustness() {
    for f in ["1hvr.pdb", "1orc.pdb"] {
        let data = bytes(&testdata(f));
        structures_common::robustness(&data, |d| pdb::read(d, Path::new(f)).is_ok());
    }
    let _ = pdb::read(b"", Path::new("empty"));
    let _ = pdb::read(b"ATOM", Path::new("x"));
    let _ = pdb::read(&[0xff; 100], Path::new("x"));
}

#[test]
fn hybrid36_round_trip() {
    use ferromol_data::{NewAtom, StructureBuilder};
    let mut b = StructureBuilder::new();
    b.begin_chain("A", "A", "", None);
    for i in 0..100_050i64 {
        if i % 3 == 0 {
            b.begin_residue("HOH", (i / 3) as i32, ' ', true);
        }
        b.add_atom(NewAtom {
            name: if i % 3 == 0 { "OW" } else { "HW" },
            element: if i % 3 == 0 { Element::O } else { Element::H },
            position: [(i % 100) as f32, (i / 100 % 100) as f32, 0.5],
            alt_loc: ' ',
            occupancy: 1.0,
            b_factor: 0.0,
            formal_charge: 0,
            serial: i + 1,
        });
    }
    let a = b.finish();
    let text = pdb::write(&a);
    assert!(text.contains("HETATMA0000"), "hybrid-36 serial expected");
    let r = parse(&text);
    assert_same(&a, &r);
    assert_eq!(r.atoms.serial[100_049], 100_050);
    assert_eq!(r.residues.seq_id.last(), Some(&33_349));
}

#[test]
fn element_guesses() {
    use ferromol_io::pdb::guess_element;
    let el = |s: &str| Element::from_symbol(s).unwrap();
    assert_eq!(guess_element(b" CA ", "ALA", false), Element::C);
    assert_eq!(guess_element(b"CA  ", "CA", true), el("Ca"));
    assert_eq!(guess_element(b"CA  ", "CA", false), Element::C);
    assert_eq!(guess_element(b"SOD ", "SOD", false), el("Na"));
    assert_eq!(guess_element(b"CLA ", "CLA", false), el("Cl"));
    assert_eq!(guess_element(b"HG21", "THR", false), Element::H);
    assert_eq!(guess_element(b"1HB ", "ALA", false), Element::H);
    assert_eq!(guess_element(b"CL1 ", "LIG", true), el("Cl"));
    assert_eq!(guess_element(b" OW ", "SOL", true), Element::O);
    assert_eq!(guess_element(b"    ", "X", true), Element::UNKNOWN);
}
