//! DCD reader and writer tests on CHARMM, NAMD-style and LAMMPS files.

mod md_common;
use ferromol_data::{Frame, SimBox, TrajectorySource};
use ferromol_io::dcd::{self, DcdWriteOptions};
use md_common::*;

#[test]
fn adk_dims_charmm() {
    let p = shared("md/charmm_namd/adk_dims.dcd");
    let data = bytes(&p);
    let (h, frames) = dcd::read(&data, &p).unwrap();
    assert_eq!(h.natoms, 3341);
    assert_eq!(frames.len(), 98);
    assert!(h.charmm && !h.has_unit_cell && !h.big_endian && !h.marker64);
    assert_eq!(h.fixed_atoms, 0);
    assert!(h.title[0].starts_with("* DIMS ADK SEQUENCE"));
    assert!(frames
        .iter()
        .all(|f| f.positions.len() == 3341 && f.sim_box.is_none()));
    assert_eq!(frames[0].step, Some(1000));
    assert_eq!(frames[1].step, Some(2000));
    // MDAnalysis: dt = 1.0 ps for adk_dims (delta·nsavc in AKMA).
    let dt = frames[1].time.unwrap() - frames[0].time.unwrap();
    assert!((dt - 1.0).abs() < 1e-3, "{dt}");
    let mut r = dcd::DcdReader::new(std::fs::File::open(&p).unwrap(), &p).unwrap();
    assert_eq!(r.frame_count(), 98);
    assert_eq!(r.read_frame(97).unwrap(), frames[97]);
    assert!(r.read_frame(98).is_err());
}

#[test]
fn tip125_triclinic_shape_matrix() {
    let p = testdata("md/tip125_tric_C36.dcd");
    let (h, frames) = dcd::read(&bytes(&p), &p).unwrap();
    assert_eq!((h.natoms, frames.len()), (375, 10));
    assert!(h.has_unit_cell);
    let (l, a) = frames[0].sim_box.unwrap().lengths_angles();
    let want = [35.44604, 35.06156, 34.1585, 91.32802, 61.73521, 44.40703];
    let got = [l[0], l[1], l[2], a[0], a[1], a[2]];
    for k in 0..6 {
        assert!((got[k] - want[k]).abs() < 2e-3, "{got:?}");
    }
}

#[test]
fn lammps_dcd_orthorhombic() {
    let p = shared("md/lammps/ifabp_apo_100mM.dcd");
    let (h, frames) = dcd::read(&bytes(&p), &p).unwrap();
    assert_eq!((h.natoms, frames.len()), (12421, 5));
    let (l, a) = frames[0].sim_box.unwrap().lengths_angles();
    assert!(
        (l[0] - 51.455).abs() < 1e-3
            && (l[1] - 47.927).abs() < 1e-3
            && (l[2] - 53.157).abs() < 1e-3
    );
    assert_eq!(a, [90.0, 90.0, 90.0]);
}

fn sample_frames() -> Vec<Frame> {
    (0..4)
        .map(|i| Frame {
            positions: (0..7)
                .map(|k| [k as f32 + i as f32, -(k as f32), 0.5 * i as f32])
                .collect(),
            sim_box: Some(SimBox::from_lengths_angles(
                [30.0, 31.0, 32.0],
                [80.0, 95.0, 70.0],
            )),
            ..Frame::default()
        })
        .collect()
}

#[test]
fn writer_round_trip_all_byte_orders_and_markers() {
    let p = std::path::Path::new("<memory>.dcd");
    for big in [false, true] {
        for m64 in [false, true] {
            let opts = DcdWriteOptions {
                big_endian: big,
                marker64: m64,
                istart: 10,
                nsavc: 5,
                ..Default::default()
            };
            let bytes = dcd::write(&sample_frames(), &opts);
            let (h, frames) = dcd::read(&bytes, p).unwrap();
            assert_eq!((h.big_endian, h.marker64, h.natoms), (big, m64, 7));
            assert_eq!(frames.len(), 4);
            assert_eq!(frames[3].step, Some(25));
            for (a, b) in frames.iter().zip(sample_frames()) {
                assert_eq!(a.positions, b.positions);
                let (l, an) = a.sim_box.unwrap().lengths_angles();
                assert!(
                    (l[1] - 31.0).abs() < 1e-3
                        && (an[0] - 80.0).abs() < 1e-3
                        && (an[2] - 70.0).abs() < 1e-3,
                    "{l:?} {an:?}"
                );
            }
        }
    }
}

#[test]
fn fixed_atoms_filled_from_first_frame() {
    // Hand-built: 4 atoms, atoms 1 and 3 (1-based) fixed, so later frames hold atoms 2 and 4.
    let le = |v: i32| v.to_le_bytes();
    let rec = |out: &mut Vec<u8>, body: &[u8]| {
        out.extend_from_slice(&le(body.len() as i32));
        out.extend_from_slice(body);
        out.extend_from_slice(&le(body.len() as i32));
    };
    let mut f = Vec::new();
    let mut h = b"CORD".to_vec();
    let mut ic = [0i32; 20];
    ic[0] = 2;
    ic[2] = 1;
    ic[8] = 2;
    ic[19] = 24;
    ic.iter().for_each(|v| h.extend_from_slice(&le(*v)));
    rec(&mut f, &h);
    let mut t = le(0).to_vec();
    t.clear();
    t.extend_from_slice(&le(0));
    rec(&mut f, &t);
    rec(&mut f, &le(4));
    let mut free = le(2).to_vec();
    free.extend_from_slice(&le(4));
    rec(&mut f, &free);
    let floats = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    for axis in 0..3 {
        rec(&mut f, &floats(&[1.0 + axis as f32, 2.0, 3.0, 4.0]));
    }
    for _ in 0..3 {
        rec(&mut f, &floats(&[20.0, 40.0]));
    }
    let p = std::path::Path::new("fixed.dcd");
    let (h, frames) = dcd::read(&f, p).unwrap();
    assert_eq!(h.fixed_atoms, 2);
    assert_eq!(frames.len(), 2);
    assert_eq!(
        frames[1].positions,
        vec![[1.0, 2.0, 3.0], [20.0; 3], [3.0; 3], [40.0; 3]]
    );
}

#[test]
fn truncated_and_corrupt_dcd_never_panics() {
    let p = testdata("md/tip125_tric_C36.dcd");
    let data = bytes(&p);
    let e = dcd::read(&data[..50], &p).unwrap_err();
    assert!(e.to_string().contains("tip125_tric_C36.dcd"), "{e}");
    fuzz(&data, 300, 300, |b| {
        let _ = dcd::read(b, &p);
    });
}

#[test]
fn open_by_path_and_missing_file() {
    let p = testdata("md/tip125_tric_C36.dcd");
    let mut r = dcd::DcdReader::open(&p).unwrap();
    assert_eq!(r.frame_count(), 10);
    assert_eq!(r.read_frame(9).unwrap().positions.len(), 375);
    let e = match dcd::DcdReader::open(testdata("md/does_not_exist.dcd")) {
        Err(e) => e,
        Ok(_) => panic!("missing file opened"),
    };
    assert!(e.to_string().contains("does_not_exist.dcd"), "{e}");
    assert!(ferromol_io::xtc::XtcReader::open(testdata("md/cobrotoxin.xtc")).is_ok());
    assert!(ferromol_io::trr::TrrReader::open(shared("md/gromacs/cobrotoxin.trr")).is_ok());
}
