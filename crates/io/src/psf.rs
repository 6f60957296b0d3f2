//! CHARMM / NAMD / X-PLOR protein structure file (PSF) reader, standard and `EXT` layouts.
//!
//! Reads the title, `!NATOM` and `!NBOND` sections (angles and beyond are skipped). Atom lines
//! are read with CHARMM's fixed columns when their separator columns are blank (so an empty
//! segment id works), as MDAnalysis does, and split on whitespace otherwise or when the header
//! says `NAMD` (VMD/NAMD write fields wider than CHARMM's columns). Segment ids become
//! chains (label, author and segment), elements are guessed from the atom name and mass.
//! Also defines [`Topology`], the result type of every topology reader (PSF, prmtop, LAMMPS data).

use std::path::Path;

use ferromol_data::{BondOrder, Structure};

use crate::molcommon::{
    capped, fields, guess_element, parse_count, parse_f32, parse_i64, push_bond, text_of, AtomIn,
    HierarchyBuilder, Lines,
};
use crate::{IoError, Result};

/// A structure plus the force-field columns topology files carry and `Structure` has no room for.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Topology {
    /// Atoms, residues, chains (segments) and bonds; positions are zero (topologies have none)
    /// unless the format carries them (LAMMPS data).
    pub structure: Structure,
    /// Partial charge per atom in e.
    pub charges: Vec<f32>,
    /// Mass per atom in amu.
    pub masses: Vec<f32>,
    /// Force-field atom type per atom (`CT1`, `HC`, LAMMPS type number…).
    pub atom_types: Vec<String>,
}

/// Splits a PSF residue id such as `12` or `12A` into number and insertion code.
fn resid_of(s: &str, path: &Path, line: u64) -> Result<(i32, char)> {
    let s = s.trim();
    let digits = s
        .char_indices()
        .take_while(|(i, c)| c.is_ascii_digit() || (*i == 0 && (*c == '-' || *c == '+')))
        .map(|(i, c)| i + c.len_utf8())
        .last()
        .unwrap_or(0);
    let n = parse_i64(&s[..digits], path, line, "residue id")?;
    let icode = s[digits..].chars().next().unwrap_or(' ');
    Ok((n.clamp(i32::MIN as i64, i32::MAX as i64) as i32, icode))
}

struct AtomLine<'a> {
    seg: &'a str,
    resid: &'a str,
    resname: &'a str,
    name: &'a str,
    atype: &'a str,
    charge: &'a str,
    mass: &'a str,
}

/// CHARMM's fixed columns for id, segment, residue id, residue name and atom name (standard:
/// I8,1X,A4,1X,A4,1X,A4,1X,A4; EXT: I10,1X,A8,1X,A8,1X,A8,1X,A8), then type, charge and mass
/// split on whitespace (the type is I4 or A4/A6 depending on XPLOR, never blank). Returns `None`
/// when the separator columns are not blank, i.e. the line was not written with these widths.
fn fixed(l: &str, ext: bool) -> Option<AtomLine<'_>> {
    let (w_id, w) = if ext { (10, 8) } else { (8, 4) };
    let b = l.as_bytes();
    let seps = [
        w_id,
        w_id + 1 + w,
        w_id + 2 + 2 * w,
        w_id + 3 + 3 * w,
        w_id + 4 + 4 * w,
    ];
    if !l.is_ascii() || b.len() <= seps[4] || seps.iter().any(|&k| b[k] != b' ') {
        return None;
    }
    let col = |k: usize| l[seps[k] + 1..seps[k] + 1 + w].trim();
    let (f, nf) = fields::<3>(&l[seps[4]..]);
    if nf < 3 || f[1].parse::<f32>().is_err() || f[2].parse::<f32>().is_err() {
        return None;
    }
    if l[..w_id].trim().parse::<i64>().is_err() {
        return None;
    }
    Some(AtomLine {
        seg: col(0),
        resid: col(1),
        resname: col(2),
        name: col(3),
        atype: f[0],
        charge: f[1],
        mass: f[2],
    })
}

/// Finds the next section header `<count> !<NAME>` and returns (count, name).
fn next_section<'a>(lines: &mut Lines<'a>, path: &Path) -> Result<Option<(usize, &'a str)>> {
    for l in lines.by_ref() {
        if let Some(bang) = l.find('!') {
            let name = l[bang + 1..].split([':', ' ']).next().unwrap_or("");
            let count = l[..bang].split_whitespace().next().unwrap_or("");
            return Ok(Some((
                parse_count(count, path, 0, "section count")
                    .map_err(|e| IoError::at_line(path, lines.line, e.message))?,
                name,
            )));
        }
    }
    Ok(None)
}

/// Reads a PSF file.
pub fn read(bytes: &[u8], path: &Path) -> Result<Topology> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    let head = lines
        .next()
        .ok_or_else(|| IoError::whole(path, "empty file, expected a PSF header"))?;
    if !head.trim_start().starts_with("PSF") {
        return Err(IoError::at_line(path, 1, "not a PSF file (no PSF header)"));
    }
    let ext = head.split_whitespace().any(|w| w == "EXT");
    let namd = head.split_whitespace().any(|w| w == "NAMD");
    let mut top = Topology::default();
    let mut natom = None;
    let mut title = String::new();
    while let Some((count, name)) = next_section(&mut lines, path)? {
        match name {
            "NTITLE" => {
                for _ in 0..count {
                    let Some(l) = lines.next() else { break };
                    let t = l.trim_start_matches(['*', ' ']).trim();
                    if title.is_empty() && !t.is_empty() {
                        title = t.strip_prefix("REMARKS").unwrap_or(t).trim().to_string();
                    }
                }
            }
            "NATOM" => {
                read_atoms(&mut lines, count, (ext, namd), path, &mut top)?;
                natom = Some(count);
            }
            "NBOND" => {
                let n = natom
                    .ok_or_else(|| IoError::at_line(path, lines.line, "!NBOND before !NATOM"))?;
                read_bonds(&mut lines, count, n, path, &mut top.structure)?;
                break;
            }
            _ => {}
        }
    }
    if natom.is_none() {
        return Err(IoError::whole(path, "no !NATOM section"));
    }
    let s = &mut top.structure;
    s.title = title;
    if s.models.number.is_empty() {
        s.models.number.push(1);
        s.models.chains.push(0..0);
    }
    Ok(top)
}

fn read_atoms(
    lines: &mut Lines<'_>,
    count: usize,
    (ext, namd): (bool, bool),
    path: &Path,
    top: &mut Topology,
) -> Result<()> {
    let cap = capped(count, lines.rest().len(), 40);
    let mut b = HierarchyBuilder::new(cap);
    top.charges.reserve(cap);
    top.masses.reserve(cap);
    top.atom_types.reserve(cap);
    for i in 0..count {
        let l = lines.next().ok_or_else(|| {
            IoError::at_line(
                path,
                lines.line + 1,
                format!("file ends after {i} of {count} atoms"),
            )
        })?;
        let ln = lines.line;
        let split = || {
            let (f, nf) = fields::<8>(l);
            (nf >= 8).then_some(AtomLine {
                seg: f[1],
                resid: f[2],
                resname: f[3],
                name: f[4],
                atype: f[5],
                charge: f[6],
                mass: f[7],
            })
        };
        // NAMD/VMD files may have fields wider than CHARMM's columns: split those on whitespace.
        let a = if namd {
            split()
        } else {
            fixed(l, ext).or_else(split)
        };
        let a = a.ok_or_else(|| IoError::at_line(path, ln, "atom line has fewer than 8 fields"))?;
        let serial = parse_i64(
            l.split_ascii_whitespace().next().unwrap_or(""),
            path,
            ln,
            "atom id",
        )?;
        let (seq, icode) = resid_of(a.resid, path, ln)?;
        let charge = parse_f32(a.charge, path, ln, "charge")?;
        let mass = parse_f32(a.mass, path, ln, "mass")?;
        b.push(AtomIn {
            name: a.name,
            element: guess_element(a.name, Some(mass)),
            position: [0.0; 3],
            formal_charge: 0,
            serial,
            res_name: a.resname,
            res_seq: seq,
            icode,
            chain: a.seg,
            segment: a.seg,
        });
        top.charges.push(charge);
        top.masses.push(mass);
        top.atom_types.push(a.atype.to_string());
    }
    top.structure = b.finish();
    Ok(())
}

fn read_bonds(
    lines: &mut Lines<'_>,
    count: usize,
    natom: usize,
    path: &Path,
    s: &mut Structure,
) -> Result<()> {
    s.bonds.reserve(capped(count, lines.rest().len(), 16));
    let mut pending: Option<u32> = None;
    let mut done = 0;
    while done < count {
        let l = lines.next().ok_or_else(|| {
            IoError::at_line(
                path,
                lines.line + 1,
                format!("file ends after {done} of {count} bonds"),
            )
        })?;
        let ln = lines.line;
        if l.contains('!') {
            return Err(IoError::at_line(
                path,
                ln,
                format!("section ends after {done} of {count} bonds"),
            ));
        }
        for t in l.split_ascii_whitespace() {
            let v = parse_i64(t, path, ln, "bond atom")?;
            if v < 1 || v as usize > natom {
                return Err(IoError::at_line(
                    path,
                    ln,
                    format!("bond names atom {v}, the file has {natom}"),
                ));
            }
            let v = v as u32 - 1;
            match pending.take() {
                None => pending = Some(v),
                Some(a) => {
                    push_bond(&mut s.bonds, a, v, BondOrder::Unknown);
                    done += 1;
                    if done == count {
                        break;
                    }
                }
            }
        }
    }
    s.bonds_from_file = true;
    Ok(())
}
