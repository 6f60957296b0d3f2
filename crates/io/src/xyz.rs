//! XYZ and extended XYZ (ASE/QUIP `Lattice=`, `Properties=`, `pbc=`) reader and writer.
//!
//! A file is a sequence of frames: an atom count line, a comment line, then one line per atom.
//! [`read`] returns the first frame as a [`Structure`] (one model, one chain, one residue) plus
//! the positions of every frame (frame 0 included) in [`XyzFile::frames`]. All frames must have
//! the same atom count, as trajectory readers (MDAnalysis, mdtraj) require.

use std::fmt::Write as _;
use std::path::Path;

use ferromol_data::{Element, Structure};

use crate::molcommon::{
    capped, guess_element, parse_count, parse_f32, parse_f64, text_of, AtomIn, HierarchyBuilder,
    Lines,
};
use crate::{IoError, Result};

/// Values of one per-atom extended-XYZ property, flattened atom-major (`cols` values per atom).
#[derive(Debug, Clone, PartialEq)]
pub enum XyzValues {
    /// `R` columns.
    Real(Vec<f64>),
    /// `I` columns.
    Int(Vec<i64>),
    /// `S` columns.
    Str(Vec<String>),
    /// `L` columns.
    Logical(Vec<bool>),
}

/// One per-atom column group from an extended-XYZ `Properties=` key (other than species/pos).
#[derive(Debug, Clone, PartialEq)]
pub struct XyzProperty {
    /// Property name as written (`fragment_ids`, `molid`, `forces`…).
    pub name: String,
    /// Values per atom.
    pub cols: usize,
    /// The values of the first frame.
    pub values: XyzValues,
}

/// One frame: positions plus what the comment line said.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct XyzFrame {
    /// The comment line, verbatim.
    pub comment: String,
    /// Cartesian positions in Å.
    pub positions: Vec<[f32; 3]>,
    /// Cell vectors (rows a, b, c) from `Lattice=`.
    pub lattice: Option<[[f32; 3]; 3]>,
    /// Periodicity along a, b, c from `pbc=` (`T T T` assumed by ASE when a lattice is given).
    pub pbc: Option<[bool; 3]>,
    /// The other `key=value` pairs of the comment line, unquoted (`name`, `energy`…).
    pub info: Vec<(String, String)>,
}

/// A parsed XYZ file: topology of the first frame plus every frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct XyzFile {
    /// First frame as a structure; `cell` is set from frame 0's `Lattice=`.
    pub structure: Structure,
    /// All frames, frame 0 included.
    pub frames: Vec<XyzFrame>,
    /// Extra per-atom properties of frame 0.
    pub properties: Vec<XyzProperty>,
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Real,
    Int,
    Str,
    Logical,
}

struct PropSpec {
    name: String,
    kind: Kind,
    cols: usize,
}

/// Splits an extended-XYZ comment line into `key=value` pairs; quoted (`"…"` with `\` escapes)
/// and `{…}` values allowed, a bare key means `T`. Returns `None` if the line is not key=value.
pub fn parse_comment(comment: &str) -> Option<Vec<(String, String)>> {
    let b = comment.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    let mut any_eq = false;
    while i < b.len() {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i >= b.len() {
            break;
        }
        let ks = i;
        while i < b.len() && b[i] != b'=' && !b[i].is_ascii_whitespace() {
            if b[i] == b'"' {
                return None;
            }
            i += 1;
        }
        let key = comment[ks..i].to_string();
        let mut j = i;
        while j < b.len() && b[j].is_ascii_whitespace() {
            j += 1;
        }
        if j < b.len() && b[j] == b'=' {
            any_eq = true;
            i = j + 1;
            while i < b.len() && b[i].is_ascii_whitespace() {
                i += 1;
            }
            let value = if i < b.len() && (b[i] == b'"' || b[i] == b'{') {
                let close = if b[i] == b'"' { b'"' } else { b'}' };
                i += 1;
                let mut v = String::new();
                let mut start = i;
                loop {
                    if i >= b.len() {
                        return None;
                    }
                    if b[i] == b'\\' && close == b'"' && i + 1 < b.len() {
                        v.push_str(&comment[start..i]);
                        i += 1;
                        start = i;
                        i += 1;
                        continue;
                    }
                    if b[i] == close {
                        v.push_str(&comment[start..i]);
                        i += 1;
                        break;
                    }
                    i += 1;
                }
                v
            } else {
                let vs = i;
                while i < b.len() && !b[i].is_ascii_whitespace() {
                    i += 1;
                }
                comment[vs..i].to_string()
            };
            out.push((key, value));
        } else {
            out.push((key, "T".to_string()));
        }
    }
    any_eq.then_some(out)
}

fn parse_props(spec: &str, path: &Path, line: u64) -> Result<Vec<PropSpec>> {
    let parts: Vec<&str> = spec.split(':').collect();
    if !parts.len().is_multiple_of(3) || parts.is_empty() {
        return Err(IoError::at_line(
            path,
            line,
            format!("Properties={spec:?} is not name:type:count triples"),
        ));
    }
    parts
        .chunks(3)
        .map(|c| {
            let kind = match c[1] {
                "R" | "r" => Kind::Real,
                "I" | "i" => Kind::Int,
                "S" | "s" => Kind::Str,
                "L" | "l" => Kind::Logical,
                t => {
                    return Err(IoError::at_line(
                        path,
                        line,
                        format!("unknown property type {t:?} in Properties="),
                    ))
                }
            };
            let cols = parse_count(c[2], path, line, "property column count")?;
            if cols == 0 || cols > 64 {
                return Err(IoError::at_line(
                    path,
                    line,
                    format!("property {} has {cols} columns", c[0]),
                ));
            }
            Ok(PropSpec {
                name: c[0].to_string(),
                kind,
                cols,
            })
        })
        .collect()
}

fn parse_bool(s: &str) -> Option<bool> {
    match s {
        "T" | "t" | "True" | "true" | "TRUE" | "1" => Some(true),
        "F" | "f" | "False" | "false" | "FALSE" | "0" => Some(false),
        _ => None,
    }
}

fn parse_lattice(v: &str, path: &Path, line: u64) -> Result<[[f32; 3]; 3]> {
    let nums: Vec<&str> = v
        .split(|c: char| c.is_ascii_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .collect();
    if nums.len() != 9 {
        return Err(IoError::at_line(
            path,
            line,
            format!("Lattice= has {} numbers, expected 9", nums.len()),
        ));
    }
    let mut m = [[0.0f32; 3]; 3];
    for (k, n) in nums.iter().enumerate() {
        m[k / 3][k % 3] = parse_f32(n, path, line, "Lattice value")?;
    }
    Ok(m)
}

/// Lengths and angles of a cell given by its vectors (re-exported from `ferromol-data`).
pub use ferromol_data::cell_from_vectors;

struct Header {
    frame: XyzFrame,
    props: Vec<PropSpec>,
}

fn parse_header(comment: &str, path: &Path, line: u64) -> Result<Header> {
    let mut frame = XyzFrame {
        comment: comment.to_string(),
        ..Default::default()
    };
    let mut props = None;
    if comment.contains('=') {
        if let Some(pairs) = parse_comment(comment) {
            for (k, v) in pairs {
                if k.eq_ignore_ascii_case("Lattice") {
                    frame.lattice = Some(parse_lattice(&v, path, line)?);
                } else if k.eq_ignore_ascii_case("Properties") {
                    props = Some(parse_props(&v, path, line)?);
                } else if k.eq_ignore_ascii_case("pbc") {
                    let f: Vec<Option<bool>> = v.split_whitespace().map(parse_bool).collect();
                    frame.pbc = match f.as_slice() {
                        [Some(a), Some(b), Some(c)] => Some([*a, *b, *c]),
                        [Some(a)] => Some([*a; 3]),
                        _ => return Err(IoError::at_line(path, line, format!("bad pbc={v:?}"))),
                    };
                } else {
                    frame.info.push((k, v));
                }
            }
        }
    }
    if frame.lattice.is_some() && frame.pbc.is_none() {
        frame.pbc = Some([true; 3]);
    }
    let props = props.unwrap_or_else(|| {
        vec![
            PropSpec {
                name: "species".into(),
                kind: Kind::Str,
                cols: 1,
            },
            PropSpec {
                name: "pos".into(),
                kind: Kind::Real,
                cols: 3,
            },
        ]
    });
    Ok(Header { frame, props })
}

/// Element from an XYZ species token: a symbol, an atomic number, or a name to guess from.
fn element_of(tok: &str) -> Element {
    if tok.as_bytes().first().is_some_and(|c| c.is_ascii_digit()) {
        if let Ok(z) = tok.parse::<u32>() {
            return Element::from_number(z).unwrap_or(Element::UNKNOWN);
        }
    }
    Element::from_symbol(tok).unwrap_or_else(|| guess_element(tok, None))
}

/// Reads an XYZ or extended-XYZ file with one or more frames.
pub fn read(bytes: &[u8], path: &Path) -> Result<XyzFile> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    let mut out = XyzFile::default();
    let mut first_n = None;
    loop {
        // Skip blank lines between frames and at the end.
        let count_line = loop {
            match lines.next() {
                None => break None,
                Some(l) if l.trim().is_empty() => continue,
                Some(l) => break Some(l),
            }
        };
        let Some(count_line) = count_line else { break };
        let count_no = lines.line;
        let n = parse_count(
            count_line.split_whitespace().next().unwrap_or(""),
            path,
            count_no,
            "atom count",
        )?;
        if let Some(f) = first_n {
            if f != n {
                return Err(IoError::at_line(
                    path,
                    count_no,
                    format!(
                        "frame {} has {n} atoms, the first frame has {f}",
                        out.frames.len() + 1
                    ),
                ));
            }
        }
        let comment = lines.next().ok_or_else(|| {
            IoError::at_line(path, count_no + 1, "file ends before the comment line")
        })?;
        let mut header = parse_header(comment, path, lines.line)?;
        let first = first_n.is_none();
        let pos_ix = header.props.iter().position(|p| p.name == "pos");
        let pos_ix = match pos_ix {
            Some(i) if header.props[i].cols == 3 && header.props[i].kind == Kind::Real => i,
            _ => {
                return Err(IoError::at_line(
                    path,
                    lines.line,
                    "Properties= has no pos:R:3 column",
                ))
            }
        };
        let species_ix = header
            .props
            .iter()
            .position(|p| (p.name == "species" || p.name == "Z") && p.cols == 1);
        let cap = capped(n, lines.rest().len(), 8);
        header.frame.positions.reserve(cap);
        let mut builder = first.then(|| HierarchyBuilder::new(cap));
        let mut extra: Vec<XyzProperty> = Vec::new();
        if first {
            for (k, p) in header.props.iter().enumerate() {
                if k == pos_ix || Some(k) == species_ix {
                    continue;
                }
                let values = match p.kind {
                    Kind::Real => XyzValues::Real(Vec::with_capacity(cap * p.cols)),
                    Kind::Int => XyzValues::Int(Vec::with_capacity(cap * p.cols)),
                    Kind::Str => XyzValues::Str(Vec::with_capacity(cap * p.cols)),
                    Kind::Logical => XyzValues::Logical(Vec::with_capacity(cap * p.cols)),
                };
                extra.push(XyzProperty {
                    name: p.name.clone(),
                    cols: p.cols,
                    values,
                });
            }
        }
        for i in 0..n {
            let l = lines.next().ok_or_else(|| {
                IoError::at_line(
                    path,
                    lines.line + 1,
                    format!("file ends after {i} of {n} atoms"),
                )
            })?;
            let ln = lines.line;
            let mut toks = l.split_ascii_whitespace();
            let mut pos = [0.0f32; 3];
            let mut species = "";
            let mut ei = 0;
            for (k, p) in header.props.iter().enumerate() {
                let is_extra = builder.is_some() && k != pos_ix && Some(k) != species_ix;
                #[allow(clippy::needless_range_loop)]
                for c in 0..p.cols {
                    let t = toks.next().ok_or_else(|| {
                        IoError::at_line(
                            path,
                            ln,
                            format!("missing column {} of {}", c + 1, p.name),
                        )
                    })?;
                    if k == pos_ix {
                        pos[c] = parse_f32(t, path, ln, "coordinate")?;
                    } else if Some(k) == species_ix {
                        species = t;
                    } else if is_extra {
                        match &mut extra[ei].values {
                            XyzValues::Real(v) => v.push(parse_f64(t, path, ln, &p.name)?),
                            XyzValues::Int(v) => v.push(t.parse().map_err(|_| {
                                IoError::at_line(path, ln, format!("bad {}", p.name))
                            })?),
                            XyzValues::Str(v) => v.push(t.to_string()),
                            XyzValues::Logical(v) => v.push(parse_bool(t).ok_or_else(|| {
                                IoError::at_line(path, ln, format!("bad logical {}", p.name))
                            })?),
                        }
                    }
                }
                if is_extra {
                    ei += 1;
                }
            }
            header.frame.positions.push(pos);
            if let Some(b) = builder.as_mut() {
                b.push(AtomIn {
                    name: species,
                    element: element_of(species),
                    position: pos,
                    formal_charge: 0,
                    serial: i as i64 + 1,
                    res_name: "UNL",
                    res_seq: 1,
                    icode: ' ',
                    chain: "A",
                    segment: "",
                });
            }
        }
        if let Some(b) = builder {
            let mut s = b.finish();
            s.title = header.frame.comment.trim().to_string();
            s.cell = header.frame.lattice.as_ref().map(cell_from_vectors);
            out.structure = s;
            out.properties = extra;
            first_n = Some(n);
        }
        out.frames.push(header.frame);
    }
    if out.frames.is_empty() {
        return Err(IoError::whole(path, "no XYZ frame found (empty file)"));
    }
    Ok(out)
}

/// Writes one frame of a structure as (extended, when it has a cell) XYZ.
pub fn write(s: &Structure, comment: &str) -> String {
    write_frames(s, std::slice::from_ref(&s.atoms.position), comment)
}

/// Writes frames sharing a structure's elements; a cell adds `Lattice=`/`Properties=`/`pbc=`.
pub fn write_frames(s: &Structure, frames: &[Vec<[f32; 3]>], comment: &str) -> String {
    let mut out = String::with_capacity(frames.len() * (s.atom_count() * 48 + 64));
    let comment = comment.replace(['\n', '\r'], " ");
    for frame in frames {
        let _ = writeln!(out, "{}", frame.len());
        if let Some(c) = &s.cell {
            let m = ferromol_data::cell_vectors(c.lengths, c.angles);
            let _ = write!(out, "Lattice=\"");
            for (k, v) in m.iter().flatten().enumerate() {
                let sep = if k == 0 { "" } else { " " };
                let _ = write!(out, "{sep}{v}");
            }
            let _ = write!(out, "\" Properties=species:S:1:pos:R:3 pbc=\"T T T\"");
            if !comment.is_empty() {
                let _ = write!(out, " comment=\"{}\"", comment.replace('"', "\\\""));
            }
            out.push('\n');
        } else {
            let _ = writeln!(out, "{comment}");
        }
        for (i, p) in frame.iter().enumerate() {
            let sym = s.atoms.element.get(i).copied().unwrap_or_default().symbol();
            let _ = writeln!(out, "{sym:<2} {:15.8} {:15.8} {:15.8}", p[0], p[1], p[2]);
        }
    }
    out
}
