//! AMBER parameter/topology (prmtop, parm7) reader: the `%FLAG` / `%FORMAT` layout of AMBER 7+.
//!
//! Reads ATOM_NAME, CHARGE (divided by 18.2223 to give e), MASS, ATOMIC_NUMBER (when present,
//! otherwise elements are guessed from name and mass), AMBER_ATOM_TYPE, RESIDUE_LABEL,
//! RESIDUE_POINTER, BONDS_INC_HYDROGEN / BONDS_WITHOUT_HYDROGEN and BOX_DIMENSIONS. prmtop has
//! no chains: every residue goes into one chain `A` (RESIDUE_CHAINID, written by ParmEd, is used
//! when present); residue numbers are RESIDUE_NUMBER when present, otherwise 1, 2, 3…

use std::collections::HashMap;
use std::path::Path;

use ferromol_data::{BondOrder, Element, UnitCell};

use crate::molcommon::{
    capped, guess_element, parse_f32, parse_i64, push_bond, text_of, AtomIn, HierarchyBuilder,
    Lines,
};
use crate::psf::Topology;
use crate::{IoError, Result};

/// AMBER's charge unit: prmtop charges are e × 18.2223 (√332.0522173).
pub const AMBER_CHARGE_SCALE: f32 = 18.2223;

struct Section<'a> {
    /// Line number of the %FLAG line.
    line: u64,
    /// Field width of the %FORMAT.
    width: usize,
    /// Lines of data.
    body: Vec<&'a str>,
}

/// Parses `%FORMAT(10I8)`, `(5E16.8)`, `(20a4)`, `(1a80)` into (count per line, width).
fn parse_format(f: &str) -> Option<(usize, usize)> {
    let inner = f.trim().strip_prefix("%FORMAT(")?.split(')').next()?;
    let k = inner.find(|c: char| c.is_ascii_alphabetic())?;
    let count: usize = inner[..k].parse().ok()?;
    let rest = &inner[k + 1..];
    let width: usize = rest.split('.').next()?.parse().ok()?;
    (count > 0 && width > 0).then_some((count, width))
}

impl<'a> Section<'a> {
    /// Fixed-width fields in order, skipping empty trailing space.
    fn fields(&self) -> impl Iterator<Item = (u64, &'a str)> + '_ {
        let w = self.width;
        self.body.iter().enumerate().flat_map(move |(i, l)| {
            let ln = self.line + 2 + i as u64;
            let n = l.len().div_ceil(w);
            (0..n).filter_map(move |k| {
                let f = l.get(k * w..((k + 1) * w).min(l.len()))?;
                Some((ln, f))
            })
        })
    }

    fn strings(&self, n: usize, path: &Path, what: &str) -> Result<Vec<&'a str>> {
        let v: Vec<&str> = self.fields().map(|(_, f)| f.trim()).take(n).collect();
        self.check(v.len(), n, path, what)?;
        Ok(v)
    }

    fn ints(&self, n: usize, path: &Path, what: &str) -> Result<Vec<i64>> {
        let mut v = Vec::with_capacity(capped(n, self.body.iter().map(|l| l.len()).sum(), 1));
        for (ln, f) in self.fields() {
            if v.len() == n {
                break;
            }
            if f.trim().is_empty() {
                continue;
            }
            v.push(parse_i64(f, path, ln, what)?);
        }
        self.check(v.len(), n, path, what)?;
        Ok(v)
    }

    fn floats(&self, n: usize, path: &Path, what: &str) -> Result<Vec<f32>> {
        let mut v = Vec::with_capacity(capped(n, self.body.iter().map(|l| l.len()).sum(), 1));
        for (ln, f) in self.fields() {
            if v.len() == n {
                break;
            }
            if f.trim().is_empty() {
                continue;
            }
            v.push(parse_f32(f, path, ln, what)?);
        }
        self.check(v.len(), n, path, what)?;
        Ok(v)
    }

    fn check(&self, got: usize, want: usize, path: &Path, what: &str) -> Result<()> {
        if got < want {
            return Err(IoError::at_line(
                path,
                self.line,
                format!("%FLAG {what} has {got} values, POINTERS say {want}"),
            ));
        }
        Ok(())
    }
}

/// Reads an AMBER prmtop file.
pub fn read(bytes: &[u8], path: &Path) -> Result<Topology> {
    let text = text_of(bytes);
    let mut lines = Lines::new(&text);
    let mut sections: HashMap<&str, Section<'_>> = HashMap::new();
    let mut current: Option<&str> = None;
    #[allow(clippy::while_let_on_iterator)]
    while let Some(l) = lines.next() {
        let ln = lines.line;
        if let Some(name) = l.strip_prefix("%FLAG") {
            let name = name.trim();
            sections.insert(
                name,
                Section {
                    line: ln,
                    width: 0,
                    body: Vec::new(),
                },
            );
            current = Some(name);
        } else if l.starts_with("%FORMAT") {
            let (_, w) = parse_format(l)
                .ok_or_else(|| IoError::at_line(path, ln, format!("bad format {:?}", l.trim())))?;
            if let Some(s) = current.and_then(|c| sections.get_mut(c)) {
                s.width = w;
            }
        } else if l.starts_with("%VERSION") || l.starts_with("%COMMENT") {
            continue;
        } else if let Some(s) = current.and_then(|c| sections.get_mut(c)) {
            if s.width == 0 {
                return Err(IoError::at_line(path, ln, "data before %FORMAT"));
            }
            s.body.push(l);
        }
    }
    let get = |name: &str| -> Result<&Section<'_>> {
        sections.get(name).ok_or_else(|| {
            IoError::whole(
                path,
                format!("no %FLAG {name} section (not an AMBER 7 prmtop?)"),
            )
        })
    };
    let p = get("POINTERS")?.ints(12, path, "POINTERS")?;
    let count = |i: usize, what: &str| -> Result<usize> {
        usize::try_from(p[i]).map_err(|_| {
            IoError::at_line(
                path,
                get("POINTERS").map_or(0, |s| s.line),
                format!("negative {what} in POINTERS"),
            )
        })
    };
    let natom = count(0, "NATOM")?;
    let nbonh = count(2, "NBONH")?;
    let mbona = count(3, "MBONA")?;
    let nres = count(11, "NRES")?;
    let all_p = get("POINTERS")?
        .ints(28, path, "POINTERS")
        .unwrap_or_default();
    let ifbox = all_p.get(27).copied().unwrap_or(0);

    let names = get("ATOM_NAME")?.strings(natom, path, "ATOM_NAME")?;
    let charges: Vec<f32> = match sections.get("CHARGE") {
        Some(s) => s
            .floats(natom, path, "CHARGE")?
            .into_iter()
            .map(|q| q / AMBER_CHARGE_SCALE)
            .collect(),
        None => vec![0.0; names.len()],
    };
    let masses = match sections.get("MASS") {
        Some(s) => s.floats(natom, path, "MASS")?,
        None => vec![0.0; names.len()],
    };
    let numbers = match sections.get("ATOMIC_NUMBER") {
        Some(s) => Some(s.ints(natom, path, "ATOMIC_NUMBER")?),
        None => None,
    };
    let types = match sections.get("AMBER_ATOM_TYPE") {
        Some(s) => s.strings(natom, path, "AMBER_ATOM_TYPE")?,
        None => vec![""; names.len()],
    };
    let labels = get("RESIDUE_LABEL")?.strings(nres, path, "RESIDUE_LABEL")?;
    let rp_sec = get("RESIDUE_POINTER")?;
    let pointers = rp_sec.ints(nres, path, "RESIDUE_POINTER")?;
    let resnums = match sections.get("RESIDUE_NUMBER") {
        Some(s) => Some(s.ints(nres, path, "RESIDUE_NUMBER")?),
        None => None,
    };
    let chain_ids = match sections.get("RESIDUE_CHAINID") {
        Some(s) => Some(s.strings(nres, path, "RESIDUE_CHAINID")?),
        None => None,
    };
    // Residue boundaries must start at atom 1 and increase.
    for (k, &v) in pointers.iter().enumerate() {
        let prev = if k == 0 { 0 } else { pointers[k - 1] };
        let ok = if k == 0 {
            v == 1
        } else {
            v > prev && v as usize <= natom
        };
        if !ok {
            return Err(IoError::at_line(
                path,
                rp_sec.line,
                format!("RESIDUE_POINTER {} is {v}, out of order or range", k + 1),
            ));
        }
    }
    if nres == 0 && natom > 0 {
        return Err(IoError::at_line(path, rp_sec.line, "atoms but no residues"));
    }

    let mut b = HierarchyBuilder::new(natom);
    let mut r = 0usize;
    for i in 0..natom {
        while r + 1 < nres && pointers[r + 1] as usize <= i + 1 {
            r += 1;
        }
        let element = match &numbers {
            Some(z) => u32::try_from(z[i])
                .ok()
                .and_then(Element::from_number)
                .unwrap_or(Element::UNKNOWN),
            None => guess_element(names[i], Some(masses[i])),
        };
        let seq = resnums.as_ref().map_or(r as i64 + 1, |v| v[r]);
        let chain = chain_ids.as_ref().map_or("A", |v| v[r]);
        b.push(AtomIn {
            name: names[i],
            element,
            position: [0.0; 3],
            formal_charge: 0,
            serial: i as i64 + 1,
            res_name: labels[r],
            res_seq: seq.clamp(i32::MIN as i64, i32::MAX as i64) as i32,
            icode: ' ',
            chain,
            segment: "",
        });
    }
    let mut s = b.finish();
    if s.models.number.is_empty() {
        s.models.number.push(1);
        s.models.chains.push(0..0);
    }
    s.title = sections
        .get("TITLE")
        .and_then(|t| t.body.first())
        .map_or("", |l| l.trim())
        .to_string();
    for (flag, n) in [
        ("BONDS_INC_HYDROGEN", nbonh),
        ("BONDS_WITHOUT_HYDROGEN", mbona),
    ] {
        if n == 0 {
            continue;
        }
        let sec = get(flag)?;
        let v = sec.ints(
            n.checked_mul(3)
                .ok_or_else(|| IoError::whole(path, "bond count overflows"))?,
            path,
            flag,
        )?;
        s.bonds.reserve(n);
        for t in v.chunks_exact(3) {
            // Bond entries are coordinate-array offsets: 3 × (atom index).
            let ix = |c: i64| -> Result<u32> {
                if c < 0 || c % 3 != 0 || (c / 3) as usize >= natom {
                    return Err(IoError::at_line(
                        path,
                        sec.line,
                        format!("{flag} entry {c} is not 3 × an atom index"),
                    ));
                }
                Ok((c / 3) as u32)
            };
            push_bond(&mut s.bonds, ix(t[0])?, ix(t[1])?, BondOrder::Unknown);
        }
    }
    s.bonds_from_file = true;
    if ifbox > 0 {
        if let Some(bx) = sections.get("BOX_DIMENSIONS") {
            let v = bx.floats(4, path, "BOX_DIMENSIONS")?;
            let angles = if ifbox == 2 {
                [109.471_22; 3]
            } else {
                [90.0, v[0], 90.0]
            };
            s.cell = Some(UnitCell {
                lengths: [v[1], v[2], v[3]],
                angles,
                space_group: String::new(),
            });
        }
    }
    Ok(Topology {
        structure: s,
        charges,
        masses,
        atom_types: types.into_iter().map(str::to_string).collect(),
    })
}
