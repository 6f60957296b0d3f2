//! Atom selection language in the style of VMD and MDAnalysis.
//!
//! ```text
//! protein and name CA                 resid 10:20 and backbone
//! within 5 of resname XK2             same residue as (water and within 3.5 of protein)
//! name C* and not element H           beta > 30 or occupancy < 1
//! ```
//!
//! Keywords: `all` `none` `protein` `nucleic` `water` `ion` `hetero` `backbone` `sidechain`
//! `hydrogen`; text properties `name` `resname` `chain` `segid` `element` `altloc` (several values
//! mean *or*, `*` and `?` are wildcards, `"…"` quotes a literal); integer properties `resid`
//! (= `resnum`; values, `10:20`, `10-20`, `10 to 20`, `52A` with insertion code), `index` (0-based),
//! `serial`, `model`, `residue` (0-based residue index); real properties `x` `y` `z` `occupancy`
//! `beta` with `< <= > >= == !=` or values/ranges; `and` `or` `not` and parentheses; `within D of S`,
//! `exwithin D of S` / `around D S` (excluding S), `same residue|chain|segid|model as S`, `byres S`,
//! `bychain S`. Keywords are lowercase; `within`, `same` and `by…` extend to the closing parenthesis.

mod eval;
mod lexer;
mod parser;
mod pattern;
mod spatial;

use std::str::FromStr;

use crate::structure::Structure;

/// A syntax error, pointing at the offending token.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message} at byte {position} (`{token}`)")]
pub struct SelectError {
    /// Byte offset of the offending token in the selection text (its length at end of input).
    pub position: usize,
    /// The offending token as written (`end of input` at the end).
    pub token: String,
    /// What was wrong or expected.
    pub message: String,
}

impl SelectError {
    fn new(position: usize, token: &str, message: impl Into<String>) -> SelectError {
        SelectError {
            position,
            token: token.to_string(),
            message: message.into(),
        }
    }

    /// 1-based character column of the offending token in `text` (the selection it came from).
    pub fn column(&self, text: &str) -> usize {
        text.get(..self.position.min(text.len()))
            .map_or(self.position, |s| s.chars().count())
            + 1
    }
}

/// A parsed atom selection, reusable on any number of structures.
///
/// ```
/// use ferromol_data::select::Selection;
/// let sel = Selection::parse("protein and name CA").unwrap();
/// assert_eq!(sel.count(&ferromol_data::Structure::default()), 0);
/// let err = Selection::parse("name CA and (resid 5").unwrap_err();
/// assert_eq!(err.position, 20); // end of input: the missing `)`
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    text: String,
    root: parser::Node,
}

impl Selection {
    /// Parses a selection string.
    pub fn parse(text: &str) -> Result<Selection, SelectError> {
        let tokens = lexer::tokenize(text)?;
        let root = parser::Parser::new(tokens).parse_all()?;
        Ok(Selection {
            text: text.to_string(),
            root,
        })
    }

    /// The text the selection was parsed from.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// One flag per atom of `structure`: whether the atom is selected.
    pub fn evaluate(&self, structure: &Structure) -> Vec<bool> {
        self.evaluate_at(structure, &structure.atoms.position)
    }

    /// Like [`evaluate`](Self::evaluate) but with coordinates from elsewhere (a trajectory frame):
    /// `within`, `x`, `y`, `z` use `positions`; atoms beyond its length match no spatial test.
    pub fn evaluate_at(&self, structure: &Structure, positions: &[[f32; 3]]) -> Vec<bool> {
        eval::Context::new(structure, positions).eval(&self.root)
    }

    /// Indices of the selected atoms, ascending.
    pub fn indices(&self, structure: &Structure) -> Vec<u32> {
        let flags = self.evaluate(structure);
        (0..flags.len() as u32)
            .filter(|&i| flags[i as usize])
            .collect()
    }

    /// Number of selected atoms.
    pub fn count(&self, structure: &Structure) -> usize {
        self.evaluate(structure).iter().filter(|f| **f).count()
    }
}

impl FromStr for Selection {
    type Err = SelectError;

    fn from_str(s: &str) -> Result<Selection, SelectError> {
        Selection::parse(s)
    }
}

/// Sorted, disjoint half-open ranges covering the ascending ids `ids` (duplicates folded).
///
/// ```
/// use ferromol_data::select::id_ranges;
/// assert_eq!(id_ranges([1, 2, 3, 7, 9, 10]), vec![1..4, 7..8, 9..11]);
/// ```
pub fn id_ranges(ids: impl IntoIterator<Item = u32>) -> Vec<std::ops::Range<u32>> {
    let mut out: Vec<std::ops::Range<u32>> = Vec::new();
    for id in ids {
        match out.last_mut() {
            Some(r) if id == r.end => r.end += 1,
            Some(r) if id < r.end => {}
            _ => out.push(id..id.saturating_add(1)),
        }
    }
    out
}

/// The shortest `index` expression naming exactly the ascending atom indices `ids`
/// (`index 3 10:24`; empty for none): how frontends store a clicked selection as text.
///
/// ```
/// use ferromol_data::select::index_expression;
/// assert_eq!(index_expression([3, 10, 11, 12]), "index 3 10:12");
/// assert_eq!(index_expression([]), "");
/// ```
pub fn index_expression(ids: impl IntoIterator<Item = u32>) -> String {
    let parts: Vec<String> = id_ranges(ids)
        .iter()
        .map(|r| match r.end - r.start {
            1 => r.start.to_string(),
            _ => format!("{}:{}", r.start, r.end - 1),
        })
        .collect();
    if parts.is_empty() {
        return String::new();
    }
    format!("index {}", parts.join(" "))
}

/// The atoms of `structure` that `text` selects, ascending; blank text selects none (an
/// unset selection parameter).
pub fn indices_of(structure: &Structure, text: &str) -> Result<Vec<u32>, SelectError> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    Ok(Selection::parse(text)?.indices(structure))
}

/// Parses and evaluates in one step.
pub fn select(structure: &Structure, text: &str) -> Result<Vec<bool>, SelectError> {
    Ok(Selection::parse(text)?.evaluate(structure))
}
