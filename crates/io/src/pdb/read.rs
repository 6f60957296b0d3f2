//! PDB reader: fixed columns as the wwPDB format 3.3 defines them, tolerant of short lines.

use std::collections::HashMap;
use std::path::Path;

use ferromol_data::{
    Bond, BondOrder, Element, NewAtom, SecondaryRange, SecondaryStructure, Structure,
    StructureBuilder, UnitCell,
};

use super::biomt::Remark350;
use super::hy36;
use crate::cif::num::{element_from_symbol, parse_f32, trim};
use crate::{IoError, Result};

/// Columns `[a, b)` (0-based) of a line, clipped to its length.
#[inline]
fn col(line: &[u8], a: usize, b: usize) -> &[u8] {
    let e = b.min(line.len());
    if a >= e {
        &[]
    } else {
        &line[a..e]
    }
}

#[inline]
fn ch(line: &[u8], i: usize) -> char {
    match line.get(i) {
        Some(&c) if c != b' ' && c.is_ascii() && !c.is_ascii_control() => c as char,
        _ => ' ',
    }
}

fn text(b: &[u8]) -> &str {
    std::str::from_utf8(trim(b)).unwrap_or("")
}

/// Residue identity of the previous atom: a change of any part starts a new residue.
#[derive(PartialEq, Clone, Copy)]
struct ResKey {
    seq: i32,
    icode: char,
    name: [u8; 4],
}

/// Reads a PDB file (all models) into a [`Structure`].
pub fn read(bytes: &[u8], path: &Path) -> Result<Structure> {
    let mut r = Reader {
        b: StructureBuilder::with_capacity(bytes.len() / 81 + 1),
        path,
        next_model: None,
        model_open: false,
        chain_key: None,
        res_key: None,
        last_serial: 0,
        conect: Vec::new(),
        ss: Vec::new(),
        title: String::new(),
        id_code: String::new(),
        remark350: Remark350::default(),
    };
    let mut line_no = 0u64;
    let mut start = 0usize;
    while start < bytes.len() {
        let end = memchr::memchr(b'\n', &bytes[start..]).map_or(bytes.len(), |i| start + i);
        let mut line = &bytes[start..end];
        if line.last() == Some(&b'\r') {
            line = &line[..line.len() - 1];
        }
        line_no += 1;
        start = end + 1;
        if r.line(line, line_no)? {
            break;
        }
    }
    r.finish()
}

struct Reader<'p> {
    b: StructureBuilder,
    path: &'p Path,
    /// Number from a MODEL record whose first atom has not come yet.
    next_model: Option<i32>,
    model_open: bool,
    /// (chain id, segment id) of the current chain; `None` after TER or a new model.
    chain_key: Option<(char, [u8; 4])>,
    res_key: Option<ResKey>,
    last_serial: i64,
    conect: Vec<(i64, i64)>,
    ss: Vec<SecondaryRange>,
    title: String,
    id_code: String,
    /// Biological assemblies from `REMARK 350`.
    remark350: Remark350,
}

impl Reader<'_> {
    /// Handles one line; returns true at `END`.
    fn line(&mut self, line: &[u8], no: u64) -> Result<bool> {
        let rec = col(line, 0, 6);
        match rec {
            b"ATOM  " | b"ATOM" | b"HETATM" => self.atom(line, no, rec == b"HETATM")?,
            _ if rec.starts_with(b"ATOM ") => self.atom(line, no, false)?,
            b"TER   " | b"TER" => {
                self.chain_key = None;
                self.res_key = None;
            }
            _ if rec.starts_with(b"TER ") => {
                self.chain_key = None;
                self.res_key = None;
            }
            b"MODEL " | b"MODEL" => {
                let n = crate::cif::num::parse_i64(col(line, 6, 80))
                    .map(|v| v as i32)
                    .unwrap_or(self.b.structure().model_count() as i32 + 1);
                self.next_model = Some(n);
                self.model_open = false;
                self.chain_key = None;
                self.res_key = None;
            }
            b"ENDMDL" => {
                self.model_open = false;
                self.chain_key = None;
                self.res_key = None;
            }
            b"CONECT" => self.conect_line(line, no)?,
            b"CRYST1" => self.cryst1(line, no)?,
            b"REMARK" if col(line, 6, 10) == b" 350" => self.remark350.line(self.path, line, no)?,
            b"HELIX " => self.helix(line),
            b"SHEET " => self.sheet(line),
            b"HEADER" => self.id_code = text(col(line, 62, 66)).to_string(),
            b"TITLE " => {
                let t = text(col(line, 10, 80));
                if !t.is_empty() {
                    if !self.title.is_empty() {
                        self.title.push(' ');
                    }
                    self.title.push_str(t);
                }
            }
            b"END   " | b"END" => return Ok(true),
            _ => {}
        }
        Ok(false)
    }

    fn atom(&mut self, line: &[u8], no: u64, hetero: bool) -> Result<()> {
        let err = |msg: &str| IoError::at_line(self.path, no, msg);
        if line.len() < 54 {
            return Err(err(
                "ATOM/HETATM record too short: coordinates need columns 31-54",
            ));
        }
        let coord = |a, b, what: &str| {
            parse_f32(col(line, a, b)).ok_or_else(|| {
                err(&format!(
                    "invalid {what} coordinate (columns {}-{b})",
                    a + 1
                ))
            })
        };
        let x = coord(30, 38, "x")?;
        let y = coord(38, 46, "y")?;
        let z = coord(46, 54, "z")?;
        let sfield = col(line, 6, 11);
        let serial = if trim(sfield).is_empty() || sfield.contains(&b'*') {
            self.last_serial + 1
        } else {
            hy36::decode(sfield, 5).ok_or_else(|| err("invalid atom serial (columns 7-11)"))?
        };
        self.last_serial = serial;
        let rfield = col(line, 22, 26);
        let seq = if trim(rfield).is_empty() {
            0
        } else {
            hy36::decode(rfield, 4).ok_or_else(|| err("invalid residue number (columns 23-26)"))?
                as i32
        };
        let icode = ch(line, 26);
        let chain = ch(line, 21);
        let mut seg = [b' '; 4];
        let segf = col(line, 72, 76);
        seg[..segf.len()].copy_from_slice(segf);
        let mut rname = [b' '; 4];
        let rn = col(line, 17, 21);
        rname[..rn.len()].copy_from_slice(rn);
        let key = ResKey {
            seq,
            icode,
            name: rname,
        };

        if !self.model_open {
            let n = self
                .next_model
                .take()
                .unwrap_or(self.b.structure().model_count() as i32 + 1);
            self.b.begin_model(n);
            self.model_open = true;
            self.chain_key = None;
        }
        if self.chain_key != Some((chain, seg)) {
            let c = chain.to_string();
            let c = c.trim();
            self.b.begin_chain(c, c, text(&seg), None);
            self.chain_key = Some((chain, seg));
            self.res_key = None;
        }
        if self.res_key != Some(key) {
            self.b.begin_residue(text(rn), seq, icode, hetero);
            self.res_key = Some(key);
        }
        let name = text(col(line, 12, 16));
        let occupancy = parse_f32(col(line, 54, 60)).unwrap_or(1.0);
        let b_factor = parse_f32(col(line, 60, 66)).unwrap_or(0.0);
        let element = element_from_symbol(col(line, 76, 78))
            .unwrap_or_else(|| guess_element(col(line, 12, 16), text(rn), hetero));
        let formal_charge = parse_charge(col(line, 78, 80));
        self.b.add_atom(NewAtom {
            name,
            element,
            position: [x, y, z],
            alt_loc: ch(line, 16),
            occupancy,
            b_factor,
            formal_charge,
            serial,
        });
        Ok(())
    }

    fn conect_line(&mut self, line: &[u8], no: u64) -> Result<()> {
        let field = |a: usize| -> Result<Option<i64>> {
            let f = col(line, a, a + 5);
            if trim(f).is_empty() {
                return Ok(None);
            }
            hy36::decode(f, 5)
                .map(Some)
                .ok_or_else(|| IoError::at_line(self.path, no, "invalid serial in CONECT record"))
        };
        let Some(from) = field(6)? else {
            return Ok(());
        };
        for a in [11, 16, 21, 26] {
            if let Some(to) = field(a)? {
                self.conect.push((from, to));
            }
        }
        Ok(())
    }

    fn cryst1(&mut self, line: &[u8], no: u64) -> Result<()> {
        let f = |a, b| {
            parse_f32(col(line, a, b))
                .ok_or_else(|| IoError::at_line(self.path, no, "invalid number in CRYST1 record"))
        };
        let cell = UnitCell {
            lengths: [f(6, 15)?, f(15, 24)?, f(24, 33)?],
            angles: [f(33, 40)?, f(40, 47)?, f(47, 54)?],
            space_group: text(col(line, 55, 66)).to_string(),
        };
        // NMR and model files write a 1 Å cube to mean "no crystal" (PDB format guide).
        if cell.lengths != [1.0; 3] {
            self.b.structure_mut().cell = Some(cell);
        }
        Ok(())
    }

    fn helix(&mut self, line: &[u8]) {
        let seq = |a, b| hy36::decode(col(line, a, b), 4).map(|v| v as i32);
        let (Some(b), Some(e)) = (seq(21, 25), seq(33, 37)) else {
            return;
        };
        let kind = match crate::cif::num::parse_i64(col(line, 38, 40)) {
            Some(3) => SecondaryStructure::HelixPi,
            Some(5) => SecondaryStructure::Helix310,
            _ => SecondaryStructure::Helix,
        };
        self.ss.push(SecondaryRange {
            chain: ch(line, 19).to_string().trim().to_string(),
            by_label: false,
            begin: (b, ch(line, 25)),
            end: (e, ch(line, 37)),
            kind,
        });
    }

    fn sheet(&mut self, line: &[u8]) {
        let seq = |a, b| hy36::decode(col(line, a, b), 4).map(|v| v as i32);
        let (Some(b), Some(e)) = (seq(22, 26), seq(33, 37)) else {
            return;
        };
        self.ss.push(SecondaryRange {
            chain: ch(line, 21).to_string().trim().to_string(),
            by_label: false,
            begin: (b, ch(line, 26)),
            end: (e, ch(line, 37)),
            kind: SecondaryStructure::Strand,
        });
    }

    fn finish(self) -> Result<Structure> {
        let assemblies = self.remark350.finish(self.path)?;
        let mut s = self.b.finish();
        s.assemblies = assemblies;
        s.title = if self.title.is_empty() {
            self.id_code
        } else {
            self.title
        };
        s.apply_secondary(&self.ss);
        if !self.conect.is_empty() {
            // CONECT serials refer to the atoms of each model alike.
            for m in 0..s.model_count() {
                let r = s.model_atoms(m);
                let mut by_serial: HashMap<i64, u32> = HashMap::with_capacity(r.len());
                for i in r.clone() {
                    by_serial.entry(s.atoms.serial[i as usize]).or_insert(i);
                }
                for &(a, b) in &self.conect {
                    if let (Some(&a), Some(&b)) = (by_serial.get(&a), by_serial.get(&b)) {
                        s.bonds.push(Bond {
                            a,
                            b,
                            order: BondOrder::Unknown,
                        });
                    }
                }
            }
            s.normalize_bonds();
            s.bonds_from_file = true;
        }
        Ok(s)
    }
}

/// Formal charge from columns 79-80 (`2+`, `1-`, also `+2`, `-1`); 0 when blank or invalid.
fn parse_charge(f: &[u8]) -> i8 {
    let f = trim(f);
    match f {
        [d @ b'0'..=b'9', b'+'] | [b'+', d @ b'0'..=b'9'] => (d - b'0') as i8,
        [d @ b'0'..=b'9', b'-'] | [b'-', d @ b'0'..=b'9'] => -((d - b'0') as i8),
        [b'+'] => 1,
        [b'-'] => -1,
        _ => 0,
    }
}

/// Guesses the element of an atom without an element column from its name (columns 13-16).
///
/// PDB names right-align one-letter elements in column 14 (` CA ` is a carbon) and start
/// two-letter ones in column 13 (`FE  `); single-atom HETATM residues named like their atom are
/// ions (`CA` in `CA` is calcium). Otherwise the first letter decides, as MDAnalysis guesses it.
pub fn guess_element(raw: &[u8], res_name: &str, hetero: bool) -> Element {
    let name = trim(raw);
    let letters: Vec<u8> = name
        .iter()
        .copied()
        .skip_while(|c| !c.is_ascii_alphabetic())
        .take_while(|c| c.is_ascii_alphabetic())
        .collect();
    if letters.is_empty() {
        return Element::UNKNOWN;
    }
    if name.eq_ignore_ascii_case(res_name.as_bytes()) {
        // CHARMM/AMBER ion names, written as ATOM records too.
        let ion = match name {
            b"SOD" | b"NA+" => Some("Na"),
            b"POT" | b"K+" => Some("K"),
            b"CLA" | b"CL-" => Some("Cl"),
            b"CAL" => Some("Ca"),
            b"CES" => Some("Cs"),
            b"LIT" => Some("Li"),
            b"ZN2" => Some("Zn"),
            b"MG2" => Some("Mg"),
            _ => None,
        };
        if let Some(e) = ion.and_then(Element::from_symbol) {
            return e;
        }
        if hetero {
            if let Some(e) = element_from_symbol(name) {
                return e;
            }
        }
    }
    let left_aligned = raw.first().is_some_and(|c| c.is_ascii_alphabetic());
    if hetero && left_aligned && letters.len() >= 2 && name.len() < 4 && letters[0] != b'H' {
        if let Some(e) = element_from_symbol(&letters[..2]) {
            if e != Element::H {
                return e;
            }
        }
    }
    element_from_symbol(&letters[..1]).unwrap_or(Element::UNKNOWN)
}
