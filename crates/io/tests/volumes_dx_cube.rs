//! OpenDX and Gaussian cube readers against real and hand-made files.

mod common;
use common::*;

use std::path::Path;

use ferromol_data::Element;
use ferromol_io::{cube, dx};

#[test]
fn volmap_dx() {
    let v = dx::read(&load_shared("density/volmap.dx"), Path::new("volmap.dx")).unwrap();
    assert_eq!(v.dims, [80, 94, 83]);
    assert_eq!(v.axes, [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]]);
    assert_eq!(v.origin, [-20.6993, -23.0026, -21.7771]);
    assert_eq!(v.data.len(), 624160);
    assert_eq!(v.stats.min, 0.0);
    assert_eq!(v.stats.max, 0.153025);
    assert!((v.stats.mean - 0.021665).abs() < 1e-5);
    // The maximum sits at DX (31, 59, 47), z fastest in the file.
    assert_eq!(v.get(31, 59, 47), Some(0.153025));
    assert_eq!(v.get(1, 2, 3), Some(4.19481e-12));
}

const SMALL_DX: &str = "# test\nobject 1 class gridpositions counts 2 3 2\norigin 1 2 3\ndelta 1 0 0\ndelta 0.5 1 0\ndelta 0 0 2\nobject 2 class gridconnections counts 2 3 2\nobject 3 class array type double rank 0 items 12 data follows\n0 1 2\n3 4 5\n6 7 8\n9 10 11\nattribute \"dep\" string \"positions\"\nobject \"x\" class field\n";

#[test]
fn small_dx_order_and_skew() {
    let v = dx::read(SMALL_DX.as_bytes(), Path::new("small.dx")).unwrap();
    assert_eq!(v.dims, [2, 3, 2]);
    for i in 0..2 {
        for j in 0..3 {
            for k in 0..2 {
                assert_eq!(v.get(i, j, k), Some(((i * 3 + j) * 2 + k) as f32));
            }
        }
    }
    assert_eq!(v.voxel_to_cartesian(1.0, 1.0, 1.0), [2.5, 3.0, 5.0]);
    assert!(!v.is_orthogonal());
    // Same grid in binary little-endian floats.
    let mut b = SMALL_DX
        .replace(
            "type double rank 0 items 12 data follows",
            "type float rank 0 items 12 lsb ieee binary data follows",
        )
        .split("0 1 2")
        .next()
        .unwrap()
        .as_bytes()
        .to_vec();
    for x in 0..12 {
        b.extend_from_slice(&(x as f32).to_le_bytes());
    }
    b.extend_from_slice(b"\nattribute \"dep\" string \"positions\"\n");
    let w = dx::read(&b, Path::new("bin.dx")).unwrap();
    assert_eq!(w.data, v.data);
}

#[test]
fn dx_write_round_trip() {
    let v = dx::read(SMALL_DX.as_bytes(), Path::new("small.dx")).unwrap();
    let w = dx::read(dx::write(&v).as_bytes(), Path::new("rt.dx")).unwrap();
    assert_eq!(w, v);
    let c = cube::read(&load("density/aelta.cube"), Path::new("aelta.cube")).unwrap();
    let v = &c.volumes[0];
    let w = dx::read(dx::write(v).as_bytes(), Path::new("rt2.dx")).unwrap();
    assert_eq!(w.data, v.data);
    assert_eq!(w.axes, v.axes);
}

#[test]
fn dx_errors() {
    let short = SMALL_DX.replace("9 10 11\n", "9 10\n");
    let e = dx::read(short.as_bytes(), Path::new("short.dx")).unwrap_err();
    assert!(e.to_string().contains("short.dx"));
    let bad = SMALL_DX.replace("6 7 8", "6 x 8");
    let e = dx::read(bad.as_bytes(), Path::new("bad.dx")).unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Line(11));
    let huge = SMALL_DX.replace(
        "counts 2 3 2\norigin",
        "counts 200000 300000 200000\norigin",
    );
    assert!(dx::read(huge.as_bytes(), Path::new("huge.dx")).is_err());
    assert!(dx::read(b"", Path::new("e.dx")).is_err());
}

#[test]
fn cube_h2o() {
    let c = cube::read(
        &load("density/cubegen_h2o_5points.cube"),
        Path::new("h2o.cube"),
    )
    .unwrap();
    let s = &c.structure;
    assert_eq!(s.atom_count(), 3);
    assert_eq!(s.atoms.element, vec![Element::O, Element::H, Element::H]);
    let b = cube::BOHR_IN_ANGSTROM;
    assert!((s.atoms.position[1][1] - 1.674524 * b).abs() < 1e-5);
    assert_eq!(c.volumes.len(), 1);
    let v = &c.volumes[0];
    assert_eq!(v.dims, [5, 5, 5]);
    assert!((v.origin[0] + 4.95987 * b).abs() < 1e-5);
    assert!((v.axes[0][0] - 2.485368 * b).abs() < 1e-5);
    assert_eq!(v.stats.max, 297.621);
    assert_eq!(v.stats.min, 3.81249e-13);
    // z fastest in the file: value 1 is (0,0,1), value 5 is (0,1,0).
    assert_eq!(v.get(0, 0, 0), Some(1.11902e-10));
    assert_eq!(v.get(0, 0, 1), Some(1.19192e-09));
    assert_eq!(v.get(0, 1, 0), Some(2.93496e-09));
    assert!(c.orbital_ids.is_empty());
}

#[test]
fn cube_aelta_skewed() {
    let c = cube::read(&load("density/aelta.cube"), Path::new("aelta.cube")).unwrap();
    assert_eq!(c.structure.atom_count(), 72);
    assert_eq!(c.structure.atoms.element[0], Element(14));
    assert!((c.nuclear_charges[1] - 0.1).abs() < 1e-6);
    let v = &c.volumes[0];
    assert_eq!(v.dims, [12, 12, 12]);
    assert!(!v.is_orthogonal());
    assert_eq!(v.stats.max, 5.71847);
    assert_eq!(v.get(0, 0, 0), Some(9.49232e-06));
    assert_eq!(v.get(11, 11, 11), Some(2.09856e-04));
}

#[test]
fn cube_orbitals_and_angstrom() {
    let t = "mo cube\ntwo orbitals\n   -1    0.0 0.0 0.0\n   -2 1.0 0 0\n   -1 0 1.0 0\n   -2 0 0 1.0\n    1 1.0 0.5 0.5 0.5\n    2   5   6\n 1 10 2 20 3 30 4 40\n";
    let c = cube::read(t.as_bytes(), Path::new("mo.cube")).unwrap();
    assert_eq!(c.orbital_ids, vec![5, 6]);
    assert_eq!(c.volumes.len(), 2);
    assert_eq!(c.volumes[0].dims, [2, 1, 2]);
    assert_eq!(c.volumes[0].axes[0], [1.0, 0.0, 0.0]);
    assert_eq!(c.structure.atoms.position[0], [0.5, 0.5, 0.5]);
    assert_eq!(c.volumes[0].get(0, 0, 1), Some(2.0));
    assert_eq!(c.volumes[1].get(1, 0, 1), Some(40.0));
    let short = t.replace(" 4 40\n", "\n");
    assert!(cube::read(short.as_bytes(), Path::new("short.cube")).is_err());
}

#[test]
fn robustness() {
    fuzz(SMALL_DX.as_bytes(), b"", |b| {
        dx::read(b, Path::new("small.dx"))
    });
    fuzz(&load("density/cubegen_h2o_5points.cube"), b"", |b| {
        cube::read(b, Path::new("h2o.cube"))
    });
    let a = load("density/aelta.cube");
    fuzz(&a[..6000], b"", |b| cube::read(b, Path::new("aelta.cube")));
}
