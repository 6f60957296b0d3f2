//! Helpers shared by the small-molecule, topology and volume readers: line walking, number
//! parsing with error positions, element guessing and building the structure hierarchy.

use std::borrow::Cow;
use std::path::Path;

use ferromol_data::{Bond, BondOrder, Element, Structure};

use crate::{IoError, Result};

/// Standard atomic weights (IUPAC, rounded) by atomic number for Z = 1..=92; index 0 unused.
pub(crate) const ATOMIC_MASSES: [f32; 93] = [
    0.0, 1.008, 4.0026, 6.94, 9.0122, 10.81, 12.011, 14.007, 15.999, 18.998, 20.180, 22.990,
    24.305, 26.982, 28.085, 30.974, 32.06, 35.45, 39.948, 39.098, 40.078, 44.956, 47.867, 50.942,
    51.996, 54.938, 55.845, 58.933, 58.693, 63.546, 65.38, 69.723, 72.630, 74.922, 78.971, 79.904,
    83.798, 85.468, 87.62, 88.906, 91.224, 92.906, 95.95, 98.0, 101.07, 102.91, 106.42, 107.87,
    112.41, 114.82, 118.71, 121.76, 127.60, 126.90, 131.29, 132.91, 137.33, 138.91, 140.12, 140.91,
    144.24, 145.0, 150.36, 151.96, 157.25, 158.93, 162.50, 164.93, 167.26, 168.93, 173.05, 174.97,
    178.49, 180.95, 183.84, 186.21, 190.23, 192.22, 195.08, 196.97, 200.59, 204.38, 207.2, 208.98,
    209.0, 210.0, 222.0, 223.0, 226.0, 227.0, 232.04, 231.04, 238.03,
];

/// Text of a file, borrowed when it is valid UTF-8 and lossily converted otherwise (comments
/// in old files are often Latin-1; the numbers we need are ASCII either way).
pub(crate) fn text_of(bytes: &[u8]) -> Cow<'_, str> {
    String::from_utf8_lossy(bytes)
}

/// Walks the lines of a text with 1-based line numbers, stripping `\r\n` and `\n`.
#[derive(Clone)]
pub(crate) struct Lines<'a> {
    rest: &'a str,
    /// Number of the line returned last (0 before the first).
    pub line: u64,
}

impl<'a> Lines<'a> {
    /// Starts at the first line of `text`.
    pub fn new(text: &'a str) -> Self {
        Lines {
            rest: text,
            line: 0,
        }
    }

    /// Remaining unread text.
    pub fn rest(&self) -> &'a str {
        self.rest
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        if self.rest.is_empty() {
            return None;
        }
        let (line, rest) = match memchr::memchr(b'\n', self.rest.as_bytes()) {
            Some(i) => (&self.rest[..i], &self.rest[i + 1..]),
            None => (self.rest, ""),
        };
        self.rest = rest;
        self.line += 1;
        Some(line.strip_suffix('\r').unwrap_or(line))
    }
}

/// Parses a float field, naming the field and line on failure (Fortran `D` exponents allowed).
pub(crate) fn parse_f32(s: &str, path: &Path, line: u64, what: &str) -> Result<f32> {
    let t = s.trim();
    match t.parse::<f32>() {
        Ok(v) => Ok(v),
        Err(_) if t.contains(['d', 'D']) => t
            .replace(['d', 'D'], "e")
            .parse::<f32>()
            .map_err(|_| bad_number(path, line, what, t)),
        Err(_) => Err(bad_number(path, line, what, t)),
    }
}

/// Parses a float field in f64.
pub(crate) fn parse_f64(s: &str, path: &Path, line: u64, what: &str) -> Result<f64> {
    let t = s.trim();
    match t.parse::<f64>() {
        Ok(v) => Ok(v),
        Err(_) if t.contains(['d', 'D']) => t
            .replace(['d', 'D'], "e")
            .parse::<f64>()
            .map_err(|_| bad_number(path, line, what, t)),
        Err(_) => Err(bad_number(path, line, what, t)),
    }
}

/// Parses an integer field, naming the field and line on failure.
pub(crate) fn parse_i64(s: &str, path: &Path, line: u64, what: &str) -> Result<i64> {
    let t = s.trim();
    t.parse::<i64>()
        .map_err(|_| bad_number(path, line, what, t))
}

/// Parses a non-negative count field.
pub(crate) fn parse_count(s: &str, path: &Path, line: u64, what: &str) -> Result<usize> {
    let t = s.trim();
    t.parse::<usize>()
        .map_err(|_| bad_number(path, line, what, t))
}

fn bad_number(path: &Path, line: u64, what: &str, t: &str) -> IoError {
    let shown: String = t.chars().take(40).collect();
    IoError::at_line(path, line, format!("bad {what}: {shown:?}"))
}

/// The first `N` whitespace-separated fields of a line without allocating, plus how many there were
/// (capped at `N`); missing fields are empty.
pub(crate) fn fields<const N: usize>(line: &str) -> ([&str; N], usize) {
    let mut out = [""; N];
    let mut n = 0;
    for (slot, t) in out.iter_mut().zip(line.split_ascii_whitespace()) {
        *slot = t;
        n += 1;
    }
    (out, n)
}

/// Element closest to a mass, if one is within `tol` amu.
pub(crate) fn element_from_mass(mass: f32, tol: f32) -> Option<Element> {
    if mass.is_nan() || mass <= 0.5 {
        return None;
    }
    let (z, m) = ATOMIC_MASSES
        .iter()
        .enumerate()
        .skip(1)
        .min_by(|a, b| (a.1 - mass).abs().total_cmp(&(b.1 - mass).abs()))?;
    ((m - mass).abs() <= tol).then_some(Element(z as u8))
}

/// Guesses an element from an atom name or type (`CA`, `1HB`, `Fe2+`, `C.ar`), using a mass to
/// tell `CA` (carbon, 12.0) from `Ca` (calcium, 40.1) when one is known.
pub(crate) fn guess_element(name: &str, mass: Option<f32>) -> Element {
    let letters: &str = {
        let s = name.trim_start_matches(|c: char| c.is_ascii_digit() || c == ' ');
        let end = s
            .find(|c: char| !c.is_ascii_alphabetic())
            .unwrap_or(s.len());
        &s[..end]
    };
    let one = letters.get(..1).and_then(Element::from_symbol);
    let two = letters.get(..2).and_then(Element::from_symbol);
    let mass_of = |e: Element| ATOMIC_MASSES.get(e.0 as usize).copied().unwrap_or(0.0);
    if let Some(m) = mass.filter(|m| *m > 0.0) {
        let best = [two, one]
            .into_iter()
            .flatten()
            .min_by(|a, b| (mass_of(*a) - m).abs().total_cmp(&(mass_of(*b) - m).abs()));
        // United atoms (CH2 = 14.03) and repartitioned hydrogens (3.02) stay near their element.
        if let Some(e) = best.filter(|e| (mass_of(*e) - m).abs() < 3.5) {
            return e;
        }
        return element_from_mass(m, 0.1).unwrap_or(Element::UNKNOWN);
    }
    // Without a mass, the common organic elements win over rarer two-letter symbols (CA, HG, NE).
    match one {
        Some(e) if matches!(e.0, 1 | 6 | 7 | 8 | 15 | 16) => e,
        _ => two.or(one).unwrap_or(Element::UNKNOWN),
    }
}

/// One atom handed to [`HierarchyBuilder::push`].
pub(crate) struct AtomIn<'a> {
    pub name: &'a str,
    pub element: Element,
    pub position: [f32; 3],
    pub formal_charge: i8,
    pub serial: i64,
    pub res_name: &'a str,
    pub res_seq: i32,
    pub icode: char,
    pub chain: &'a str,
    pub segment: &'a str,
}

/// Builds the model → chain → residue → atom columns of a [`Structure`] from atoms in file
/// order: a new residue starts when name/number/insertion code/chain change, a new chain when
/// the chain or segment id changes.
pub(crate) struct HierarchyBuilder {
    pub s: Structure,
    model_open: bool,
}

impl HierarchyBuilder {
    /// An empty builder with room for `atoms` atoms (callers cap this by what the file can hold).
    pub fn new(atoms: usize) -> Self {
        let mut s = Structure::default();
        let a = &mut s.atoms;
        a.position.reserve(atoms);
        a.element.reserve(atoms);
        a.name.reserve(atoms);
        a.alt_loc.reserve(atoms);
        a.occupancy.reserve(atoms);
        a.b_factor.reserve(atoms);
        a.formal_charge.reserve(atoms);
        a.serial.reserve(atoms);
        a.residue.reserve(atoms);
        HierarchyBuilder {
            s,
            model_open: false,
        }
    }

    /// Starts a new model with this number (the first push opens model 1 otherwise).
    pub fn begin_model(&mut self, number: i32) {
        let c = self.s.chains.label.len() as u32;
        self.s.models.number.push(number);
        self.s.models.chains.push(c..c);
        self.model_open = true;
    }

    /// Appends one atom, opening residues/chains as needed.
    pub fn push(&mut self, a: AtomIn<'_>) {
        if !self.model_open {
            self.begin_model(1);
        }
        let s = &mut self.s;
        let atom_ix = s.atoms.position.len() as u32;
        let model_ix = s.models.number.len() as u32 - 1;
        let model_first_chain = s.models.chains.last().map_or(0, |r| r.start);
        let chain_ix = s.chains.label.len();
        let same_chain = chain_ix as u32 > model_first_chain
            && s.chains.label[chain_ix - 1] == a.chain
            && s.chains.segment[chain_ix - 1] == a.segment;
        if !same_chain {
            let r = s.residues.name.len() as u32;
            s.chains.label.push(a.chain.to_string());
            s.chains.author.push(a.chain.to_string());
            s.chains.entity.push(None);
            s.chains.residues.push(r..r);
            s.chains.model.push(model_ix);
            s.chains.segment.push(a.segment.to_string());
            if let Some(m) = s.models.chains.last_mut() {
                m.end += 1;
            }
        }
        let chain_ix = s.chains.label.len() - 1;
        let res_ix = s.residues.name.len();
        let same_res = same_chain
            && res_ix > 0
            && s.residues.seq_id[res_ix - 1] == a.res_seq
            && s.residues.insertion_code[res_ix - 1] == a.icode
            && s.residues.name[res_ix - 1] == a.res_name;
        if !same_res {
            s.residues.name.push(a.res_name.to_string());
            s.residues.seq_id.push(a.res_seq);
            s.residues.insertion_code.push(a.icode);
            s.residues.hetero.push(false);
            s.residues.secondary.push(Default::default());
            s.residues.atoms.push(atom_ix..atom_ix);
            s.residues.chain.push(chain_ix as u32);
            s.chains.residues[chain_ix].end += 1;
        }
        let res_ix = s.residues.name.len() - 1;
        s.residues.atoms[res_ix].end += 1;
        let at = &mut s.atoms;
        at.position.push(a.position);
        at.element.push(a.element);
        at.name.push(a.name.to_string());
        at.alt_loc.push(' ');
        at.occupancy.push(1.0);
        at.b_factor.push(0.0);
        at.formal_charge.push(a.formal_charge);
        at.serial.push(a.serial);
        at.residue.push(res_ix as u32);
    }

    /// The finished structure.
    pub fn finish(self) -> Structure {
        self.s
    }
}

/// Appends a bond between 0-based atom indices, normalising `a < b`.
pub(crate) fn push_bond(bonds: &mut Vec<Bond>, i: u32, j: u32, order: BondOrder) {
    let (a, b) = if i <= j { (i, j) } else { (j, i) };
    bonds.push(Bond { a, b, order });
}

/// Capacity to reserve for `claimed` items when each needs at least `min_bytes` of `available`.
pub(crate) fn capped(claimed: usize, available: usize, min_bytes: usize) -> usize {
    claimed.min(available / min_bytes.max(1) + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guesses() {
        assert_eq!(guess_element("CA", Some(12.011)), Element::C);
        assert_eq!(guess_element("CA", Some(40.08)), Element(20));
        assert_eq!(guess_element("CA", None), Element::C);
        assert_eq!(guess_element("1HB", None), Element::H);
        assert_eq!(guess_element("FE", None), Element(26));
        assert_eq!(guess_element("OM", Some(0.0)), Element::O);
        assert_eq!(guess_element("H1", Some(3.024)), Element::H);
        assert_eq!(element_from_mass(15.9994, 0.1), Some(Element::O));
        assert_eq!(element_from_mass(0.0, 0.1), None);
    }

    #[test]
    fn lines() {
        let mut l = Lines::new("a\r\nb\n\nc");
        assert_eq!(l.next(), Some("a"));
        assert_eq!(l.next(), Some("b"));
        assert_eq!(l.next(), Some(""));
        assert_eq!(l.next(), Some("c"));
        assert_eq!(l.line, 4);
        assert_eq!(l.next(), None);
    }
}
