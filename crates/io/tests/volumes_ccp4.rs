//! CCP4/MRC reader against real X-ray and EM maps and synthetic headers.

mod common;
use common::*;

use std::path::Path;

use ferromol_io::ccp4;

fn check_stats(m: &ccp4::Ccp4Map) {
    let (s, h) = (&m.volume.stats, &m.header);
    assert_eq!(s.min, h.dmin);
    assert_eq!(s.max, h.dmax);
    assert!(
        close_rel(s.mean, h.dmean, 1e-5),
        "mean {} vs {}",
        s.mean,
        h.dmean
    );
    assert!(close_rel(s.rms, h.rms, 1e-5), "rms {} vs {}", s.rms, h.rms);
}

#[test]
fn xray_1jzv() {
    let b = load_shared("density/1jzv.ccp4");
    let m = ccp4::read(&b, Path::new("1jzv.ccp4")).unwrap();
    let h = &m.header;
    assert_eq!(h.file_dims, [96, 76, 70]);
    assert_eq!(h.start, [-4, -23, 102]);
    assert_eq!(h.sampling, [84, 84, 160]);
    assert_eq!(h.axis_order, [2, 1, 3]);
    assert_eq!(h.ispg, 92);
    assert_eq!(h.nsymbt, 640);
    let v = &m.volume;
    // Columns run along y, rows along x.
    assert_eq!(v.dims, [76, 96, 70]);
    let c = v.cell.as_ref().unwrap();
    assert_eq!(c.lengths, [45.8, 45.8, 89.65]);
    assert_eq!(c.angles, [90.0; 3]);
    assert!(v.is_orthogonal());
    assert!(close_rel(v.axes[0][0], 45.8 / 84.0, 1e-6));
    assert!(close_rel(v.axes[2][2], 89.65 / 160.0, 1e-6));
    assert!(close_rel(v.origin[0], -23.0 * 45.8 / 84.0, 1e-5));
    assert!(close_rel(v.origin[1], -4.0 * 45.8 / 84.0, 1e-5));
    assert!(close_rel(v.origin[2], 102.0 * 89.65 / 160.0, 1e-5));
    check_stats(&m);
    // File values 0, 1 and nc land at (0,0,0), (0,1,0) and (1,0,0).
    assert!(close_rel(v.get(0, 0, 0).unwrap(), -0.08334893, 1e-6));
    assert!(close_rel(v.get(0, 1, 0).unwrap(), -0.2764879, 1e-6));
    assert!(close_rel(v.get(1, 0, 0).unwrap(), -0.09779317, 1e-6));
}

#[test]
fn em_3001() {
    let b = load_shared("density/EMD-3001.map");
    let m = ccp4::read(&b, Path::new("EMD-3001.map")).unwrap();
    let h = &m.header;
    assert_eq!(h.file_dims, [73, 43, 25]);
    assert_eq!(h.start, [0, -21, -12]);
    assert_eq!(h.sampling, [40, 12, 72]);
    assert_eq!(h.axis_order, [3, 1, 2]);
    assert_eq!(h.nsymbt, 160);
    let v = &m.volume;
    assert_eq!(v.dims, [43, 25, 73]);
    let c = v.cell.as_ref().unwrap();
    assert!(close_rel(c.angles[1], 94.326, 1e-5));
    assert!(!v.is_orthogonal());
    // Start indices (0, -21, -12) in file order: x starts at row -21, y at section -12.
    assert!(close_rel(v.origin[0], -21.0 * 17.93 / 40.0, 1e-5));
    assert!(close_rel(v.origin[1], -12.0 * 4.71 / 12.0, 1e-5));
    assert!(v.origin[2].abs() < 1e-6);
    // Monoclinic: the c axis leans in x.
    assert!(v.axes[2][0] < 0.0);
    check_stats(&m);
    assert!(close_rel(v.get(0, 0, 1).unwrap(), 0.026947163, 1e-6));
    assert!(close_rel(v.get(1, 0, 0).unwrap(), 0.037556887, 1e-6));
}

#[test]
fn tiny_5i55() {
    let m = ccp4::read(&load("density/5i55_tiny.ccp4"), Path::new("5i55_tiny.ccp4")).unwrap();
    assert_eq!(m.header.file_dims, [8, 6, 10]);
    assert_eq!(m.header.start, [50, -8, 40]);
    assert_eq!(m.volume.dims, [6, 8, 10]);
    assert_eq!(m.volume.data.len(), 480);
    check_stats(&m);
}

/// Builds a minimal map header + data.
#[allow(clippy::needless_range_loop)]
fn synth(
    mode: i32,
    le: bool,
    dims: [i32; 3],
    order: [i32; 3],
    origin: [f32; 3],
    data: &[u8],
) -> Vec<u8> {
    let mut b = vec![0u8; 1024];
    let put_i = |b: &mut Vec<u8>, w: usize, v: i32| {
        let x = if le { v.to_le_bytes() } else { v.to_be_bytes() };
        b[w * 4..w * 4 + 4].copy_from_slice(&x);
    };
    let put_f = |b: &mut Vec<u8>, w: usize, v: f32| {
        let x = if le { v.to_le_bytes() } else { v.to_be_bytes() };
        b[w * 4..w * 4 + 4].copy_from_slice(&x);
    };
    for k in 0..3 {
        put_i(&mut b, k, dims[k]);
        put_i(&mut b, 4 + k, 0);
        put_i(&mut b, 16 + k, order[k]);
        put_f(&mut b, 49 + k, origin[k]);
    }
    // Sampling = grid size along x/y/z; 2 Å voxels.
    let mut xyz = [0; 3];
    for k in 0..3 {
        xyz[order[k] as usize - 1] = dims[k];
    }
    for k in 0..3 {
        put_i(&mut b, 7 + k, xyz[k]);
        put_f(&mut b, 10 + k, 2.0 * xyz[k] as f32);
        put_f(&mut b, 13 + k, 90.0);
    }
    put_i(&mut b, 3, mode);
    b[208..212].copy_from_slice(b"MAP ");
    b[212..214].copy_from_slice(if le { &[0x44, 0x41] } else { &[0x11, 0x11] });
    b.extend_from_slice(data);
    b
}

#[test]
fn synthetic_modes_orders_endianness() {
    // Mode 0, signed bytes.
    let m = ccp4::read(
        &synth(0, true, [2, 1, 1], [1, 2, 3], [0.0; 3], &[0xff, 7]),
        Path::new("m0"),
    )
    .unwrap();
    assert_eq!(m.volume.data, vec![-1.0, 7.0]);
    // Mode 1, big-endian int16.
    let d: Vec<u8> = [-300i16, 2].iter().flat_map(|v| v.to_be_bytes()).collect();
    let m = ccp4::read(
        &synth(1, false, [1, 2, 1], [1, 2, 3], [0.0; 3], &d),
        Path::new("m1"),
    )
    .unwrap();
    assert!(!m.header.little_endian);
    assert_eq!(m.volume.data, vec![-300.0, 2.0]);
    // Mode 6, uint16.
    let d: Vec<u8> = [65535u16, 1].iter().flat_map(|v| v.to_le_bytes()).collect();
    let m = ccp4::read(
        &synth(6, true, [2, 1, 1], [1, 2, 3], [0.0; 3], &d),
        Path::new("m6"),
    )
    .unwrap();
    assert_eq!(m.volume.data, vec![65535.0, 1.0]);
    // Mode 2 with columns along z, rows along x, sections along y, and an ORIGIN field.
    let vals: Vec<f32> = (0..24).map(|v| v as f32).collect();
    let d: Vec<u8> = vals.iter().flat_map(|v| v.to_le_bytes()).collect();
    let m = ccp4::read(
        &synth(2, true, [4, 3, 2], [3, 1, 2], [5.0, 6.0, 7.0], &d),
        Path::new("m2"),
    )
    .unwrap();
    let v = &m.volume;
    assert_eq!(v.dims, [3, 2, 4]);
    assert_eq!(v.origin, [5.0, 6.0, 7.0]);
    assert_eq!(v.axes[0], [2.0, 0.0, 0.0]);
    // File index c + 4 (r + 3 s) sits at x = r, y = s, z = c.
    for s in 0..2 {
        for r in 0..3 {
            for c in 0..4 {
                assert_eq!(v.get(r, s, c), Some((c + 4 * (r + 3 * s)) as f32));
            }
        }
    }
    assert_eq!(v.voxel_to_cartesian(1.0, 1.0, 1.0), [7.0, 8.0, 9.0]);
    // Unsupported mode and short data are errors at a byte offset.
    let e = ccp4::read(
        &synth(4, true, [1, 1, 1], [1, 2, 3], [0.0; 3], &[0; 8]),
        Path::new("m4"),
    )
    .unwrap_err();
    assert_eq!(e.location, ferromol_io::Location::Byte(12));
    let e = ccp4::read(
        &synth(2, true, [9, 9, 9], [1, 2, 3], [0.0; 3], &[0; 8]),
        Path::new("short"),
    )
    .unwrap_err();
    assert!(matches!(e.location, ferromol_io::Location::Byte(_)));
    assert!(ccp4::read(&[0u8; 100], Path::new("tiny")).is_err());
}

#[test]
fn write_round_trip() {
    let m = ccp4::read(
        &load_shared("density/EMD-3001.map"),
        Path::new("EMD-3001.map"),
    )
    .unwrap();
    let back = ccp4::read(&ccp4::write(&m.volume), Path::new("rt.map")).unwrap();
    let (a, b) = (&m.volume, &back.volume);
    assert_eq!(a.dims, b.dims);
    assert_eq!(a.data, b.data);
    assert_eq!(a.stats, b.stats);
    for k in 0..3 {
        assert!(close_rel(a.origin[k], b.origin[k], 1e-5));
        for c in 0..3 {
            assert!(
                (a.axes[k][c] - b.axes[k][c]).abs() < 1e-5,
                "{:?} vs {:?}",
                a.axes,
                b.axes
            );
        }
    }
    check_stats(&back);
    assert_eq!(back.header.nversion, 20140);
}

#[test]
fn robustness() {
    let b = load("density/5i55_tiny.ccp4");
    for cut in (0..b.len()).step_by(7) {
        let _ = ccp4::read(&b[..cut], Path::new("cut.ccp4"));
    }
    let mut x = b.clone();
    for i in (0..1100).step_by(3) {
        let old = x[i];
        for v in [0xff, 0x00, 0x7f, 0x80] {
            x[i] = v;
            let _ = ccp4::read(&x, Path::new("flip.ccp4"));
        }
        x[i] = old;
    }
}
