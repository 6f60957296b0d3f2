//! GROMACS GRO coordinate files: fixed columns whose coordinate width follows the spacing of
//! the decimal points (as GROMACS reads them), optional velocities, rectangular or triclinic
//! box, several frames per file.

use crate::{IoError, Result};
use ferromol_data::{Element, Frame, SimBox, Structure, Trajectory};
use std::fmt::Write as _;
use std::path::Path;

/// A GRO file: the topology and coordinates of its first frame, plus all its frames.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GroFile {
    /// Atoms and residues of the first frame (positions in Å).
    pub structure: Structure,
    /// Every frame (positions, velocities, box, time from the title's `t=` when present).
    pub trajectory: Trajectory,
}

/// Lines of a byte buffer with their 1-based numbers; trailing `\r` removed.
struct Lines<'a> {
    data: &'a [u8],
    pos: usize,
    line: u64,
}

impl<'a> Lines<'a> {
    fn next(&mut self) -> Option<&'a [u8]> {
        if self.pos >= self.data.len() {
            return None;
        }
        let rest = &self.data[self.pos..];
        let end = memchr::memchr(b'\n', rest).unwrap_or(rest.len());
        self.pos += (end + 1).min(rest.len());
        self.line += 1;
        let mut l = &rest[..end];
        if l.last() == Some(&b'\r') {
            l = &l[..l.len() - 1];
        }
        Some(l)
    }

    /// Whether only blank lines remain.
    fn at_end(&self) -> bool {
        self.data[self.pos.min(self.data.len())..]
            .iter()
            .all(u8::is_ascii_whitespace)
    }
}

/// Parses a decimal number such as `-12.345` from a fixed-width field, by hand for speed.
fn parse_f64(field: &[u8]) -> Option<f64> {
    let s = field.trim_ascii();
    let (neg, digits) = match s.first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    let mut int: u64 = 0;
    let mut frac: u64 = 0;
    let mut scale = 1u64;
    let mut seen_dot = false;
    let mut any = false;
    for &c in digits {
        match c {
            b'0'..=b'9' if !seen_dot => {
                int = int.checked_mul(10)?.checked_add(u64::from(c - b'0'))?;
                any = true;
            }
            b'0'..=b'9' => {
                if scale < 1_000_000_000_000 {
                    frac = frac * 10 + u64::from(c - b'0');
                    scale *= 10;
                }
                any = true;
            }
            b'.' if !seen_dot => seen_dot = true,
            // Exponents and the rest: leave them to the standard parser.
            _ => return std::str::from_utf8(s).ok()?.parse().ok(),
        }
    }
    if !any {
        return None;
    }
    let v = int as f64 + frac as f64 / scale as f64;
    Some(if neg { -v } else { v })
}

fn parse_int(field: &[u8]) -> Option<i64> {
    std::str::from_utf8(field).ok()?.trim().parse().ok()
}

/// Field width of coordinates, from the distance between the first two decimal points.
fn coordinate_width(line: &[u8]) -> Option<usize> {
    let first = line.iter().skip(20).position(|&c| c == b'.')? + 20;
    let second = line[first + 1..].iter().position(|&c| c == b'.')? + first + 1;
    Some(second - first)
}

/// Guesses an element from a GRO atom name (GRO files carry none).
fn guess_element(atom: &str, residue: &str) -> Element {
    let letters = atom.trim_start_matches(|c: char| c.is_ascii_digit());
    let alpha = letters.bytes().take_while(u8::is_ascii_alphabetic).count();
    let letters = &letters[..alpha];
    // Monatomic ions are named after their element (NA, CL, MG …), often like their residue.
    if alpha >= 2
        && residue
            .trim_end_matches(['+', '-'])
            .eq_ignore_ascii_case(atom)
    {
        if let Some(e) = Element::from_symbol(&letters[..2]) {
            return e;
        }
    }
    match letters.as_bytes().first().map(u8::to_ascii_uppercase) {
        Some(b'H') => Element::H,
        Some(b'C') => Element::C,
        Some(b'N') => Element::N,
        Some(b'O') => Element::O,
        Some(_) => Element::from_symbol(&letters[..1]).unwrap_or_default(),
        None => Element::default(),
    }
}

/// Pulls `t= <time>` and `step= <n>` out of a GROMACS title line.
fn title_time_step(title: &str) -> (Option<f32>, Option<i64>) {
    let after = |key: &str| -> Option<&str> {
        let i = title.find(key)?;
        title[i + key.len()..].split_whitespace().next()
    };
    (
        after("t=").and_then(|s| s.parse().ok()),
        after("step=").and_then(|s| s.parse().ok()),
    )
}

/// Reads a GRO file (all frames).
pub fn read(bytes: &[u8], path: &Path) -> Result<GroFile> {
    let mut lines = Lines {
        data: bytes,
        pos: 0,
        line: 0,
    };
    let mut s = Structure::default();
    let mut traj = Trajectory::default();
    let mut natoms0 = None;
    while !lines.at_end() {
        let first = natoms0.is_none();
        let frame = read_frame(
            &mut lines,
            path,
            if first { Some(&mut s) } else { None },
            natoms0,
        )?;
        natoms0 = Some(frame.positions.len());
        traj.frames.push(frame);
    }
    if traj.frames.is_empty() {
        return Err(IoError::whole(path, "empty GRO file"));
    }
    s.atoms.position = traj.frames[0].positions.clone();
    if let Some(b) = traj.frames[0].sim_box {
        let (lengths, angles) = b.lengths_angles();
        s.cell = Some(ferromol_data::UnitCell {
            lengths,
            angles,
            space_group: String::new(),
        });
    }
    Ok(GroFile {
        structure: s,
        trajectory: traj,
    })
}

fn read_frame(
    lines: &mut Lines,
    path: &Path,
    mut s: Option<&mut Structure>,
    expect: Option<usize>,
) -> Result<Frame> {
    let title = String::from_utf8_lossy(lines.next().unwrap_or_default())
        .trim()
        .to_string();
    let (time, step) = title_time_step(&title);
    let count_line = lines
        .next()
        .ok_or_else(|| IoError::at_line(path, lines.line + 1, "file ends before the atom count"))?;
    // GROMACS reads the count with scanf: text after the number is ignored.
    let count_token = count_line
        .split(u8::is_ascii_whitespace)
        .find(|t| !t.is_empty())
        .unwrap_or_default();
    let n = parse_int(count_token).filter(|&n| n >= 0).ok_or_else(|| {
        IoError::at_line(
            path,
            lines.line,
            "second line of a frame must be the atom count",
        )
    })? as usize;
    if let Some(e) = expect {
        if e != n {
            return Err(IoError::at_line(
                path,
                lines.line,
                format!("frame has {n} atoms, the first frame {e}"),
            ));
        }
    }
    // Each atom line is at least 20 bytes: never reserve more than the file can hold.
    let cap = n.min((lines.data.len() - lines.pos) / 20 + 1);
    let mut positions = Vec::with_capacity(cap);
    let mut velocities: Option<Vec<[f32; 3]>> = None;
    let mut width = 8;
    if let Some(s) = s.as_deref_mut() {
        s.title = title;
        s.atoms.name.reserve(cap);
    }
    let mut res_key: Option<(&[u8], &[u8])> = None;
    for i in 0..n {
        let l = lines.next().ok_or_else(|| {
            IoError::at_line(
                path,
                lines.line + 1,
                format!("file ends after {i} of {n} atoms"),
            )
        })?;
        let ln = lines.line;
        if i == 0 {
            width = coordinate_width(l).unwrap_or(8);
            if !(4..=30).contains(&width) {
                return Err(IoError::at_line(
                    path,
                    ln,
                    format!("implausible coordinate field width {width}"),
                ));
            }
        }
        let field = |k: usize| -> Option<&[u8]> {
            let a = 20 + k * width;
            (a < l.len()).then(|| &l[a..(a + width).min(l.len())])
        };
        let mut p = [0f32; 3];
        for (k, v) in p.iter_mut().enumerate() {
            *v = (field(k).and_then(parse_f64).ok_or_else(|| {
                IoError::at_line(
                    path,
                    ln,
                    format!("bad or missing {} coordinate", ["x", "y", "z"][k]),
                )
            })? * 10.0) as f32;
        }
        positions.push(p);
        if let Some(f) = field(3) {
            if !f.trim_ascii().is_empty() {
                let mut v = [0f32; 3];
                for (k, x) in v.iter_mut().enumerate() {
                    *x = (field(3 + k)
                        .and_then(parse_f64)
                        .ok_or_else(|| IoError::at_line(path, ln, "bad velocity"))?
                        * 10.0) as f32;
                }
                if i == 0 {
                    velocities = Some(Vec::with_capacity(cap));
                }
                match &mut velocities {
                    Some(vs) if vs.len() == i => vs.push(v),
                    _ => {
                        return Err(IoError::at_line(
                            path,
                            ln,
                            "velocities given for some atoms only",
                        ))
                    }
                }
            }
        }
        if velocities.as_ref().is_some_and(|v| v.len() != i + 1) {
            return Err(IoError::at_line(
                path,
                ln,
                "velocities given for some atoms only",
            ));
        }
        if let Some(s) = s.as_deref_mut() {
            if l.len() < 20 {
                return Err(IoError::at_line(
                    path,
                    ln,
                    "atom line shorter than 20 columns",
                ));
            }
            let (resnr, resname, name, serial) = (&l[0..5], &l[5..10], &l[10..15], &l[15..20]);
            // Residue numbers wrap at 99999: a change of number or name starts a residue.
            if res_key != Some((resnr, resname)) {
                res_key = Some((resnr, resname));
                let r = &mut s.residues;
                if let Some(last) = r.atoms.last_mut() {
                    last.end = i as u32;
                }
                r.name
                    .push(String::from_utf8_lossy(resname).trim().to_string());
                r.seq_id.push(parse_int(resnr).unwrap_or(0) as i32);
                r.insertion_code.push(' ');
                r.hetero.push(false);
                r.secondary.push(Default::default());
                r.atoms.push(i as u32..i as u32 + 1);
                r.chain.push(0);
            }
            let a = &mut s.atoms;
            let name = String::from_utf8_lossy(name).trim().to_string();
            a.element.push(guess_element(
                &name,
                s.residues.name.last().map_or("", String::as_str),
            ));
            a.name.push(name);
            a.alt_loc.push(' ');
            a.occupancy.push(1.0);
            a.b_factor.push(0.0);
            a.formal_charge.push(0);
            a.serial.push(parse_int(serial).unwrap_or(i as i64 + 1));
            a.residue.push(s.residues.name.len() as u32 - 1);
        }
    }
    if let Some(s) = s {
        if let Some(last) = s.residues.atoms.last_mut() {
            last.end = n as u32;
        }
        let nres = s.residues.name.len() as u32;
        s.chains.label.push("A".into());
        s.chains.author.push("A".into());
        s.chains.entity.push(None);
        s.chains.residues.push(0..nres);
        s.chains.model.push(0);
        s.chains.segment.push(String::new());
        s.models.number.push(1);
        s.models.chains.push(0..1);
    }
    let box_line = lines
        .next()
        .ok_or_else(|| IoError::at_line(path, lines.line + 1, "file ends before the box line"))?;
    let ln = lines.line;
    let vals: Vec<f64> = box_line
        .split(u8::is_ascii_whitespace)
        .filter(|t| !t.is_empty())
        .map(|t| {
            parse_f64(t).ok_or_else(|| IoError::at_line(path, ln, "bad number in the box line"))
        })
        .collect::<Result<_>>()?;
    let v: Vec<f32> = vals.iter().map(|x| (x * 10.0) as f32).collect();
    let sim_box = match v.len() {
        3 => Some([[v[0], 0.0, 0.0], [0.0, v[1], 0.0], [0.0, 0.0, v[2]]]),
        9 => Some([[v[0], v[3], v[4]], [v[5], v[1], v[6]], [v[7], v[8], v[2]]]),
        k => {
            return Err(IoError::at_line(
                path,
                ln,
                format!("box line has {k} numbers, expected 3 or 9"),
            ))
        }
    }
    .filter(|b| b.iter().flatten().any(|&x| x != 0.0))
    .map(SimBox::from_vectors);
    Ok(Frame {
        positions,
        sim_box,
        time,
        step,
        velocities,
        forces: None,
    })
}

/// Writes a structure and frames as GRO (`%8.3f` coordinates, `%8.4f` velocities); with no frames
/// the structure's own positions are written.
pub fn write(structure: &Structure, frames: &[Frame], title: &str) -> String {
    let own;
    let frames = if frames.is_empty() {
        own = [Frame {
            positions: structure.atoms.position.clone(),
            ..Frame::default()
        }];
        &own[..]
    } else {
        frames
    };
    let mut out = String::new();
    for f in frames {
        match f.time {
            Some(t) => {
                let _ = writeln!(
                    out,
                    "{title} t= {t:.5}{}",
                    f.step.map(|s| format!(" step= {s}")).unwrap_or_default()
                );
            }
            None => {
                let _ = writeln!(out, "{title}");
            }
        }
        let _ = writeln!(out, "{:5}", f.positions.len());
        for (i, p) in f.positions.iter().enumerate() {
            let a = &structure.atoms;
            let r = a.residue.get(i).map_or(0, |&r| r as usize);
            let resnr = structure
                .residues
                .seq_id
                .get(r)
                .copied()
                .unwrap_or(1)
                .rem_euclid(100_000);
            let resname = structure.residues.name.get(r).map_or("UNK", String::as_str);
            let name = a.name.get(i).map_or("X", String::as_str);
            let serial = a
                .serial
                .get(i)
                .copied()
                .unwrap_or(i as i64 + 1)
                .rem_euclid(100_000);
            let cut = |s: &str| s.chars().take(5).collect::<String>();
            let _ = write!(
                out,
                "{resnr:5}{:<5}{:>5}{serial:5}{:8.3}{:8.3}{:8.3}",
                cut(resname),
                cut(name),
                p[0] / 10.0,
                p[1] / 10.0,
                p[2] / 10.0
            );
            if let Some(v) = f.velocities.as_ref().and_then(|v| v.get(i)) {
                let _ = write!(
                    out,
                    "{:8.4}{:8.4}{:8.4}",
                    v[0] / 10.0,
                    v[1] / 10.0,
                    v[2] / 10.0
                );
            }
            out.push('\n');
        }
        let b = f
            .sim_box
            .map_or([[0.0; 3]; 3], |b| b.vectors)
            .map(|r| r.map(|x| x / 10.0));
        let _ = write!(out, "{:10.5}{:10.5}{:10.5}", b[0][0], b[1][1], b[2][2]);
        let off = [b[0][1], b[0][2], b[1][0], b[1][2], b[2][0], b[2][1]];
        if off.iter().any(|&x| x != 0.0) {
            for x in off {
                let _ = write!(out, "{x:10.5}");
            }
        }
        out.push('\n');
    }
    out
}
