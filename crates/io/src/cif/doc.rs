//! The category/column model shared by text CIF and BinaryCIF, so mmCIF conversion is written once.

use std::borrow::Cow;
use std::path::Path;

use super::num::{parse_f64, parse_i64};
use crate::{IoError, Location};

/// A parsed CIF file: its data blocks.
#[derive(Debug, Default)]
pub struct Document<'a> {
    /// Data blocks in file order.
    pub blocks: Vec<Block<'a>>,
}

/// One `data_` block: named categories of columns.
#[derive(Debug, Default)]
pub struct Block<'a> {
    /// Block name (after `data_`).
    pub name: String,
    /// Categories in file order.
    pub categories: Vec<Category<'a>>,
}

impl<'a> Block<'a> {
    /// The category named `name` (lower case, without the leading `_`), if present.
    pub fn category(&self, name: &str) -> Option<&Category<'a>> {
        self.categories.iter().find(|c| c.name == name)
    }
}

/// A category: equally long columns, one per field.
#[derive(Debug, Default)]
pub struct Category<'a> {
    /// Category name in lower case, without the leading `_` (e.g. `atom_site`).
    pub name: String,
    /// Field names in lower case (e.g. `cartn_x`).
    pub fields: Vec<String>,
    /// Columns, parallel to `fields`.
    pub columns: Vec<Column<'a>>,
}

impl<'a> Category<'a> {
    /// The column of field `name` (lower case), if present.
    pub fn column(&self, name: &str) -> Option<&Column<'a>> {
        self.fields
            .iter()
            .position(|f| f == name)
            .map(|i| &self.columns[i])
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.len())
    }
}

/// Column values: text spans into the source, or decoded BinaryCIF arrays.
#[derive(Debug)]
pub enum ColumnData<'a> {
    /// Text CIF: `(start, end)` byte spans into `src`.
    Text {
        /// The whole file.
        src: &'a [u8],
        /// Value spans.
        spans: Vec<(u32, u32)>,
    },
    /// Integers.
    Int(Vec<i64>),
    /// Floats.
    Float(Vec<f64>),
    /// Strings as BinaryCIF stores them: one buffer, offsets, and an index per row (< 0: none).
    Str {
        /// All distinct strings concatenated.
        data: String,
        /// String `k` is `data[offsets[k]..offsets[k + 1]]`.
        offsets: Vec<usize>,
        /// String index of each row.
        index: Vec<i64>,
    },
}

/// One column, with its null mask (0 value present, 1 `.` not applicable, 2 `?` unknown).
#[derive(Debug)]
pub struct Column<'a> {
    /// The values.
    pub data: ColumnData<'a>,
    /// Null mask, `None` when every value is present.
    pub mask: Option<Vec<u8>>,
    /// Where the column's data starts in a binary file (for messages).
    pub byte_offset: Option<u64>,
}

impl<'a> Column<'a> {
    /// An empty text column over `src`.
    pub(crate) fn text(src: &'a [u8]) -> Self {
        Column {
            data: ColumnData::Text {
                src,
                spans: Vec::new(),
            },
            mask: None,
            byte_offset: None,
        }
    }

    /// Appends a text value; `null` is 0, 1 (`.`) or 2 (`?`).
    #[inline]
    pub(crate) fn push_span(&mut self, start: usize, end: usize, null: u8) {
        if let ColumnData::Text { spans, .. } = &mut self.data {
            if null != 0 && self.mask.is_none() {
                self.mask = Some(vec![0; spans.len()]);
            }
            if let Some(m) = &mut self.mask {
                m.push(null);
            }
            spans.push((start as u32, end as u32));
        }
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        match &self.data {
            ColumnData::Text { spans, .. } => spans.len(),
            ColumnData::Int(v) => v.len(),
            ColumnData::Float(v) => v.len(),
            ColumnData::Str { index, .. } => index.len(),
        }
    }

    /// Whether the column has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether value `i` is `.` or `?` (or missing).
    #[inline]
    pub fn is_null(&self, i: usize) -> bool {
        match &self.mask {
            Some(m) => m.get(i).is_none_or(|&k| k != 0),
            None => i >= self.len(),
        }
    }

    /// Value `i` as bytes, when it is stored as text; empty for null values.
    #[inline]
    pub fn bytes(&self, i: usize) -> &[u8] {
        if self.is_null(i) {
            return &[];
        }
        match &self.data {
            ColumnData::Text { src, spans } => {
                let (a, b) = spans[i];
                src.get(a as usize..b as usize).unwrap_or(&[])
            }
            ColumnData::Str {
                data,
                offsets,
                index,
            } => {
                let k = index[i];
                if k < 0 || (k as usize) + 1 >= offsets.len() {
                    return &[];
                }
                let (a, b) = (offsets[k as usize], offsets[k as usize + 1]);
                data.as_bytes().get(a..b).unwrap_or(&[])
            }
            _ => &[],
        }
    }

    /// Value `i` as a string; empty for null values.
    pub fn str(&self, i: usize) -> Cow<'_, str> {
        if self.is_null(i) {
            return Cow::Borrowed("");
        }
        match &self.data {
            ColumnData::Int(v) => Cow::Owned(v[i].to_string()),
            ColumnData::Float(v) => Cow::Owned(v[i].to_string()),
            _ => String::from_utf8_lossy(self.bytes(i)),
        }
    }

    /// First character of value `i`, `' '` for null or empty values.
    pub fn char(&self, i: usize) -> char {
        match &self.data {
            ColumnData::Int(_) | ColumnData::Float(_) => self.str(i).chars().next().unwrap_or(' '),
            _ => match self.bytes(i).first() {
                Some(&c) if c.is_ascii() => c as char,
                Some(_) => self.str(i).chars().next().unwrap_or(' '),
                None => ' ',
            },
        }
    }

    /// Value `i` as an integer, `None` when null or not a number.
    #[inline]
    pub fn int(&self, i: usize) -> Option<i64> {
        if self.is_null(i) {
            return None;
        }
        match &self.data {
            ColumnData::Int(v) => Some(v[i]),
            ColumnData::Float(v) => {
                let f = v[i];
                (f.fract() == 0.0 && f.abs() < 9e18).then_some(f as i64)
            }
            _ => parse_i64(self.bytes(i)),
        }
    }

    /// Value `i` as a float (a trailing standard uncertainty `1.23(4)` is ignored).
    #[inline]
    pub fn float(&self, i: usize) -> Option<f64> {
        if self.is_null(i) {
            return None;
        }
        match &self.data {
            ColumnData::Int(v) => Some(v[i] as f64),
            ColumnData::Float(v) => Some(v[i]),
            _ => {
                let b = self.bytes(i);
                match b.iter().position(|&c| c == b'(') {
                    Some(p) if b.last() == Some(&b')') => parse_f64(&b[..p]),
                    _ => parse_f64(b),
                }
            }
        }
    }

    /// Where value `i` is in the file, for messages.
    pub fn location(&self, i: usize) -> Location {
        match &self.data {
            ColumnData::Text { src, spans } => match spans.get(i) {
                Some(&(a, _)) => Location::Line(line_of(src, a as usize)),
                None => Location::None,
            },
            _ => self.byte_offset.map_or(Location::None, Location::Byte),
        }
    }

    /// An error about value `i`.
    pub fn error(&self, path: &Path, i: usize, msg: impl Into<String>) -> IoError {
        match self.location(i) {
            Location::Line(l) => IoError::at_line(path, l, msg),
            Location::Byte(b) => IoError::at_byte(path, b, msg),
            Location::None => IoError::whole(path, msg),
        }
    }
}

/// 1-based line number of byte `offset`.
pub(crate) fn line_of(src: &[u8], offset: usize) -> u64 {
    memchr::memchr_iter(b'\n', &src[..offset.min(src.len())]).count() as u64 + 1
}
