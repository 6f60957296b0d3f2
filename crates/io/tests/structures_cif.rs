//! mmCIF reader and writer tests on real files, checked against the MANIFEST figures.

mod structures_common;

use std::path::Path;

use ferromol_data::{SecondaryStructure, Structure};
use ferromol_io::{cif, pdb, Location};
use structures_common::*;

fn load(path: &Path) -> Structure {
    let s = cif::read_mmcif(&bytes(path), path).unwrap_or_else(|e| panic!("{e}"));
    check_hierarchy(&s);
    s
}

#[test]
fn manifest_figures() {
    // (file, atoms in model 1, residues, author chains, models, altloc atoms, insertion codes)
    let cases = [
        (testdata("5i55.cif"), 218, 36, 1, 1, 18, 0),
        (testdata("1GBT.cif"), 1761, 344, 1, 1, 0, 4),
        (testdata("3JQH.cif"), 238, 47, 1, 1, 58, 0),
        (shared("1AS5.cif"), 357, 25, 1, 14, 0, 0),
        (testdata("4ZHL.cif"), 2080, 307, 2, 1, 0, 19),
        (testdata("1YJP.cif"), 66, 14, 1, 1, 0, 0),
    ];
    for (p, atoms, residues, chains, models, alt, ins) in cases {
        let s = load(&p);
        let f = p.display();
        assert_eq!(model1(&s), (atoms, residues, chains), "{f}");
        assert_eq!(s.model_count(), models, "{f}");
        assert_eq!(altlocs(&s), alt, "{f}");
        assert_eq!(insertions(&s), ins, "{f}");
        assert!(s.atoms.element.iter().all(|e| e.0 != 0), "{f}");
        assert!(!s.entities.is_empty() && !s.assemblies.is_empty(), "{f}");
        for m in 0..models {
            assert_eq!(s.model_atoms(m).len(), atoms, "{f} model {m}");
        }
    }
}

#[test]
fn details_5i55() {
    let s = load(&testdata("5i55.cif"));
    assert!(s
        .title
        .starts_with("Crystal Structure of the Virulent PSM-alpha3"));
    let c = s.cell.as_ref().unwrap();
    assert_eq!(c.space_group, "P 1 21 1");
    assert!((c.lengths[0] - 29.46).abs() < 1e-4 && (c.angles[1] - 111.98).abs() < 1e-3);
    assert!(s.residues.secondary.contains(&SecondaryStructure::Helix));
    // The assembly repeats its chains under 20 operators (oper_expression a range).
    let a = &s.assemblies[0];
    assert_eq!(a.generators[0].operators.len(), 20);
    assert_eq!(a.generators[0].chains.len(), 4);
    // Chains carry entity indices; HETATM groups give hetero residues.
    assert!(s.chains.entity.iter().all(|e| e.is_some()));
    assert!(s.residues.hetero.iter().any(|&h| h));
    assert!(s.bonds_from_file);
}

#[test]
fn large_6zu5() {
    let p = shared("mmcif_6zu5.cif");
    let data = bytes(&p);
    let t = std::time::Instant::now();
    let s = cif::read_mmcif(&data, &p).unwrap();
    println!("6zu5: {} atoms in {:?}", s.atom_count(), t.elapsed());
    check_hierarchy(&s);
    assert_eq!(model1(&s), (165175, 14406, 74));
    assert_eq!(s.model_count(), 1);
    let het = s.residues.hetero.iter().filter(|&&h| h).count();
    assert_eq!(het, 188);
}

#[test]
fn synthetic_block() {
    let text = "data_t
loop_
_atom_site.group_PDB
_atom_site.id
_atom_site.type_symbol
_atom_site.label_atom_id
_atom_site.label_alt_id
_atom_site.label_comp_id
_atom_site.label_asym_id
_atom_site.label_seq_id
_atom_site.pdbx_PDB_ins_code
_atom_site.Cartn_x
_atom_site.Cartn_y
_atom_site.Cartn_z
_atom_site.pdbx_formal_charge
_atom_site.auth_seq_id
_atom_site.auth_asym_id
_atom_site.pdbx_PDB_model_num
ATOM 1 N N . ALA A 1 ? 1.0 2.0 3.0 ? 1 X 1
ATOM 2 C CA A ALA A 1 ? 1.5(2) 2.0 3.0 ? 1 X 1
HETATM 3 ZN ZN . ZN B . ? 5 5 5 2 101 X 1
_cell.length_a 10
_cell.length_b 20
_cell.length_c 30
_symmetry.space_group_name_H-M 'P 1'
loop_
_pdbx_struct_oper_list.id
_pdbx_struct_oper_list.matrix[1][1]
_pdbx_struct_oper_list.matrix[2][2]
_pdbx_struct_oper_list.matrix[3][3]
_pdbx_struct_oper_list.vector[1]
1 1 1 1 0
2 1 1 1 10
3 -1 -1 1 0
_pdbx_struct_assembly_gen.assembly_id 1
_pdbx_struct_assembly_gen.oper_expression '(1-2)(3)'
_pdbx_struct_assembly_gen.asym_id_list A,B
";
    let s = cif::read_mmcif(text.as_bytes(), Path::new("t.cif")).unwrap();
    check_hierarchy(&s);
    assert_eq!(
        (s.atom_count(), s.residue_count(), s.chain_count()),
        (3, 2, 2)
    );
    assert_eq!(s.atoms.position[1][0], 1.5);
    assert_eq!(s.atoms.alt_loc[1], 'A');
    assert_eq!(s.atoms.formal_charge[2], 2);
    assert_eq!(s.chains.author, vec!["X", "X"]);
    assert_eq!(s.cell.as_ref().unwrap().lengths, [10.0, 20.0, 30.0]);
    let g = &s.assemblies[0].generators[0];
    assert_eq!(g.operators.len(), 2);
    assert_eq!(g.operators[1].0, "2x3");
    // 2·3: x → -x, then translated by 10.
    assert_eq!(g.operators[1].1[0], [-1.0, 0.0, 0.0, 10.0]);
}

#[test]
fn errors_with_line_numbers() {
    let p = Path::new("bad.cif");
    let e = cif::read_mmcif(b"data_x\n#\n_a.b 'open\n", p).unwrap_err();
    assert_eq!(e.location, Location::Line(3));
    assert!(e.to_string().starts_with("bad.cif:3"), "{e}");
    let e = cif::read_mmcif(b"data_x\n_a.b 1\n_a.c\n;text\nnever closed\n", p).unwrap_err();
    assert_eq!(e.location, Location::Line(4));
    let e = cif::read_mmcif(
        b"data_x\nloop_\n_atom_site.id\n_atom_site.Cartn_x\n_atom_site.Cartn_y\n_atom_site.Cartn_z\n1 1 2 3\n2 x 2 3\n",
        p,
    )
    .unwrap_err();
    assert_eq!(e.location, Location::Line(8));
    assert!(cif::read_mmcif(b"data_x\n_entry.id 1\n", p).is_err());
}

fn assert_same(a: &Structure, b: &Structure) {
    assert_eq!(a.atom_count(), b.atom_count());
    assert_eq!(a.model_count(), b.model_count());
    for i in 0..a.atom_count() {
        for k in 0..3 {
            assert!((a.atoms.position[i][k] - b.atoms.position[i][k]).abs() < 1.5e-3);
        }
    }
    assert_eq!(a.atoms.name, b.atoms.name);
    assert_eq!(a.atoms.element, b.atoms.element);
    assert_eq!(a.atoms.alt_loc, b.atoms.alt_loc);
    assert_eq!(a.atoms.formal_charge, b.atoms.formal_charge);
    assert_eq!(a.residues.name, b.residues.name);
    assert_eq!(a.residues.seq_id, b.residues.seq_id);
    assert_eq!(a.residues.insertion_code, b.residues.insertion_code);
    assert_eq!(a.residues.hetero, b.residues.hetero);
    assert_eq!(a.residues.atoms, b.residues.atoms);
    assert_eq!(a.chains.author, b.chains.author);
    assert_eq!(a.chains.residues, b.chains.residues);
    assert_eq!(a.models, b.models);
}

#[test]
fn round_trip() {
    let files = ["5i55.cif", "1GBT.cif", "3JQH.cif", "4ZHL.cif", "1YJP.cif"].map(testdata);
    for p in files.iter().cloned().chain([shared("1AS5.cif")]) {
        let a = load(&p);
        let text = cif::write_mmcif(&a);
        let b = cif::read_mmcif(text.as_bytes(), Path::new("rt.cif"))
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        check_hierarchy(&b);
        assert_same(&a, &b);
        assert_eq!(a.chains.label, b.chains.label);
        assert_eq!(
            a.residues.secondary,
            b.residues.secondary,
            "{}",
            p.display()
        );
        assert_eq!(a.cell, b.cell);
        assert_eq!(a.title, b.title);
        assert_eq!(a.entities, b.entities);
        assert_eq!(a.assemblies.len(), b.assemblies.len());
        for (x, y) in a.assemblies.iter().zip(&b.assemblies) {
            assert_eq!(x.generators.len(), y.generators.len());
            for (g, h) in x.generators.iter().zip(&y.generators) {
                assert_eq!(g.chains, h.chains);
                assert_eq!(g.operators.len(), h.operators.len());
            }
        }
        let m0 = a.model_atoms(0);
        let first: Vec<_> = a.bonds.iter().filter(|x| m0.contains(&x.b)).collect();
        let again: Vec<_> = b.bonds.iter().filter(|x| m0.contains(&x.b)).collect();
        assert_eq!(first, again, "{}", p.display());
    }
    // A PDB file through mmCIF keeps atoms, residues and chains.
    let p = testdata("4E43.pdb");
    let a = pdb::read(&bytes(&p), &p).unwrap();
    let b = cif::read_mmcif(cif::write_mmcif(&a).as_bytes(), Path::new("rt.cif")).unwrap();
    assert_same(&a, &b);
}

#[test]
fn robustness() {
    for f in ["1YJP.cif", "5i55.cif"] {
        let data = bytes(&testdata(f));
        structures_common::robustness(&data, |d| cif::read_mmcif(d, Path::new(f)).is_ok());
    }
    for t in [
        "",
        "data_",
        "loop_",
        "_a.b",
        "loop_\n_a.b\n",
        ";",
        "'",
        "data_x\n_atom_site.id 1\n",
    ] {
        let _ = cif::read_mmcif(t.as_bytes(), Path::new("x"));
    }
}
