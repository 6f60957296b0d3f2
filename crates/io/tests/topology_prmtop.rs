//! AMBER prmtop reader against real files.

mod common;
use common::*;

use std::path::Path;

use ferromol_data::Element;
use ferromol_io::prmtop;

#[test]
fn bala() {
    let t = prmtop::read(
        &load_shared("md/amber/bala.prmtop"),
        Path::new("bala.prmtop"),
    )
    .unwrap();
    let s = &t.structure;
    assert_eq!(s.atom_count(), 2661);
    assert_eq!(s.residue_count(), 874);
    assert_eq!(s.bonds.len(), 2659);
    assert_eq!(s.residues.name[0], "VAL");
    assert_eq!(s.residues.name[3], "Na+");
    assert_eq!(s.residues.seq_id[873], 874);
    assert!((t.charges[0] - 1.051_426_7 / 18.2223).abs() < 1e-6);
    let total: f32 = t.charges.iter().sum();
    assert!(total.abs() < 1e-3, "net charge {total}");
    assert_eq!(s.atoms.element[0], Element::N);
    let na = s.residues.atoms[3].start as usize;
    assert_eq!(s.atoms.element[na], Element(11));
    let c = s.cell.as_ref().unwrap();
    assert!((c.lengths[0] - 31.98).abs() < 0.01 && (c.lengths[2] - 36.20).abs() < 0.01);
    assert_eq!(c.angles, [90.0; 3]);
    assert!(!t.atom_types[0].is_empty());
    // Residue ranges tile the atoms.
    assert_eq!(s.residues.atoms.last().unwrap().end as usize, 2661);
}

#[test]
fn ace_tip3p() {
    let t = prmtop::read(
        &load_shared("md/amber/ace_tip3p.parm7"),
        Path::new("ace_tip3p.parm7"),
    )
    .unwrap();
    let s = &t.structure;
    assert_eq!(s.atom_count(), 1398);
    assert_eq!(s.residue_count(), 465);
    assert_eq!(s.bonds.len(), 1397);
    // ATOMIC_NUMBER section is used directly.
    assert_eq!(s.atoms.element[0], Element::H);
    assert_eq!(s.atoms.element[1], Element::C);
    let waters = s.residues.name.iter().filter(|n| *n == "WAT").count();
    assert!(waters > 400);
}

#[test]
fn errors_and_robustness() {
    assert!(prmtop::read(b"", Path::new("e.prmtop")).is_err());
    assert!(prmtop::read(
        b"%FLAG POINTERS\n%FORMAT(10I8)\n  999999999\n",
        Path::new("p.prmtop")
    )
    .is_err());
    let b = load_shared("md/amber/ace_tip3p.parm7");
    let step = b.len() / 150;
    for cut in (0..b.len()).step_by(step) {
        let _ = prmtop::read(&b[..cut], Path::new("cut.prmtop"));
    }
    let mut x = b.clone();
    for i in (0..x.len()).step_by(step * 2) {
        let old = x[i];
        for v in [b'\n', b'9', b'-', 0xff, b'%'] {
            x[i] = v;
            let _ = prmtop::read(&x, Path::new("flip.prmtop"));
        }
        x[i] = old;
    }
}
