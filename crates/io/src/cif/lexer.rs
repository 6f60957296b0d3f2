//! Text CIF 1.1 tokenizer and parser into [`Document`]: data blocks, `_cat.field value` pairs,
//! `loop_`s, quoted and `;` text-field values, `.`/`?` nulls and comments.

use std::path::Path;

use super::doc::{line_of, Block, Category, Column, Document};
use crate::{IoError, Result};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok {
    /// A `_tag`: span without the underscore.
    Tag(usize, usize),
    /// A value span and its null kind (0 value, 1 `.`, 2 `?`).
    Value(usize, usize, u8),
    Loop,
    /// `data_` block: span of the name.
    Data(usize, usize),
    /// `save_`, `global_`, `stop_`: ignored.
    Other,
    Eof,
}

struct Lexer<'a> {
    b: &'a [u8],
    i: usize,
    path: &'a Path,
    /// Start of the last token, for messages.
    tok_start: usize,
}

#[inline]
fn is_ws(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | b'\r')
}

impl<'a> Lexer<'a> {
    fn err(&self, at: usize, msg: &str) -> IoError {
        IoError::at_line(self.path, line_of(self.b, at), msg)
    }

    fn next(&mut self) -> Result<Tok> {
        let b = self.b;
        let n = b.len();
        let mut i = self.i;
        loop {
            while i < n && is_ws(b[i]) {
                i += 1;
            }
            if i < n && b[i] == b'#' {
                i = memchr::memchr(b'\n', &b[i..]).map_or(n, |k| i + k);
                continue;
            }
            break;
        }
        self.tok_start = i;
        if i >= n {
            self.i = n;
            return Ok(Tok::Eof);
        }
        let c = b[i];
        if c == b';' && (i == 0 || b[i - 1] == b'\n') {
            let start = i + 1;
            let mut j = start;
            loop {
                match memchr::memchr(b'\n', &b[j..]) {
                    Some(k) => {
                        let nl = j + k;
                        if b.get(nl + 1) == Some(&b';') {
                            let end = if nl > start && b[nl - 1] == b'\r' {
                                nl - 1
                            } else {
                                nl
                            };
                            self.i = nl + 2;
                            return Ok(Tok::Value(start, end.max(start), 0));
                        }
                        j = nl + 1;
                    }
                    None => return Err(self.err(i, "unterminated ';' text field")),
                }
            }
        }
        if c == b'\'' || c == b'"' {
            // CIF 1.1: a quote ends the value only when followed by whitespace.
            let start = i + 1;
            let mut j = start;
            while j < n {
                let d = b[j];
                if d == b'\n' || d == b'\r' {
                    break;
                }
                if d == c && (j + 1 >= n || is_ws(b[j + 1])) {
                    self.i = j + 1;
                    return Ok(Tok::Value(start, j, 0));
                }
                j += 1;
            }
            return Err(self.err(i, "unterminated quoted value"));
        }
        let start = i;
        while i < n && !is_ws(b[i]) {
            i += 1;
        }
        self.i = i;
        let w = &b[start..i];
        if c == b'_' {
            return Ok(Tok::Tag(start + 1, i));
        }
        if w.len() == 1 {
            match c {
                b'.' => return Ok(Tok::Value(start, i, 1)),
                b'?' => return Ok(Tok::Value(start, i, 2)),
                _ => {}
            }
        }
        if w.len() >= 5 && matches!(c | 0x20, b'l' | b'd' | b's' | b'g') {
            if w.eq_ignore_ascii_case(b"loop_") {
                return Ok(Tok::Loop);
            }
            if w.len() >= 5 && w[..5].eq_ignore_ascii_case(b"data_") {
                return Ok(Tok::Data(start + 5, i));
            }
            if (w.len() >= 5 && w[..5].eq_ignore_ascii_case(b"save_"))
                || w.eq_ignore_ascii_case(b"global_")
                || w.eq_ignore_ascii_case(b"stop_")
            {
                return Ok(Tok::Other);
            }
        }
        Ok(Tok::Value(start, i, 0))
    }
}

/// Splits `cat.field` into lower-case category and field names.
fn split_tag(tag: &[u8]) -> (String, String) {
    let s = String::from_utf8_lossy(tag).to_ascii_lowercase();
    match s.find('.') {
        Some(p) => (s[..p].to_string(), s[p + 1..].to_string()),
        None => (s, String::new()),
    }
}

/// Parses text CIF into blocks, categories and columns (values stay spans into `bytes`).
pub fn parse<'a>(bytes: &'a [u8], path: &'a Path) -> Result<Document<'a>> {
    if bytes.len() > u32::MAX as usize {
        return Err(IoError::whole(
            path,
            "text CIF files over 4 GiB are not supported",
        ));
    }
    let mut lx = Lexer {
        b: bytes,
        i: 0,
        path,
        tok_start: 0,
    };
    let mut doc = Document::default();
    let mut tok = lx.next()?;
    // Index of the category collecting `_cat.field value` pairs.
    let mut pair_cat: Option<usize> = None;
    loop {
        match tok {
            Tok::Eof => break,
            Tok::Data(a, b) => {
                doc.blocks.push(Block {
                    name: String::from_utf8_lossy(&bytes[a..b]).into_owned(),
                    categories: Vec::new(),
                });
                pair_cat = None;
                tok = lx.next()?;
            }
            Tok::Other => tok = lx.next()?,
            Tok::Tag(a, b) => {
                let at = lx.tok_start;
                let (cat, field) = split_tag(&bytes[a..b]);
                let v = lx.next()?;
                let Tok::Value(va, vb, null) = v else {
                    return Err(lx.err(at, &format!("tag _{cat}.{field} has no value")));
                };
                let block = current_block(&mut doc);
                let idx = match pair_cat {
                    Some(k) if block.categories[k].name == cat => k,
                    _ => {
                        let existing = block.categories.iter().position(|c| {
                            c.name == cat && c.rows() == 1 && !c.fields.contains(&field)
                        });
                        existing.unwrap_or_else(|| {
                            block.categories.push(Category {
                                name: cat.clone(),
                                ..Default::default()
                            });
                            block.categories.len() - 1
                        })
                    }
                };
                pair_cat = Some(idx);
                let c = &mut block.categories[idx];
                if c.fields.contains(&field) {
                    return Err(lx.err(at, &format!("tag _{cat}.{field} given twice")));
                }
                let mut col = Column::text(bytes);
                col.push_span(va, vb, null);
                c.fields.push(field);
                c.columns.push(col);
                tok = lx.next()?;
            }
            Tok::Loop => {
                pair_cat = None;
                let loop_at = lx.tok_start;
                let mut cat_name: Option<String> = None;
                let mut fields = Vec::new();
                tok = lx.next()?;
                while let Tok::Tag(a, b) = tok {
                    let (cat, field) = split_tag(&bytes[a..b]);
                    match &cat_name {
                        None => cat_name = Some(cat),
                        Some(c) if *c != cat => {
                            return Err(lx.err(
                                lx.tok_start,
                                &format!("loop mixes categories _{c} and _{cat}"),
                            ))
                        }
                        _ => {}
                    }
                    fields.push(field);
                    tok = lx.next()?;
                }
                let Some(cat_name) = cat_name else {
                    return Err(lx.err(loop_at, "loop_ without tags"));
                };
                let k = fields.len();
                let mut columns: Vec<Column> = (0..k).map(|_| Column::text(bytes)).collect();
                let mut j = 0;
                let mut count = 0usize;
                while let Tok::Value(a, b, null) = tok {
                    columns[j].push_span(a, b, null);
                    j += 1;
                    if j == k {
                        j = 0;
                    }
                    count += 1;
                    tok = lx.next()?;
                }
                if j != 0 {
                    return Err(lx.err(
                        loop_at,
                        &format!(
                            "loop of _{cat_name} has {count} values, not a multiple of its {k} tags"
                        ),
                    ));
                }
                current_block(&mut doc).categories.push(Category {
                    name: cat_name,
                    fields,
                    columns,
                });
            }
            Tok::Value(..) => {
                return Err(lx.err(lx.tok_start, "value without a tag"));
            }
        }
    }
    Ok(doc)
}

fn current_block<'d, 'a>(doc: &'d mut Document<'a>) -> &'d mut Block<'a> {
    if doc.blocks.is_empty() {
        doc.blocks.push(Block::default());
    }
    doc.blocks.last_mut().expect("a block was just ensured")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_loops() {
        let text = b"data_x\n_a.b 'it''s'\n_a.c \"q\"x\" # c\nloop_\n_l.x\n_l.y\n1 . ? ;multi\nline\n;\n_z.t ;x\n";
        let doc = parse(text, Path::new("t.cif"));
        assert!(doc.is_err());
        let text =
            b"data_x\n_a.b 'it's'\n_a.c \"q\"x\" # c\nloop_\n_l.x\n_l.y\n1 . ? \n;multi\nline\n;\n";
        let doc = parse(text, Path::new("t.cif")).unwrap();
        let b = &doc.blocks[0];
        assert_eq!(b.name, "x");
        let a = b.category("a").unwrap();
        assert_eq!(a.column("b").unwrap().str(0), "it's");
        assert_eq!(a.column("c").unwrap().str(0), "q\"x");
        let l = b.category("l").unwrap();
        assert_eq!(l.rows(), 2);
        assert_eq!(l.column("x").unwrap().int(0), Some(1));
        assert!(l.column("y").unwrap().is_null(0));
        assert!(l.column("x").unwrap().is_null(1));
        assert_eq!(l.column("y").unwrap().str(1), "multi\nline");
    }

    #[test]
    fn unterminated() {
        let e = parse(b"data_x\n_a.b 'oops\n", Path::new("t.cif")).unwrap_err();
        assert_eq!(e.location, crate::Location::Line(2));
        let e = parse(b"data_x\n_a.b\n;never\nclosed\n", Path::new("t.cif")).unwrap_err();
        assert_eq!(e.location, crate::Location::Line(3));
        let e = parse(b"data_x\nloop_\n_a.b\n_a.c\n1 2 3\n", Path::new("t.cif")).unwrap_err();
        assert_eq!(e.location, crate::Location::Line(2));
    }
}
