//! XTC reader tests on real GROMACS files.

mod md_common;
use ferromol_data::TrajectorySource;
use ferromol_io::xtc;
use md_common::*;

#[test]
fn adk_oplsaa_frames_box_and_coordinates() {
    let p = shared("md/gromacs/adk_oplsaa.xtc");
    let data = bytes(&p);
    let frames = xtc::read(&data, &p).unwrap();
    assert_eq!(frames.len(), 10);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f.positions.len(), 47681);
        assert!((f.time.unwrap() - 100.0 * i as f32).abs() < 1e-3);
        assert_eq!(f.step, Some(50000 * i as i64));
        let (l, a) = f.sim_box.unwrap().lengths_angles();
        assert!(
            (l[0] - 80.0).abs() < 0.2 && (l[2] - 80.0).abs() < 0.2,
            "{l:?}"
        );
        assert!(
            (a[0] - 60.0).abs() < 0.01 && (a[1] - 60.0).abs() < 0.01 && (a[2] - 90.0).abs() < 0.01
        );
    }
    // Frame 0 equals adk_oplsaa.gro (both at 0.001 nm precision): first and last atom.
    let f0 = &frames[0];
    let close = |a: [f32; 3], b: [f32; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 0.006);
    assert!(
        close(f0.positions[0], [52.02, 43.56, 31.55]),
        "{:?}",
        f0.positions[0]
    );
    assert!(
        close(f0.positions[47680], [62.96, 47.24, 3.75]),
        "{:?}",
        f0.positions[47680]
    );
    let (l, _) = f0.sim_box.unwrap().lengths_angles();
    assert!((l[0] - 80.017).abs() < 1e-3);
}

#[test]
fn streaming_reader_matches_bulk_read() {
    let p = testdata("md/cobrotoxin.xtc");
    let data = bytes(&p);
    let all = xtc::read(&data, &p).unwrap();
    assert_eq!(all.len(), 3);
    assert!(all.iter().all(|f| f.positions.len() == 19385));
    assert_eq!(
        all.iter().map(|f| f.time.unwrap()).collect::<Vec<_>>(),
        vec![0.0, 50.0, 100.0]
    );
    let (l, a) = all[0].sim_box.unwrap().lengths_angles();
    assert!((l[0] - 52.763).abs() < 1e-3 && a == [90.0, 90.0, 90.0]);

    let file = std::fs::File::open(&p).unwrap();
    let mut r = xtc::XtcReader::new(file, &p).unwrap();
    assert_eq!(r.atom_count(), 19385);
    assert_eq!(r.frame_count(), 3);
    assert_eq!(r.read_frame(2).unwrap(), all[2]);
    assert_eq!(r.read_frame(0).unwrap(), all[0]);
    assert!(r.read_frame(3).is_err());
    let par = r.read_frames_parallel(&[2, 1, 0]).unwrap();
    assert_eq!(par[0], all[2]);
    assert_eq!(par[2], all[0]);
    assert_eq!(r.spans()[0].offset, 0);
}

#[test]
fn truncated_and_corrupt_xtc_never_panics() {
    let p = testdata("md/cobrotoxin.xtc");
    let data = bytes(&p);
    // Truncations must fail (except the ones landing on frame boundaries).
    let (_, spans) = xtc::index(&data, &p).unwrap();
    let cut = spans[1].offset as usize + 100;
    let e = xtc::read(&data[..cut], &p).unwrap_err();
    assert!(e.to_string().contains("cobrotoxin.xtc"), "{e}");
    fuzz(&data, 150, 150, |b| {
        let _ = xtc::read(b, &p);
        if let Ok(mut r) = xtc::XtcReader::new(std::io::Cursor::new(b), &p) {
            let n = r.frame_count();
            let _ = r.read_frames_parallel(&(0..n).collect::<Vec<_>>());
        }
    });
}

#[test]
fn encoder_reproduces_gromacs_bytes() {
    // Re-encoding decoded frames must give GROMACS's compressed block bit for bit.
    for rel in ["md/gromacs/adk_oplsaa.xtc", "md/gromacs/cobrotoxin.xtc"] {
        let p = shared(rel);
        let data = bytes(&p);
        let (_, spans) = xtc::index(&data, &p).unwrap();
        let frames = xtc::read(&data, &p).unwrap();
        for (f, s) in frames.iter().zip(&spans) {
            let mut out = Vec::new();
            xtc::write_frame(f, 1000.0, &mut out).unwrap();
            let orig = &data[s.offset as usize..(s.offset + s.len) as usize];
            assert_eq!(out.len(), orig.len(), "{rel}");
            // Header up to the box is exact; the box went through Å and back.
            assert_eq!(out[..16], orig[..16]);
            assert_eq!(out[52..], orig[52..], "{rel} frame at {}", s.offset);
        }
    }
}

#[test]
fn writer_round_trips_small_large_and_tiny_systems() {
    use ferromol_data::{Frame, SimBox};
    let p = std::path::Path::new("rt.xtc");
    let mk = |n: usize, spread: f32| Frame {
        positions: (0..n)
            .map(|i| {
                let f = i as f32;
                [
                    (f * 0.37).sin() * spread,
                    (f * 0.11).cos() * spread,
                    (i % 7) as f32 * 0.9 + (i / 3) as f32 * 0.05,
                ]
            })
            .collect(),
        sim_box: Some(SimBox::from_lengths_angles(
            [50.0, 60.0, 70.0],
            [90.0, 90.0, 90.0],
        )),
        time: Some(1.5),
        step: Some(7),
        ..Frame::default()
    };
    // 5 atoms: stored as plain floats; 2000 atoms: normal; 300 atoms spread ±2e5 Å: the large-
    // integer path (ranges over 2^24 at precision 1000).
    for (n, spread, prec) in [
        (5, 10.0, 1000.0),
        (2000, 30.0, 1000.0),
        (300, 2.0e5, 1000.0),
        (500, 8.0, 100.0),
    ] {
        let f = mk(n, spread);
        let bytes = xtc::write(&[f.clone(), f.clone()], prec).unwrap();
        let back = xtc::read(&bytes, p).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!((back[1].time, back[1].step), (Some(1.5), Some(7)));
        let tol = if n <= 9 {
            1e-5
        } else {
            10.0 / prec * 0.5 + spread * 1e-6
        };
        for (a, b) in back[0].positions.iter().zip(&f.positions) {
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() <= tol, "n={n}: {a:?} vs {b:?}");
            }
        }
    }
}
