//! PSF reader against real CHARMM, NAMD and X-PLOR files.

mod common;
use common::*;

use std::path::Path;

use ferromol_data::Element;
use ferromol_io::psf;

#[test]
fn adk() {
    let t = psf::read(&load_shared("md/charmm_namd/adk.psf"), Path::new("adk.psf")).unwrap();
    let s = &t.structure;
    assert_eq!(s.atom_count(), 3341);
    assert_eq!(s.residue_count(), 214);
    assert_eq!(s.bonds.len(), 3365);
    assert_eq!(s.chain_count(), 1);
    assert_eq!(s.chains.segment[0], "4AKE");
    assert_eq!(s.chains.label[0], "4AKE");
    assert_eq!(s.residues.name[0], "MET");
    assert_eq!(s.residues.seq_id[0], 1);
    assert_eq!(s.atoms.name[4], "CA");
    assert_eq!(s.atoms.element[4], Element::C);
    assert_eq!(s.atoms.element[0], Element::N);
    assert_eq!(s.atoms.element[1], Element::H);
    assert_eq!(t.atom_types[0], "56");
    assert!((t.charges[0] + 0.3).abs() < 1e-6);
    assert!((t.masses[0] - 14.007).abs() < 1e-4);
    assert_eq!((s.bonds[0].a, s.bonds[0].b), (0, 1));
    assert!(s.bonds_from_file);
    assert!(s.title.starts_with("1AKE SEQUENCE"));
    let total: f32 = t.charges.iter().sum();
    assert!(total.abs() < 10.0);
}

#[test]
fn tip125() {
    let t = psf::read(
        &load("topology/tip125_tric_C36.psf"),
        Path::new("tip125.psf"),
    )
    .unwrap();
    let s = &t.structure;
    assert_eq!(s.atom_count(), 375);
    assert_eq!(s.residue_count(), 125);
    assert_eq!(s.bonds.len(), 375);
    assert_eq!(s.chains.segment, vec!["SOLV".to_string()]);
    assert!(s.residues.name.iter().all(|n| n == "TIP3"));
    let o = s.atoms.element.iter().filter(|e| **e == Element::O).count();
    assert_eq!(o, 125);
}

#[test]
fn xplor_segments() {
    let t = psf::read(&load_shared("md/xyz/2r9r-1b.psf"), Path::new("2r9r-1b.psf")).unwrap();
    let s = &t.structure;
    assert_eq!(s.atom_count(), 1284);
    assert_eq!(s.residue_count(), 152);
    assert_eq!(s.bonds.len(), 1308);
    assert_eq!(t.atom_types[0], "NH1");
    assert_eq!(s.residues.seq_id[0], 380);
    assert!(s.chain_count() >= 2);
    assert_eq!(s.chains.segment[0], "A");
}

#[test]
fn ext_and_insertion_codes() {
    let text = "PSF EXT\n\n         1 !NTITLE\n* ext test\n\n         3 !NATOM\n         1 PROA     12A      ALA      N        NH1     -0.470000       14.0070           0\n         2 PROA     12A      ALA      CA       CT1      0.070000       12.0110           0\n         3 PROB     13       CAL      CAL      CAL      2.000000       40.0800           0\n\n         2 !NBOND: bonds\n         1         2         2         3\n";
    let t = psf::read(text.as_bytes(), Path::new("ext.psf")).unwrap();
    let s = &t.structure;
    assert_eq!(s.residues.seq_id, vec![12, 13]);
    assert_eq!(s.residues.insertion_code, vec!['A', ' ']);
    assert_eq!(s.chains.label, vec!["PROA".to_string(), "PROB".to_string()]);
    assert_eq!(s.atoms.element[2], Element(20));
    assert_eq!(s.bonds.len(), 2);
    assert_eq!(s.title, "ext test");
}

#[test]
fn errors_name_line() {
    let text = "PSF\n\n       1 !NTITLE\n* t\n\n       2 !NATOM\n       1 A    1    ALA  N    NH1   -0.470000       14.0070           0\n";
    let e = psf::read(text.as_bytes(), Path::new("short.psf")).unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(8));
    assert!(psf::read(b"not a psf\n", Path::new("x.psf")).is_err());
    assert!(psf::read(b"", Path::new("e.psf")).is_err());
    let text = "PSF\n\n 99999999999 !NATOM\n";
    assert!(psf::read(text.as_bytes(), Path::new("huge.psf")).is_err());
}

#[test]
fn robustness() {
    let b = load("topology/tip125_tric_C36.psf");
    fuzz(&b, b"!", |x| psf::read(x, Path::new("tip125.psf")));
}

#[test]
fn empty_segid_and_namd_wide_fields() {
    let text = "PSF\n\n       1 !NTITLE\n* t\n\n       2 !NATOM\n       1      1    ALA  N    NH1   -0.470000       14.0070           0\n       2      1    ALA  CA   CT1    0.070000       12.0110           0\n\n       0 !NBOND\n";
    let t = psf::read(text.as_bytes(), Path::new("noseg.psf")).unwrap();
    assert_eq!(t.structure.chains.segment, vec![String::new()]);
    assert_eq!(
        t.structure.atoms.name,
        vec!["N".to_string(), "CA".to_string()]
    );
    assert!((t.masses[0] - 14.007).abs() < 1e-4);
    let text = "PSF NAMD\n\n       1 !NTITLE\n* t\n\n       1 !NATOM\n1 MEMBRANE1 1001 POPC C210 CTL2 -0.18 12.011 0\n\n       0 !NBOND\n";
    let t = psf::read(text.as_bytes(), Path::new("namd.psf")).unwrap();
    assert_eq!(t.structure.chains.segment[0], "MEMBRANE1");
    assert_eq!(t.structure.residues.seq_id[0], 1001);
    assert_eq!(t.structure.atoms.name[0], "C210");
    assert_eq!(t.atom_types[0], "CTL2");
}
