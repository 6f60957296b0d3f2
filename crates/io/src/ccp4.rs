//! CCP4 / MRC (MRC2014) density map reader.
//!
//! Supports modes 0 (int8), 1 (int16), 2 (float32), 6 (uint16) and 12 (float16). Sections are
//! reordered from the file's MAPC/MAPR/MAPS axis order to x-fastest; the extended header
//! (NSYMBT bytes) is skipped; byte order comes from the machine stamp (with a plausibility check
//! when the stamp is missing). The origin follows gemmi/Chimera: the MRC2014 ORIGIN field (Å)
//! when it is non-zero, otherwise the start indices (NCSTART…) times the voxel steps.
//! [`write`] writes a volume as an MRC2014 float map.

use std::path::Path;

use ferromol_data::{cell_vectors, UnitCell, Volume, VolumeStats};

use crate::{IoError, Result};

const HEADER: usize = 1024;

/// Header fields of a CCP4/MRC map beyond what [`Volume`] holds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ccp4Header {
    /// Data mode (0, 1, 2, 6, 12).
    pub mode: i32,
    /// NC, NR, NS: grid size in file order (columns, rows, sections).
    pub file_dims: [usize; 3],
    /// NCSTART, NRSTART, NSSTART in file order.
    pub start: [i32; 3],
    /// NX, NY, NZ: sampling intervals along the cell axes.
    pub sampling: [i32; 3],
    /// MAPC, MAPR, MAPS: which axis (1 = x, 2 = y, 3 = z) columns, rows and sections run along.
    pub axis_order: [i32; 3],
    /// DMIN, DMAX, DMEAN as the header states them.
    pub dmin: f32,
    /// Header maximum.
    pub dmax: f32,
    /// Header mean.
    pub dmean: f32,
    /// Header RMS deviation.
    pub rms: f32,
    /// Space group number (ISPG; 0 or 1 for EM maps).
    pub ispg: i32,
    /// Extended header length in bytes (NSYMBT).
    pub nsymbt: usize,
    /// MRC2014 extended header type (EXTTYP), e.g. `CCP4`, `FEI1`, empty when unset.
    pub ext_type: String,
    /// MRC2014 format version (NVERSION, e.g. 20140), 0 when unset.
    pub nversion: i32,
    /// ORIGIN field in Å.
    pub origin: [f32; 3],
    /// Whether the file was little-endian.
    pub little_endian: bool,
    /// Label lines (up to NLABL of 10).
    pub labels: Vec<String>,
}

/// A CCP4/MRC map: the volume (x fastest) and its header.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ccp4Map {
    /// The grid, in Å.
    pub volume: Volume,
    /// Header fields.
    pub header: Ccp4Header,
}

struct Words<'a> {
    b: &'a [u8],
    le: bool,
}

impl Words<'_> {
    fn raw(&self, word: usize) -> [u8; 4] {
        let o = word * 4;
        [self.b[o], self.b[o + 1], self.b[o + 2], self.b[o + 3]]
    }
    fn i(&self, word: usize) -> i32 {
        let r = self.raw(word);
        if self.le {
            i32::from_le_bytes(r)
        } else {
            i32::from_be_bytes(r)
        }
    }
    fn f(&self, word: usize) -> f32 {
        let r = self.raw(word);
        if self.le {
            f32::from_le_bytes(r)
        } else {
            f32::from_be_bytes(r)
        }
    }
}

fn plausible(w: &Words<'_>) -> bool {
    let mode = w.i(3);
    (0..=16).contains(&mode) && (0..3).all(|k| (1..1 << 24).contains(&w.i(k)))
}

fn half_to_f32(h: u16) -> f32 {
    let sign = ((h >> 15) as u32) << 31;
    let exp = ((h >> 10) & 0x1f) as u32;
    let man = (h & 0x3ff) as u32;
    let bits = match (exp, man) {
        (0, 0) => sign,
        (0, m) => {
            // Subnormal: normalise the mantissa.
            let shift = m.leading_zeros() - 21;
            let m = (m << shift) & 0x3ff;
            sign | ((127 - 15 + 1 - shift) << 23) | (m << 13)
        }
        (0x1f, m) => sign | 0x7f80_0000 | (m << 13),
        (e, m) => sign | ((e + 127 - 15) << 23) | (m << 13),
    };
    f32::from_bits(bits)
}

/// Reads a CCP4/MRC map.
pub fn read(bytes: &[u8], path: &Path) -> Result<Ccp4Map> {
    if bytes.len() < HEADER {
        return Err(IoError::at_byte(
            path,
            bytes.len() as u64,
            format!(
                "file has {} bytes, a CCP4/MRC header needs {HEADER}",
                bytes.len()
            ),
        ));
    }
    let stamp = bytes[212];
    let le = match stamp {
        0x44 | 0x41 | 0x04 => true,
        0x11 => false,
        _ => {
            plausible(&Words { b: bytes, le: true })
                || !plausible(&Words {
                    b: bytes,
                    le: false,
                })
        }
    };
    let w = Words { b: bytes, le };
    let mut h = Ccp4Header {
        little_endian: le,
        mode: w.i(3),
        ..Default::default()
    };
    for k in 0..3 {
        let n = w.i(k);
        if n < 1 {
            return Err(IoError::at_byte(
                path,
                k as u64 * 4,
                format!("grid size {n} is not positive"),
            ));
        }
        h.file_dims[k] = n as usize;
        h.start[k] = w.i(4 + k);
        h.sampling[k] = w.i(7 + k);
        h.axis_order[k] = w.i(16 + k);
        h.origin[k] = w.f(49 + k);
    }
    let lengths = [w.f(10), w.f(11), w.f(12)];
    let mut angles = [w.f(13), w.f(14), w.f(15)];
    h.dmin = w.f(19);
    h.dmax = w.f(20);
    h.dmean = w.f(21);
    h.ispg = w.i(22);
    let nsymbt = w.i(23);
    if nsymbt < 0 {
        return Err(IoError::at_byte(
            path,
            92,
            format!("negative extended header size {nsymbt}"),
        ));
    }
    h.nsymbt = nsymbt as usize;
    h.ext_type = String::from_utf8_lossy(&bytes[104..108])
        .trim_matches(|c: char| c == '\0' || c == ' ')
        .to_string();
    h.nversion = w.i(27);
    h.rms = w.f(54);
    if &bytes[208..212] != b"MAP " && &bytes[208..211] != b"MAP" {
        // Very old CCP4 files lack the MAP tag; accept them only if the header looks sane.
        if !plausible(&w) {
            return Err(IoError::at_byte(
                path,
                208,
                "not a CCP4/MRC map (no MAP tag)",
            ));
        }
    }
    let nlabl = w.i(55).clamp(0, 10) as usize;
    for k in 0..nlabl {
        let o = 224 + 80 * k;
        let t = String::from_utf8_lossy(&bytes[o..o + 80]);
        h.labels.push(t.trim_end_matches(['\0', ' ']).to_string());
    }
    if h.axis_order == [0, 0, 0] {
        h.axis_order = [1, 2, 3];
    }
    let mut ord = h.axis_order;
    ord.sort_unstable();
    if ord != [1, 2, 3] {
        return Err(IoError::at_byte(
            path,
            64,
            format!(
                "MAPC/MAPR/MAPS {:?} is not a permutation of 1 2 3",
                h.axis_order
            ),
        ));
    }
    let elem = match h.mode {
        0 => 1,
        1 | 6 | 12 => 2,
        2 => 4,
        m => {
            return Err(IoError::at_byte(
                path,
                12,
                format!("unsupported CCP4/MRC mode {m} (supported: 0, 1, 2, 6, 12)"),
            ))
        }
    };
    let [nc, nr, ns] = h.file_dims;
    let count = nc
        .checked_mul(nr)
        .and_then(|v| v.checked_mul(ns))
        .ok_or_else(|| IoError::at_byte(path, 0, "grid size overflows"))?;
    let start = HEADER
        .checked_add(h.nsymbt)
        .ok_or_else(|| IoError::at_byte(path, 92, "extended header size overflows"))?;
    let need = count.checked_mul(elem).and_then(|v| v.checked_add(start));
    match need {
        Some(n) if n <= bytes.len() => {}
        _ => {
            return Err(IoError::at_byte(
                path,
                bytes.len() as u64,
                format!(
                    "file ends early: {nc}x{nr}x{ns} mode {} data after {start} header bytes needs more than the {} bytes present",
                    h.mode,
                    bytes.len()
                ),
            ))
        }
    }
    let raw = &bytes[start..start + count * elem];
    let mut values: Vec<f32> = Vec::with_capacity(count);
    match h.mode {
        0 => values.extend(raw.iter().map(|&b| b as i8 as f32)),
        1 => values.extend(raw.chunks_exact(2).map(|c| {
            let a = [c[0], c[1]];
            (if le {
                i16::from_le_bytes(a)
            } else {
                i16::from_be_bytes(a)
            }) as f32
        })),
        6 => values.extend(raw.chunks_exact(2).map(|c| {
            let a = [c[0], c[1]];
            (if le {
                u16::from_le_bytes(a)
            } else {
                u16::from_be_bytes(a)
            }) as f32
        })),
        12 => values.extend(raw.chunks_exact(2).map(|c| {
            let a = [c[0], c[1]];
            half_to_f32(if le {
                u16::from_le_bytes(a)
            } else {
                u16::from_be_bytes(a)
            })
        })),
        _ => values.extend(raw.chunks_exact(4).map(|c| {
            let a = [c[0], c[1], c[2], c[3]];
            if le {
                f32::from_le_bytes(a)
            } else {
                f32::from_be_bytes(a)
            }
        })),
    }
    // Reorder columns/rows/sections into x/y/z.
    let ax = h.axis_order.map(|a| a as usize - 1);
    let mut dims = [0usize; 3];
    for k in 0..3 {
        dims[ax[k]] = h.file_dims[k];
    }
    let data = if ax == [0, 1, 2] {
        values
    } else {
        let mut out = vec![0.0f32; count];
        let mut stride = [0usize; 3];
        let xyz_stride = [1, dims[0], dims[0] * dims[1]];
        for k in 0..3 {
            stride[k] = xyz_stride[ax[k]];
        }
        let mut n = 0;
        for s in 0..ns {
            for r in 0..nr {
                let base = s * stride[2] + r * stride[1];
                for c in 0..nc {
                    out[base + c * stride[0]] = values[n];
                    n += 1;
                }
            }
        }
        out
    };
    // Voxel steps from the cell and sampling; degenerate cells fall back to 1 Å voxels.
    if angles.iter().any(|a| !(*a > 0.0 && *a < 180.0)) {
        angles = [90.0; 3];
    }
    let cell_ok = lengths.iter().all(|l| l.is_finite() && *l > 0.0);
    let vecs = if cell_ok {
        cell_vectors(lengths, angles)
    } else {
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    };
    let mut axes = [[0.0f32; 3]; 3];
    for k in 0..3 {
        let n = if h.sampling[k] > 0 {
            h.sampling[k] as f32
        } else if cell_ok {
            dims[k] as f32
        } else {
            1.0
        };
        for c in 0..3 {
            axes[k][c] = vecs[k][c] / n;
        }
    }
    let mut start_xyz = [0f32; 3];
    for k in 0..3 {
        start_xyz[ax[k]] = h.start[k] as f32;
    }
    let origin = if h.origin.iter().any(|v| *v != 0.0 && v.is_finite()) {
        h.origin
    } else {
        let mut o = [0f32; 3];
        for (c, o) in o.iter_mut().enumerate() {
            *o = (0..3).map(|k| start_xyz[k] * axes[k][c]).sum();
        }
        o
    };
    let stats = VolumeStats::of(&data);
    let volume = Volume {
        dims,
        data,
        origin,
        axes,
        cell: cell_ok.then(|| UnitCell {
            lengths,
            angles,
            space_group: String::new(),
        }),
        stats,
    };
    Ok(Ccp4Map { volume, header: h })
}

/// Writes a volume as a little-endian MRC2014 mode-2 map with axis order x, y, z.
///
/// The cell is the grid extent (sampling = grid size) with angles taken from the voxel axes, and
/// the origin goes to the ORIGIN field with zero start indices, as EM software writes it. Axes
/// that are not in the crystallographic orientation (a along x, b in the xy plane) cannot be
/// expressed in the format and come back rotated into it.
pub fn write(v: &Volume) -> Vec<u8> {
    let mut b = vec![0u8; HEADER];
    let put_i =
        |b: &mut Vec<u8>, w: usize, x: i32| b[w * 4..w * 4 + 4].copy_from_slice(&x.to_le_bytes());
    let put_f =
        |b: &mut Vec<u8>, w: usize, x: f32| b[w * 4..w * 4 + 4].copy_from_slice(&x.to_le_bytes());
    let len = |a: &[f32; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let l = [len(&v.axes[0]), len(&v.axes[1]), len(&v.axes[2])];
    let angle = |i: usize, j: usize| {
        let d: f32 = (0..3).map(|c| v.axes[i][c] * v.axes[j][c]).sum();
        if l[i] == 0.0 || l[j] == 0.0 {
            90.0
        } else {
            let cos = (d / (l[i] * l[j])).clamp(-1.0, 1.0);
            if cos.abs() < 1e-7 {
                90.0
            } else {
                cos.acos().to_degrees()
            }
        }
    };
    #[allow(clippy::needless_range_loop)]
    for k in 0..3 {
        put_i(&mut b, k, v.dims[k] as i32);
        put_i(&mut b, 7 + k, v.dims[k] as i32);
        put_f(&mut b, 10 + k, l[k] * v.dims[k] as f32);
        put_i(&mut b, 16 + k, k as i32 + 1);
        put_f(&mut b, 49 + k, v.origin[k]);
    }
    put_f(&mut b, 13, angle(1, 2));
    put_f(&mut b, 14, angle(0, 2));
    put_f(&mut b, 15, angle(0, 1));
    put_i(&mut b, 3, 2);
    let st = VolumeStats::of(&v.data);
    put_f(&mut b, 19, st.min);
    put_f(&mut b, 20, st.max);
    put_f(&mut b, 21, st.mean);
    put_i(&mut b, 22, 1);
    b[104..108].copy_from_slice(b"MRCO");
    put_i(&mut b, 27, 20140);
    b[208..212].copy_from_slice(b"MAP ");
    b[212..216].copy_from_slice(&[0x44, 0x44, 0, 0]);
    put_f(&mut b, 54, st.rms);
    put_i(&mut b, 55, 1);
    let label = b"written by ferromol";
    b[224..224 + label.len()].copy_from_slice(label);
    b.reserve(v.data.len() * 4);
    for x in &v.data {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b
}

#[cfg(test)]
mod tests {
    #[test]
    fn half_floats() {
        use super::half_to_f32;
        assert_eq!(half_to_f32(0x3c00), 1.0);
        assert_eq!(half_to_f32(0xc000), -2.0);
        assert_eq!(half_to_f32(0x0001), 2f32.powi(-24));
        assert!(half_to_f32(0x7c00).is_infinite());
    }
}
