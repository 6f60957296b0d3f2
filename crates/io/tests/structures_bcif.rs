//! BinaryCIF reader tests: the binary files must give what their text twins give.

mod structures_common;

use std::path::Path;

use ferromol_data::Structure;
use ferromol_io::{cif, compress};
use structures_common::*;

fn load_bcif(name: &str) -> Structure {
    let p = testdata(name);
    let raw = compress::decompress(bytes(&p), &p).unwrap();
    let s = cif::read_bcif(&raw, &p).unwrap_or_else(|e| panic!("{e}"));
    check_hierarchy(&s);
    s
}

fn load_cif(name: &str) -> Structure {
    let p = testdata(name);
    cif::read_mmcif(&bytes(&p), &p).unwrap()
}

fn assert_twins(b: &Structure, t: &Structure) {
    assert_eq!(b.atom_count(), t.atom_count());
    assert_eq!(b.model_count(), t.model_count());
    for i in 0..b.atom_count() {
        for k in 0..3 {
            assert!(
                (b.atoms.position[i][k] - t.atoms.position[i][k]).abs() < 1e-3,
                "atom {i}"
            );
        }
        assert!((b.atoms.occupancy[i] - t.atoms.occupancy[i]).abs() < 1e-3);
        assert!((b.atoms.b_factor[i] - t.atoms.b_factor[i]).abs() < 1e-2);
    }
    assert_eq!(b.atoms.name, t.atoms.name);
    assert_eq!(b.atoms.element, t.atoms.element);
    assert_eq!(b.atoms.alt_loc, t.atoms.alt_loc);
    assert_eq!(b.atoms.serial, t.atoms.serial);
    assert_eq!(b.atoms.formal_charge, t.atoms.formal_charge);
    assert_eq!(b.residues.name, t.residues.name);
    assert_eq!(b.residues.seq_id, t.residues.seq_id);
    assert_eq!(b.residues.insertion_code, t.residues.insertion_code);
    assert_eq!(b.residues.hetero, t.residues.hetero);
    assert_eq!(b.residues.atoms, t.residues.atoms);
    assert_eq!(b.residues.secondary, t.residues.secondary);
    assert_eq!(b.chains, t.chains);
    assert_eq!(b.models, t.models);
    assert_eq!(b.bonds, t.bonds);
    assert_eq!(b.entities, t.entities);
    assert_eq!(b.title, t.title);
    assert_eq!(
        b.cell.as_ref().map(|c| &c.space_group),
        t.cell.as_ref().map(|c| &c.space_group)
    );
    assert_eq!(b.assemblies.len(), t.assemblies.len());
}

#[test]
fn twins() {
    let text = load_cif("1GBT.cif");
    assert_twins(&load_bcif("1gbt.bcif"), &text);
    assert_twins(&load_bcif("1gbt.bcif.gz"), &text);
    assert_twins(&load_bcif("3jqh.bcif.gz"), &load_cif("3JQH.cif"));
    let s = load_bcif("1gbt.bcif");
    assert_eq!(model1(&s), (1761, 344, 1));
    assert_eq!(insertions(&s), 4);
}

#[test]
fn categories() {
    let p = testdata("1gbt.bcif");
    let doc = cif::parse_bcif(&bytes(&p), &p).unwrap();
    assert_eq!(doc.blocks[0].name, "1GBT");
    assert_eq!(doc.blocks[0].categories.len(), 58);
    assert_eq!(doc.blocks[0].category("atom_site").unwrap().rows(), 1761);
}

#[test]
fn robustness() {
    for f in ["1gbt.bcif", "3jqh.bcif.gz"] {
        let p = testdata(f);
        let data = compress::decompress(bytes(&p), &p).unwrap();
        structures_common::robustness(&data, |d| cif::read_bcif(d, Path::new(f)).is_ok());
    }
    let _ = cif::read_bcif(b"", Path::new("x"));
    let _ = cif::read_bcif(&[0xdf, 0xff, 0xff, 0xff, 0xff], Path::new("x"));
}

#[test]
fn auto_detect() {
    let p = testdata("1gbt.bcif");
    assert_eq!(cif::read(&bytes(&p), &p).unwrap().atom_count(), 1761);
    let p = testdata("1GBT.cif");
    assert_eq!(cif::read(&bytes(&p), &p).unwrap().atom_count(), 1761);
}
