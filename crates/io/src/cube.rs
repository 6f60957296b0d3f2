//! Gaussian cube reader: volumetric values plus the molecule they belong to.
//!
//! Header: two comment lines; atom count and origin (optionally a values-per-voxel count);
//! three lines of voxel count and step vector (a positive count means bohr, a negative one Å);
//! one line per atom (Z, nuclear charge, x, y, z). A negative atom count announces an orbital
//! line (number of orbitals, then their ids) after the atoms. Values run with the last index
//! fastest and, with several orbitals/values, interleaved per voxel; each becomes one
//! [`Volume`] (x-fastest, Å) in [`CubeFile::volumes`].

use std::path::Path;

use ferromol_data::{Element, Structure, Volume, VolumeStats};

use crate::molcommon::{capped, parse_f32, parse_i64, text_of, AtomIn, HierarchyBuilder, Lines};
use crate::{IoError, Result};

/// One bohr in Å (CODATA 2018).
pub const BOHR_IN_ANGSTROM: f32 = 0.529_177_2;

/// A parsed cube file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CubeFile {
    /// The two comment lines.
    pub comments: [String; 2],
    /// The molecule (one residue), positions in Å.
    pub structure: Structure,
    /// Nuclear charge column per atom (often equal to Z, differs with pseudopotentials).
    pub nuclear_charges: Vec<f32>,
    /// Orbital ids from the orbital line (empty for a plain density cube).
    pub orbital_ids: Vec<i64>,
    /// One volume per orbital / value per voxel.
    pub volumes: Vec<Volume>,
}

fn numbers<'a>(l: &'a str, n: usize, path: &Path, line: u64, what: &str) -> Result<Vec<&'a str>> {
    let f: Vec<&str> = l.split_ascii_whitespace().collect();
    if f.len() < n {
        return Err(IoError::at_line(
            path,
            line,
            format!("{what} line needs {n} numbers, has {}", f.len()),
        ));
    }
    Ok(f)
}

/// Reads a Gaussian cube file.
pub fn read(bytes: &[u8], path: &Path) -> Result<CubeFile> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    let mut next = |what: &str| -> Result<(&str, u64)> {
        match lines.next() {
            Some(l) => Ok((l, lines.line)),
            None => Err(IoError::at_line(
                path,
                lines.line + 1,
                format!("file ends before the {what}"),
            )),
        }
    };
    let mut out = CubeFile::default();
    out.comments[0] = next("first comment line")?.0.trim().to_string();
    out.comments[1] = next("second comment line")?.0.trim().to_string();
    let (l, ln) = next("atom count line")?;
    let f = numbers(l, 4, path, ln, "atom count/origin")?;
    let natoms_signed = parse_i64(f[0], path, ln, "atom count")?;
    let has_mo = natoms_signed < 0;
    let natoms = natoms_signed.unsigned_abs() as usize;
    let mut origin = [0f32; 3];
    for k in 0..3 {
        origin[k] = parse_f32(f[1 + k], path, ln, "origin")?;
    }
    let nval = match f.get(4) {
        Some(s) => parse_i64(s, path, ln, "values per voxel")?.max(1) as usize,
        None => 1,
    };
    let mut dims = [0usize; 3];
    let mut axes = [[0f32; 3]; 3];
    let mut bohr = true;
    for k in 0..3 {
        let (l, ln) = next("voxel axis lines")?;
        let f = numbers(l, 4, path, ln, "voxel axis")?;
        let n = parse_i64(f[0], path, ln, "voxel count")?;
        if n == 0 {
            return Err(IoError::at_line(path, ln, "voxel count is 0"));
        }
        if k == 0 {
            bohr = n > 0;
        }
        dims[k] = n.unsigned_abs() as usize;
        for c in 0..3 {
            axes[k][c] = parse_f32(f[1 + c], path, ln, "voxel step")?;
        }
    }
    let scale = if bohr { BOHR_IN_ANGSTROM } else { 1.0 };
    origin = origin.map(|v| v * scale);
    axes = axes.map(|a| a.map(|v| v * scale));
    let mut b = HierarchyBuilder::new(capped(natoms, text.len(), 20));
    for i in 0..natoms {
        let (l, ln) = next("atom lines")?;
        let f = numbers(l, 5, path, ln, "atom")?;
        let z = parse_i64(f[0], path, ln, "atomic number")?;
        let q = parse_f32(f[1], path, ln, "nuclear charge")?;
        let mut p = [0f32; 3];
        for c in 0..3 {
            p[c] = parse_f32(f[2 + c], path, ln, "atom coordinate")? * scale;
        }
        let element = u32::try_from(z)
            .ok()
            .and_then(Element::from_number)
            .unwrap_or(Element::UNKNOWN);
        b.push(AtomIn {
            name: element.symbol(),
            element,
            position: p,
            formal_charge: 0,
            serial: i as i64 + 1,
            res_name: "UNL",
            res_seq: 1,
            icode: ' ',
            chain: "A",
            segment: "",
        });
        out.nuclear_charges.push(q);
    }
    out.structure = b.finish();
    if out.structure.models.number.is_empty() {
        out.structure.models.number.push(1);
        out.structure.models.chains.push(0..0);
    }
    out.structure.title = out.comments[0].clone();
    // Values: tokens of all remaining lines; the orbital header is the first tokens of them.
    let first_data_line = lines.line + 1;
    let rest = lines.rest();
    let mut toks = rest.split_ascii_whitespace();
    let mut per_voxel = nval;
    if has_mo {
        let nmo = toks
            .next()
            .ok_or_else(|| IoError::at_line(path, first_data_line, "missing orbital line"))?;
        let nmo = parse_i64(nmo, path, first_data_line, "orbital count")?;
        if nmo < 1 || nmo as usize > rest.len() {
            return Err(IoError::at_line(
                path,
                first_data_line,
                format!("bad orbital count {nmo}"),
            ));
        }
        for _ in 0..nmo {
            let t = toks.next().ok_or_else(|| {
                IoError::at_line(path, first_data_line, "orbital line ends early")
            })?;
            out.orbital_ids
                .push(parse_i64(t, path, first_data_line, "orbital id")?);
        }
        per_voxel = nmo as usize * nval;
    }
    let n = dims[0]
        .checked_mul(dims[1])
        .and_then(|v| v.checked_mul(dims[2]))
        .and_then(|v| v.checked_mul(per_voxel))
        .ok_or_else(|| IoError::at_line(path, 3, "grid size overflows"))?;
    let voxels = n / per_voxel;
    if n > rest.len() / 2 + 1 {
        return Err(IoError::at_line(
            path,
            first_data_line,
            format!("the grid needs {n} values, the file is too short for them"),
        ));
    }
    let mut data: Vec<Vec<f32>> = (0..per_voxel).map(|_| vec![0f32; voxels]).collect();
    let [nx, ny, nz] = dims;
    let mut read = 0usize;
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let dst = i + nx * (j + ny * k);
                for d in data.iter_mut() {
                    let t = toks.next().ok_or_else(|| {
                        IoError::at_line(
                            path,
                            first_data_line + line_of(rest, None),
                            format!("file ends after {read} of {n} values"),
                        )
                    })?;
                    d[dst] = t.parse::<f32>().map_err(|_| {
                        let off = t.as_ptr() as usize - rest.as_ptr() as usize;
                        IoError::at_line(
                            path,
                            first_data_line + line_of(rest, Some(off)),
                            format!("bad value {:?}", t.chars().take(30).collect::<String>()),
                        )
                    })?;
                    read += 1;
                }
            }
        }
    }
    out.volumes = data
        .into_iter()
        .map(|data| {
            let stats = VolumeStats::of(&data);
            Volume {
                dims,
                data,
                origin,
                axes,
                cell: None,
                stats,
            }
        })
        .collect();
    Ok(out)
}

/// 0-based line (within `rest`) of a byte offset, or of the end when `None`.
fn line_of(rest: &str, off: Option<usize>) -> u64 {
    let end = off.unwrap_or(rest.len()).min(rest.len());
    memchr::memchr_iter(b'\n', &rest.as_bytes()[..end]).count() as u64
}
