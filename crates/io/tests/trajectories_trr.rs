//! TRR reader tests: the real GROMACS file plus hand-built single/double precision frames.

mod md_common;
use ferromol_data::TrajectorySource;
use ferromol_io::{trr, xtc};
use md_common::*;

#[test]
fn cobrotoxin_trr_matches_xtc() {
    let p = shared("md/gromacs/cobrotoxin.trr");
    let data = bytes(&p);
    let frames = trr::read(&data, &p).unwrap();
    assert_eq!(frames.len(), 3);
    let xp = testdata("md/cobrotoxin.xtc");
    let xf = xtc::read(&bytes(&xp), &xp).unwrap();
    for (t, x) in frames.iter().zip(&xf) {
        assert_eq!(t.positions.len(), 19385);
        assert_eq!(t.velocities.as_ref().map(Vec::len), Some(19385));
        assert_eq!(t.forces.as_ref().map(Vec::len), Some(19385));
        assert_eq!(t.time, x.time);
        assert_eq!(t.step, x.step);
        let (l, a) = t.sim_box.unwrap().lengths_angles();
        assert!(
            (l[0] - 52.763).abs() < 0.1 && a == [90.0, 90.0, 90.0],
            "{l:?}"
        );
        // XTC stores 0.001 nm steps, so positions agree to 0.005 Å plus rounding.
        for (p, q) in t.positions.iter().zip(&x.positions) {
            for k in 0..3 {
                assert!((p[k] - q[k]).abs() < 0.0051, "{p:?} {q:?}");
            }
        }
    }
    let mut r = trr::TrrReader::new(std::fs::File::open(&p).unwrap(), &p).unwrap();
    assert_eq!((r.atom_count(), r.frame_count()), (19385, 3));
    assert!(!r.headers()[0].double);
    assert_eq!(r.read_frame(1).unwrap(), frames[1]);
}

/// Builds a TRR frame by hand: `double` precision, optional box/x/v/f.
fn frame(double: bool, natoms: usize, with_x: bool, with_v: bool, with_f: bool) -> Vec<u8> {
    let real = if double { 8 } else { 4 };
    let mut b = Vec::new();
    let int = |b: &mut Vec<u8>, v: i32| b.extend_from_slice(&v.to_be_bytes());
    let r = |b: &mut Vec<u8>, v: f64| {
        if double {
            b.extend_from_slice(&v.to_be_bytes())
        } else {
            b.extend_from_slice(&(v as f32).to_be_bytes())
        }
    };
    int(&mut b, 1993);
    int(&mut b, 13);
    int(&mut b, 12);
    b.extend_from_slice(b"GMX_trn_file");
    let n3 = (3 * natoms * real) as i32;
    for v in [
        0,
        0,
        9 * real as i32,
        0,
        0,
        0,
        0,
        if with_x { n3 } else { 0 },
        if with_v { n3 } else { 0 },
        if with_f { n3 } else { 0 },
    ] {
        int(&mut b, v);
    }
    int(&mut b, natoms as i32);
    int(&mut b, 42);
    int(&mut b, 0);
    r(&mut b, 2.5);
    r(&mut b, 0.0);
    for k in 0..9 {
        r(&mut b, if k % 4 == 0 { 3.0 } else { 0.0 });
    }
    for (on, base) in [(with_x, 1.0), (with_v, 2.0), (with_f, 30.0)] {
        if on {
            for a in 0..natoms {
                for k in 0..3 {
                    r(&mut b, base + a as f64 + 0.125 * k as f64);
                }
            }
        }
    }
    b
}

#[test]
fn hand_built_single_and_double_frames() {
    let p = std::path::Path::new("hand.trr");
    for double in [false, true] {
        let mut data = frame(double, 5, true, true, false);
        data.extend(frame(double, 5, false, true, true));
        let frames = trr::read(&data, p).unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!(frames[0].positions[1], [20.0, 21.25, 22.5]);
        assert_eq!(
            frames[0].velocities.as_ref().unwrap()[0],
            [20.0, 21.25, 22.5]
        );
        assert!(frames[0].forces.is_none());
        assert!(frames[1].positions.is_empty());
        assert!((frames[1].forces.as_ref().unwrap()[0][0] - 3.0).abs() < 1e-6);
        assert_eq!(frames[1].time, Some(2.5));
        assert_eq!(frames[1].step, Some(42));
        let (l, _) = frames[0].sim_box.unwrap().lengths_angles();
        assert_eq!(l, [30.0; 3]);
        let mut r = trr::TrrReader::new(std::io::Cursor::new(&data), p).unwrap();
        assert_eq!(r.headers()[1].double, double);
        assert_eq!(r.read_frame(1).unwrap(), frames[1]);
    }
}

#[test]
fn truncated_and_corrupt_trr_never_panics() {
    let p = std::path::Path::new("fuzz.trr");
    let mut data = frame(false, 40, true, true, true);
    data.extend(frame(true, 40, true, false, true));
    let e = trr::read(&data[..data.len() - 3], p).unwrap_err();
    assert!(e.to_string().contains("fuzz.trr"), "{e}");
    fuzz(&data, 300, 300, |b| {
        let _ = trr::read(b, p);
    });
    let real = shared("md/gromacs/cobrotoxin.trr");
    let d = bytes(&real);
    fuzz(&d[..4000], 50, 50, |b| {
        let _ = trr::read(b, &real);
    });
}

#[test]
fn writer_round_trip_single_and_double() {
    let p = shared("md/gromacs/cobrotoxin.trr");
    let frames = trr::read(&bytes(&p), &p).unwrap();
    let single = trr::write(&frames, false);
    assert_eq!(single.len(), bytes(&p).len());
    let back = trr::read(&single, &p).unwrap();
    for (a, b) in back.iter().zip(&frames) {
        assert_eq!((a.time, a.step), (b.time, b.step));
        let close = |x: &[[f32; 3]], y: &[[f32; 3]]| {
            x.iter()
                .flatten()
                .zip(y.iter().flatten())
                .all(|(u, v)| (u - v).abs() <= 1e-5 * v.abs().max(1.0))
        };
        assert!(close(&a.positions, &b.positions));
        assert!(close(
            a.velocities.as_ref().unwrap(),
            b.velocities.as_ref().unwrap()
        ));
        assert!(close(
            a.forces.as_ref().unwrap(),
            b.forces.as_ref().unwrap()
        ));
    }
    let double = trr::write(&frames[..1], true);
    let mut r = trr::TrrReader::new(std::io::Cursor::new(&double), &p).unwrap();
    assert!(r.headers()[0].double);
    let d = r.read_frame(0).unwrap();
    assert_eq!(d.positions.len(), 19385);
}
