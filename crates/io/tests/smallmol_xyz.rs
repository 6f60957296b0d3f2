//! XYZ / extended XYZ reader and writer against real files.

mod common;
use common::*;

use std::path::Path;

use ferromol_data::Element;
use ferromol_io::xyz;

#[test]
fn water() {
    let f = xyz::read(&load("smallmol/water.xyz"), Path::new("water.xyz")).unwrap();
    assert_eq!(f.frames.len(), 1);
    let s = &f.structure;
    assert_eq!(s.atom_count(), 3);
    assert_eq!(s.residue_count(), 1);
    assert_eq!(s.chain_count(), 1);
    assert_eq!(s.model_count(), 1);
    assert_eq!(s.atoms.element, vec![Element::H, Element::O, Element::H]);
    assert_eq!(s.title, "water");
    assert!((s.atoms.position[0][0] - 0.783837).abs() < 1e-6);
    assert!(s.cell.is_none());
}

#[test]
fn extended_properties() {
    let f = xyz::read(
        &load("smallmol/s66_4114_02WaterMeOH.xyz"),
        Path::new("s66.xyz"),
    )
    .unwrap();
    assert_eq!(f.structure.atom_count(), 9);
    assert_eq!(f.structure.atoms.element[5], Element::C);
    assert_eq!(
        f.frames[0].info,
        vec![("name".into(), "4144_02WaterMeOH".into())]
    );
    assert_eq!(f.properties.len(), 1);
    assert_eq!(f.properties[0].name, "fragment_ids");
    assert_eq!(
        f.properties[0].values,
        xyz::XyzValues::Int(vec![1, 1, 1, 2, 2, 2, 2, 2, 2])
    );
    assert!((f.structure.atoms.position[8][2] + 1.389_381_4).abs() < 1e-6);
}

#[test]
fn extended_lattice_pbc() {
    let f = xyz::read(
        &load("smallmol/opls_structure_ext.xyz"),
        Path::new("opls.xyz"),
    )
    .unwrap();
    assert_eq!(f.structure.atom_count(), 3);
    let fr = &f.frames[0];
    let l = fr.lattice.unwrap();
    assert!((l[0][0] - 1.9838362).abs() < 1e-6);
    assert!((l[2][2] + 1.9838362).abs() < 1e-6);
    assert_eq!(fr.pbc, Some([true, true, true]));
    let c = f.structure.cell.as_ref().unwrap();
    assert!(c.lengths.iter().all(|v| *v > 5.0 && *v < 7.0));
    let names: Vec<_> = f.properties.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["molid", "type"]);
    assert_eq!(
        f.properties[1].values,
        xyz::XyzValues::Str(vec!["O".into(), "CT".into(), "HC".into()])
    );
    assert_eq!(
        f.structure.atoms.element,
        vec![Element::O, Element::C, Element::H]
    );
}

#[test]
fn multi_frame_trajectory() {
    let f = xyz::read(&load_shared("md/xyz/2r9r-1b.xyz"), Path::new("2r9r-1b.xyz")).unwrap();
    assert_eq!(f.frames.len(), 10);
    assert_eq!(f.structure.atom_count(), 1284);
    assert!(f.frames.iter().all(|fr| fr.positions.len() == 1284));
    assert_eq!(f.structure.atoms.element[0], Element::H);
    assert!((f.frames[0].positions[0][1] - 17.318).abs() < 1e-4);
    assert_ne!(f.frames[0].positions, f.frames[9].positions);
}

#[test]
fn atomic_numbers_and_comment_quotes() {
    let text = "2\nLattice=\"10 0 0 0 10 0 0 0 10\" note=\"a \\\"quoted\\\" word\" flag\n8 0 0 0\n1 0 0 1\n";
    let f = xyz::read(text.as_bytes(), Path::new("mem.xyz")).unwrap();
    assert_eq!(f.structure.atoms.element, vec![Element::O, Element::H]);
    assert_eq!(f.structure.cell.as_ref().unwrap().lengths, [10.0; 3]);
    assert_eq!(
        f.frames[0].info,
        vec![
            ("note".into(), "a \"quoted\" word".into()),
            ("flag".into(), "T".into())
        ]
    );
}

#[test]
fn writer_round_trip() {
    let f = xyz::read(&load_shared("md/xyz/2r9r-1b.xyz"), Path::new("2r9r-1b.xyz")).unwrap();
    let frames: Vec<_> = f.frames.iter().map(|fr| fr.positions.clone()).collect();
    let text = xyz::write_frames(&f.structure, &frames[..3], "round trip");
    let g = xyz::read(text.as_bytes(), Path::new("rt.xyz")).unwrap();
    assert_eq!(g.frames.len(), 3);
    assert_eq!(g.structure.atoms.element, f.structure.atoms.element);
    for (a, b) in g.frames.iter().zip(&frames) {
        for (p, q) in a.positions.iter().zip(b) {
            for k in 0..3 {
                assert!((p[k] - q[k]).abs() < 1e-5);
            }
        }
    }
    // A cell goes out as extended XYZ and comes back.
    let mut s = f.structure.clone();
    s.cell = Some(ferromol_data::UnitCell {
        lengths: [20.0, 21.0, 22.0],
        angles: [90.0, 100.0, 90.0],
        space_group: String::new(),
    });
    let g = xyz::read(xyz::write(&s, "with cell").as_bytes(), Path::new("rt2.xyz")).unwrap();
    let c = g.structure.cell.unwrap();
    assert!((c.lengths[2] - 22.0).abs() < 1e-4 && (c.angles[1] - 100.0).abs() < 1e-3);
    assert_eq!(
        g.frames[0].info,
        vec![("comment".into(), "with cell".into())]
    );
}

#[test]
fn crlf_line_endings() {
    let text = String::from_utf8(load("smallmol/opls_structure_ext.xyz"))
        .unwrap()
        .replace('\n', "\r\n");
    let f = xyz::read(text.as_bytes(), Path::new("crlf.xyz")).unwrap();
    assert_eq!(f.structure.atom_count(), 3);
    assert_eq!(f.frames[0].pbc, Some([true; 3]));
    assert_eq!(
        f.properties[1].values,
        xyz::XyzValues::Str(vec!["O".into(), "CT".into(), "HC".into()])
    );
}

#[test]
fn errors_name_line() {
    let e = xyz::read(b"3\nc\nH 0 0 0\nH 0 x 0\n", Path::new("bad.xyz")).unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(4));
    let e = xyz::read(b"3\nc\nH 0 0 0\n", Path::new("short.xyz")).unwrap_err();
    assert!(e.to_string().contains("short.xyz"));
    assert!(xyz::read(b"", Path::new("empty.xyz")).is_err());
    assert!(xyz::read(b"99999999999999\nc\n", Path::new("huge.xyz")).is_err());
}

#[test]
fn robustness() {
    for f in [
        "smallmol/water.xyz",
        "smallmol/s66_4114_02WaterMeOH.xyz",
        "smallmol/opls_structure_ext.xyz",
    ] {
        fuzz(&load(f), b"\"", |b| xyz::read(b, Path::new(f)));
    }
}
