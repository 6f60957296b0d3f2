//! LAMMPS data and dump readers against real and hand-made files.

mod common;
use common::*;

use std::path::Path;

use ferromol_data::Element;
use ferromol_io::lammps;

#[test]
fn image_vf_data() {
    let d = lammps::read_data(&load("topology/image_vf.data"), Path::new("image_vf.data")).unwrap();
    let s = &d.topology.structure;
    assert_eq!(s.atom_count(), 7);
    assert_eq!(s.residue_count(), 1);
    assert_eq!(s.bonds.len(), 1);
    assert_eq!(d.atom_style, "full");
    assert_eq!(d.ids, (1..=7).collect::<Vec<_>>());
    // Sorted by id: atom 1 is the second line of the file.
    assert_eq!(s.atoms.position[0][2], 5.5008776);
    assert_eq!(d.topology.atom_types[0], "1");
    assert_eq!(s.atoms.element[0], Element::UNKNOWN);
    let v = d.velocities.as_ref().unwrap();
    assert!(close(v[0][0], 1.6773916, 1e-6));
    assert_eq!((s.bonds[0].a, s.bonds[0].b), (0, 1));
    let c = s.cell.as_ref().unwrap();
    assert_eq!(c.lengths, [10.0; 3]);
    assert_eq!(c.angles, [90.0; 3]);
}

#[test]
fn cnt_hexagonal_triclinic() {
    let d = lammps::read_data(
        &load_shared("md/lammps/cnt-hexagonal-class1.data"),
        Path::new("cnt.data"),
    )
    .unwrap();
    let s = &d.topology.structure;
    assert_eq!(s.atom_count(), 604);
    assert_eq!(s.residue_count(), 1);
    assert_eq!(s.bonds.len(), 906);
    assert!(s.atoms.element.iter().all(|e| *e == Element::C));
    let c = s.cell.as_ref().unwrap();
    assert!(
        close(c.lengths[0], 13.01, 0.01)
            && close(c.lengths[1], 13.01, 0.01)
            && close(c.lengths[2], 52.60, 0.01)
    );
    assert!(
        close(c.angles[0], 90.0, 0.01)
            && close(c.angles[1], 90.0, 0.01)
            && close(c.angles[2], 120.0, 0.01)
    );
    assert_eq!(d.images[0], [1, 0, 0]);
    assert!(d.velocities.is_none());
}

#[test]
fn ifabp_charmm_data() {
    let raw = load_shared("md/lammps/ifabp_apo_100mM.data.bz2");
    let mut text = Vec::new();
    std::io::Read::read_to_end(&mut bzip2::read::BzDecoder::new(&raw[..]), &mut text).unwrap();
    let d = lammps::read_data(&text, Path::new("ifabp.data")).unwrap();
    let s = &d.topology.structure;
    assert_eq!(s.atom_count(), 12421);
    assert_eq!(s.residue_count(), 3575);
    assert_eq!(s.bonds.len(), 8993);
    assert_eq!(d.atom_style, "full");
    assert_eq!(s.atoms.element[0], Element::N);
    assert_eq!(s.atoms.element[1], Element::H);
    assert!(close(d.topology.charges[0], -0.3, 1e-6));
    let c = s.cell.as_ref().unwrap();
    assert!(close(c.lengths[0], 51.455, 0.01) && close(c.lengths[1], 47.927, 0.01));
}

#[test]
fn styles_by_comment_and_guess() {
    let atomic = "t\n\n2 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n0 5 zlo zhi\n\nMasses\n\n1 15.999\n\nAtoms # atomic\n\n2 1 1.0 2.0 3.0\n1 1 0.5 0.5 0.5 0 1 -1\n";
    let d = lammps::read_data(atomic.as_bytes(), Path::new("a.data")).unwrap();
    assert_eq!(
        d.topology.structure.atoms.element,
        vec![Element::O, Element::O]
    );
    assert_eq!(d.images[0], [0, 1, -1]);
    assert_eq!(d.topology.structure.atoms.position[1], [1.0, 2.0, 3.0]);
    let charge = atomic
        .replace("# atomic", "# charge")
        .replace("2 1 1.0 2.0 3.0", "2 1 -0.5 1.0 2.0 3.0")
        .replace("1 1 0.5 0.5 0.5 0 1 -1", "1 1 0.5 0.5 0.5 0.5");
    let d = lammps::read_data(charge.as_bytes(), Path::new("c.data")).unwrap();
    assert_eq!(d.topology.charges, vec![0.5, -0.5]);
    let guessed = atomic
        .replace("Atoms # atomic", "Atoms")
        .replace(" 0 1 -1", "");
    let d = lammps::read_data(guessed.as_bytes(), Path::new("g.data")).unwrap();
    assert_eq!(d.atom_style, "atomic");
    let guessed_charge = charge.replace("Atoms # charge", "Atoms");
    let d = lammps::read_data(guessed_charge.as_bytes(), Path::new("gc.data")).unwrap();
    assert_eq!(d.atom_style, "charge");
    assert_eq!(d.topology.charges, vec![0.5, -0.5]);
    let bad = atomic.replace("2 1 1.0 2.0 3.0", "2 1 1.0 x 3.0");
    let e = lammps::read_data(bad.as_bytes(), Path::new("bad.data")).unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(14));
    let short = atomic.replace("2 atoms", "3 atoms");
    assert!(lammps::read_data(short.as_bytes(), Path::new("s.data")).is_err());
}

#[test]
fn image_vf_dump() {
    let d = lammps::read_dump(
        &load("topology/image_vf.lammpstrj"),
        Path::new("image_vf.lammpstrj"),
    )
    .unwrap();
    assert_eq!(d.frames.len(), 3);
    assert_eq!(d.structure.atom_count(), 7);
    assert_eq!(d.ids, (1..=7).collect::<Vec<_>>());
    assert_eq!(d.frames[1].timestep, 1000);
    assert_eq!(d.coordinates, "x");
    assert_eq!(d.frames[0].positions[0], [4.99944, 5.00015, 5.50088]);
    assert_eq!(d.structure.atoms.name[0], "1");
    assert_eq!(d.frames[0].simbox.vectors[2], [0.0, 0.0, 10.0]);
}

#[test]
fn chain_dump_unwrapped() {
    let d = lammps::read_dump(
        &load("topology/chain_dump_1.lammpstrj"),
        Path::new("chain.lammpstrj"),
    )
    .unwrap();
    assert_eq!(d.frames.len(), 6);
    assert!(d.frames.iter().all(|f| f.positions.len() == 22));
    assert_eq!(d.coordinates, "xu");
    let data = lammps::read_data(
        &load("topology/chain_initial.data"),
        Path::new("chain_initial.data"),
    )
    .unwrap();
    assert_eq!(data.topology.structure.atom_count(), 22);
    // The first frame matches the data file to dump precision.
    for (p, q) in d.frames[0]
        .positions
        .iter()
        .zip(&data.topology.structure.atoms.position)
    {
        for k in 0..3 {
            assert!(close(p[k], q[k], 1e-4), "{p:?} vs {q:?}");
        }
    }
}

#[test]
fn triclinic_scaled_dump() {
    let t = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS xy xz yz pp pp pp\n-1 10 1\n0 10 0\n0 10 0\nITEM: ATOMS id type xs ys zs\n2 1 0.5 0.5 0.5\n1 2 0 1 0\n";
    let d = lammps::read_dump(t.as_bytes(), Path::new("tri.lammpstrj")).unwrap();
    let b = d.frames[0].simbox;
    // The x bounding box -1..10 with xy = 1 is the box -1..9 (hi loses max(0, xy)).
    assert_eq!(b.origin, [-1.0, 0.0, 0.0]);
    assert_eq!(
        b.vectors,
        [[10.0, 0.0, 0.0], [1.0, 10.0, 0.0], [0.0, 0.0, 10.0]]
    );
    assert_eq!(d.frames[0].positions[0], [0.0, 10.0, 0.0]);
    assert_eq!(d.frames[0].positions[1], [4.5, 5.0, 5.0]);
    let c = d.structure.cell.as_ref().unwrap();
    assert!(c.angles[2] < 90.0);
    let with_units = format!("ITEM: UNITS\nreal\nITEM: TIME\n0.5\n{t}");
    let u = lammps::read_dump(with_units.as_bytes(), Path::new("units.lammpstrj")).unwrap();
    assert_eq!(u.frames[0].positions, d.frames[0].positions);
    let short = t.replace("1 2 0 1 0\n", "");
    let e = lammps::read_dump(short.as_bytes(), Path::new("short.lammpstrj")).unwrap_err();
    assert!(e.to_string().contains("short.lammpstrj"));
}

#[test]
fn robustness() {
    fuzz(&load("topology/image_vf.data"), b"A", |b| {
        lammps::read_data(b, Path::new("image_vf.data"))
    });
    fuzz(&load("topology/chain_initial.data"), b"A", |b| {
        lammps::read_data(b, Path::new("chain_initial.data"))
    });
    fuzz(&load("topology/image_vf.lammpstrj"), b"A", |b| {
        lammps::read_dump(b, Path::new("image_vf.lammpstrj"))
    });
    fuzz(&load("topology/chain_dump_1.lammpstrj"), b"A", |b| {
        lammps::read_dump(b, Path::new("chain.lammpstrj"))
    });
}
