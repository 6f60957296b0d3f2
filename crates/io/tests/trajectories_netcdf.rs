//! AMBER NetCDF trajectories: the MANIFEST figures, coordinates that fit the topology's bonds,
//! and no panic on damaged files.

use ferromol_data::TrajectorySource;
use ferromol_io::netcdf::{self, AmberNetcdfReader};
use std::path::Path;

fn shared(rel: &str) -> Vec<u8> {
    let p = format!("{}/../../../shared/data/{rel}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(&p)
        .unwrap_or_else(|e| panic!("{p}: {e} (the shared data set must lie beside the repo)"))
}

#[test]
fn ace_tip3p_matches_the_manifest() {
    let bytes = shared("md/amber/ace_tip3p.nc");
    let mut r = AmberNetcdfReader::new(std::io::Cursor::new(&bytes), "ace_tip3p.nc").unwrap();
    assert_eq!((r.atom_count(), r.frame_count()), (1398, 10));
    assert_eq!(r.header().version, 2, "64-bit offset format");
    let f = r.read_frame(0).unwrap();
    let (l, a) = f.sim_box.unwrap().lengths_angles();
    for (got, want) in l.iter().zip([28.82, 28.28, 27.73]) {
        assert!((got - want).abs() < 0.01, "{l:?}");
    }
    assert!(a.iter().all(|x| (x - 90.0).abs() < 1e-3));
    let times: Vec<f32> = (0..10)
        .map(|i| r.read_frame(i).unwrap().time.unwrap())
        .collect();
    assert!(
        times.windows(2).all(|w| w[1] > w[0]),
        "times increase: {times:?}"
    );
    assert!(r.read_frame(10).is_err());
}

#[test]
fn coordinates_fit_the_prmtop_bonds_in_every_frame() {
    let top = ferromol_io::prmtop::read(&shared("md/amber/bala.prmtop"), Path::new("bala.prmtop"))
        .unwrap();
    let frames = netcdf::read(&shared("md/amber/bala.ncdf"), Path::new("bala.ncdf")).unwrap();
    assert_eq!(frames.len(), 30);
    let s = &top.structure;
    assert_eq!(frames[0].positions.len(), s.atom_count());
    for (i, f) in frames.iter().enumerate() {
        for b in &s.bonds {
            let (p, q) = (f.positions[b.a as usize], f.positions[b.b as usize]);
            let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
            // Water O–H bonds of ~0.96 Å up to C–S ~1.8 Å; a layout error would scatter atoms.
            assert!(
                (0.8..2.0).contains(&d),
                "frame {i}: bond {}-{} is {d} Å",
                b.a,
                b.b
            );
        }
    }
}

#[test]
fn damaged_files_give_errors_not_panics() {
    let bytes = shared("md/amber/ace_tip3p.nc");
    for cut in (0..bytes.len())
        .step_by(bytes.len() / 97 + 1)
        .chain([3, 8, 12, 100, 1000])
    {
        let b = &bytes[..cut];
        if let Ok(mut r) = AmberNetcdfReader::new(std::io::Cursor::new(b), "cut.nc") {
            for i in 0..r.frame_count() {
                let _ = r.read_frame(i);
            }
        }
    }
    let mut state = 0x2545f4914f6cdd1du64;
    for _ in 0..300 {
        let mut b = bytes[..bytes.len().min(8192)].to_vec();
        for _ in 0..4 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let i = (state % b.len() as u64) as usize;
            b[i] = (state >> 32) as u8;
        }
        if let Ok(mut r) = AmberNetcdfReader::new(std::io::Cursor::new(&b), "flip.nc") {
            if r.frame_count() > 0 {
                let _ = r.read_frame(0);
            }
        }
    }
    let err = AmberNetcdfReader::new(std::io::Cursor::new(&bytes[..200]), "short.nc")
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("short.nc") && err.contains("byte"), "{err}");
    let err = AmberNetcdfReader::new(std::io::Cursor::new(b"CDF\x07abcd".to_vec()), "bad.nc")
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("not a NetCDF-3 file"), "{err}");
}
