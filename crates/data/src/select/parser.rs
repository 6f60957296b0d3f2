//! Recursive-descent parser: tokens → selection tree.
//!
//! Precedence, loosest first: `or`, `and`, then the prefix forms. `not` applies to the single
//! term after it; `within … of`, `around`, `same … as`, `byres` and `bychain` take everything to
//! their right up to the closing parenthesis (as in VMD and MDAnalysis).

use super::lexer::{Cmp, Token, TokenKind};
use super::pattern::Pattern;
use super::SelectError;

/// Boolean atom properties that take no value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Flag {
    Protein,
    Nucleic,
    Water,
    Ion,
    Hetero,
    Backbone,
    Sidechain,
    Hydrogen,
}

/// Text properties matched against name patterns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TextField {
    Name,
    ResName,
    Chain,
    Segment,
    Element,
    AltLoc,
}

/// Integer properties matched against values and ranges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum IntField {
    /// Residue sequence number (author numbering, with optional insertion code).
    ResId,
    /// Atom index, 0-based.
    Index,
    /// Atom serial number from the file.
    Serial,
    /// Model number from the file.
    Model,
    /// Residue index, 0-based.
    ResidueIndex,
}

/// Real-valued properties for comparisons.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FloatField {
    X,
    Y,
    Z,
    Occupancy,
    Beta,
}

/// Grouping level of `same … as`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Level {
    Residue,
    Chain,
    Segment,
    Model,
}

/// Inclusive integer range, optionally restricted to one insertion code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct IntRange {
    pub lo: i64,
    pub hi: i64,
    pub icode: Option<char>,
}

/// Test applied to a real-valued property.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum FloatTest {
    Compare(Cmp, f64),
    Ranges(Vec<(f64, f64)>),
}

/// The selection tree.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Node {
    All,
    Nothing,
    Flag(Flag),
    Text(TextField, Vec<Pattern>),
    Int(IntField, Vec<IntRange>),
    Float(FloatField, FloatTest),
    Not(Box<Node>),
    And(Box<Node>, Box<Node>),
    Or(Box<Node>, Box<Node>),
    /// Atoms within `distance` of the inner selection; `exclude` drops the inner atoms themselves.
    Within {
        distance: f32,
        exclude: bool,
        inner: Box<Node>,
    },
    Same(Level, Box<Node>),
}

/// Operator words: they end value lists and can never be values unless quoted.
const OPERATORS: &[&str] = &[
    "and", "or", "not", "within", "exwithin", "around", "same", "byres", "bychain", "of", "as",
    "to", "prop",
];

fn flag(word: &str) -> Option<Node> {
    Some(match word {
        "all" | "everything" => Node::All,
        "none" | "nothing" => Node::Nothing,
        "protein" => Node::Flag(Flag::Protein),
        "nucleic" => Node::Flag(Flag::Nucleic),
        "water" | "waters" => Node::Flag(Flag::Water),
        "ion" | "ions" => Node::Flag(Flag::Ion),
        "hetero" | "het" => Node::Flag(Flag::Hetero),
        "backbone" => Node::Flag(Flag::Backbone),
        "sidechain" => Node::Flag(Flag::Sidechain),
        "hydrogen" => Node::Flag(Flag::Hydrogen),
        _ => return None,
    })
}

fn text_field(word: &str) -> Option<TextField> {
    Some(match word {
        "name" => TextField::Name,
        "resname" => TextField::ResName,
        "chain" | "chainid" => TextField::Chain,
        "segid" | "segname" => TextField::Segment,
        "element" => TextField::Element,
        "altloc" => TextField::AltLoc,
        _ => return None,
    })
}

fn int_field(word: &str) -> Option<IntField> {
    Some(match word {
        "resid" | "resnum" | "resseq" => IntField::ResId,
        "index" => IntField::Index,
        "serial" => IntField::Serial,
        "model" => IntField::Model,
        "residue" | "resindex" => IntField::ResidueIndex,
        _ => return None,
    })
}

fn float_field(word: &str) -> Option<FloatField> {
    Some(match word {
        "x" => FloatField::X,
        "y" => FloatField::Y,
        "z" => FloatField::Z,
        "occupancy" | "occ" => FloatField::Occupancy,
        "beta" | "bfactor" | "tempfactor" => FloatField::Beta,
        _ => return None,
    })
}

/// Whether an unquoted word is reserved (operator, flag or property keyword).
fn is_keyword(word: &str) -> bool {
    OPERATORS.contains(&word)
        || flag(word).is_some()
        || text_field(word).is_some()
        || int_field(word).is_some()
        || float_field(word).is_some()
}

/// Deepest nesting of `not`, parentheses, `within`, `same … as` and `by…` accepted: the parser,
/// the evaluator and dropping the tree all recurse, so unbounded nesting overflows the stack.
const MAX_DEPTH: usize = 200;

/// Parser state over a token list.
pub(crate) struct Parser {
    tokens: Vec<Token>,
    at: usize,
    depth: usize,
}

/// Joins operands with `op` as a balanced tree, so long `and`/`or` chains stay shallow.
fn balanced(mut items: Vec<Node>, op: fn(Box<Node>, Box<Node>) -> Node) -> Node {
    while items.len() > 1 {
        let mut next = Vec::with_capacity(items.len().div_ceil(2));
        let mut it = items.into_iter();
        while let Some(a) = it.next() {
            next.push(match it.next() {
                Some(b) => op(Box::new(a), Box::new(b)),
                None => a,
            });
        }
        items = next;
    }
    items.pop().expect("at least one operand")
}

impl Parser {
    pub fn new(tokens: Vec<Token>) -> Parser {
        Parser {
            tokens,
            at: 0,
            depth: 0,
        }
    }

    fn peek(&self) -> &Token {
        &self.tokens[self.at.min(self.tokens.len() - 1)]
    }

    fn bump(&mut self) -> Token {
        let t = self.peek().clone();
        if self.at < self.tokens.len() - 1 {
            self.at += 1;
        }
        t
    }

    fn peek_word(&self) -> Option<&str> {
        match &self.peek().kind {
            TokenKind::Word(w) => Some(w.as_str()),
            _ => None,
        }
    }

    fn error(&self, token: &Token, message: impl Into<String>) -> SelectError {
        let shown = if token.kind == TokenKind::End {
            "end of input"
        } else {
            &token.text
        };
        SelectError::new(token.position, shown, message)
    }

    /// Parses a whole selection, requiring all input to be consumed.
    pub fn parse_all(&mut self) -> Result<Node, SelectError> {
        if self.peek().kind == TokenKind::End {
            return Err(self.error(self.peek(), "empty selection"));
        }
        let node = self.parse_or()?;
        let t = self.peek().clone();
        match t.kind {
            TokenKind::End => Ok(node),
            TokenKind::Close => Err(self.error(&t, "unbalanced `)`")),
            _ => Err(self.error(&t, "expected `and`, `or` or end of selection")),
        }
    }

    fn parse_or(&mut self) -> Result<Node, SelectError> {
        let mut terms = vec![self.parse_and()?];
        while self.peek_word() == Some("or") {
            self.bump();
            terms.push(self.parse_and()?);
        }
        Ok(balanced(terms, Node::Or))
    }

    fn parse_and(&mut self) -> Result<Node, SelectError> {
        let mut terms = vec![self.parse_unary()?];
        while self.peek_word() == Some("and") {
            self.bump();
            terms.push(self.parse_unary()?);
        }
        Ok(balanced(terms, Node::And))
    }

    fn parse_unary(&mut self) -> Result<Node, SelectError> {
        if self.depth >= MAX_DEPTH {
            let t = self.peek().clone();
            return Err(self.error(&t, format!("selection nested deeper than {MAX_DEPTH}")));
        }
        self.depth += 1;
        let node = self.parse_term();
        self.depth -= 1;
        node
    }

    fn parse_term(&mut self) -> Result<Node, SelectError> {
        let t = self.peek().clone();
        let word = match &t.kind {
            TokenKind::Word(w) => w.clone(),
            TokenKind::Open => {
                self.bump();
                let inner = self.parse_or()?;
                let close = self.peek().clone();
                if close.kind != TokenKind::Close {
                    return Err(self.error(
                        &close,
                        format!("expected `)` to close `(` at byte {}", t.position),
                    ));
                }
                self.bump();
                return Ok(inner);
            }
            TokenKind::End => return Err(self.error(&t, "selection ends where a term is expected")),
            _ => return Err(self.error(&t, "expected a selection keyword")),
        };
        self.bump();
        match word.as_str() {
            "not" => Ok(Node::Not(Box::new(self.parse_unary()?))),
            "within" | "exwithin" | "around" => {
                let distance = self.distance(&t)?;
                let of = self.peek_word() == Some("of");
                if of {
                    self.bump();
                } else if word != "around" {
                    return Err(self.error(self.peek(), format!("expected `of` after `{word} D`")));
                }
                Ok(Node::Within {
                    distance,
                    exclude: word != "within",
                    inner: Box::new(self.parse_or()?),
                })
            }
            "same" => {
                let lt = self.bump();
                let level = match &lt.kind {
                    TokenKind::Word(w) => match w.as_str() {
                        "residue" => Level::Residue,
                        "chain" => Level::Chain,
                        "segid" | "segment" => Level::Segment,
                        "model" => Level::Model,
                        _ => return Err(self.error(&lt, "expected residue, chain, segid or model")),
                    },
                    _ => return Err(self.error(&lt, "expected residue, chain, segid or model")),
                };
                let as_ = self.bump();
                if as_.kind != TokenKind::Word("as".into()) {
                    return Err(self.error(&as_, "expected `as`"));
                }
                Ok(Node::Same(level, Box::new(self.parse_or()?)))
            }
            "byres" => Ok(Node::Same(Level::Residue, Box::new(self.parse_or()?))),
            "bychain" => Ok(Node::Same(Level::Chain, Box::new(self.parse_or()?))),
            "prop" => {
                let ft = self.bump();
                match &ft.kind {
                    TokenKind::Word(w) if float_field(w).is_some() => {
                        self.float_test(&ft, float_field(w).unwrap())
                    }
                    _ => Err(self.error(&ft, "expected x, y, z, occupancy or beta after `prop`")),
                }
            }
            w => {
                if let Some(node) = flag(w) {
                    Ok(node)
                } else if let Some(f) = text_field(w) {
                    let patterns = self.values(&t)?;
                    let patterns = patterns
                        .into_iter()
                        .map(|(v, quoted)| Pattern::new(&v, quoted))
                        .collect();
                    Ok(Node::Text(f, patterns))
                } else if let Some(f) = int_field(w) {
                    Ok(Node::Int(f, self.int_ranges(&t)?))
                } else if let Some(f) = float_field(w) {
                    self.float_test(&t, f)
                } else if OPERATORS.contains(&w) {
                    Err(self.error(&t, format!("`{w}` cannot start a selection term")))
                } else {
                    Err(self.error(&t, format!("unknown keyword `{w}`")))
                }
            }
        }
    }

    /// A non-negative distance after `within`.
    fn distance(&mut self, kw: &Token) -> Result<f32, SelectError> {
        let t = self.bump();
        let text = match &t.kind {
            TokenKind::Word(w) => w.clone(),
            _ => return Err(self.error(&t, format!("expected a distance after `{}`", kw.text))),
        };
        match text.parse::<f32>() {
            Ok(d) if d.is_finite() && d >= 0.0 => Ok(d),
            _ => Err(self.error(&t, "expected a non-negative distance in Å")),
        }
    }

    /// The value list after a keyword: words up to the next keyword, `)` or end; at least one.
    fn values(&mut self, kw: &Token) -> Result<Vec<(String, bool)>, SelectError> {
        let mut out = Vec::new();
        loop {
            match &self.peek().kind {
                TokenKind::Word(w) if !is_keyword(w) => out.push((w.clone(), false)),
                TokenKind::Quoted(q) => out.push((q.clone(), true)),
                _ => break,
            }
            self.bump();
        }
        if out.is_empty() {
            let t = self.peek().clone();
            let hint = match &t.kind {
                TokenKind::Word(_) => " (quote a keyword to use it as a value)",
                _ => "",
            };
            return Err(self.error(&t, format!("expected a value after `{}`{hint}", kw.text)));
        }
        Ok(out)
    }

    fn int_ranges(&mut self, kw: &Token) -> Result<Vec<IntRange>, SelectError> {
        let mut out: Vec<IntRange> = Vec::new();
        loop {
            let t = self.peek().clone();
            let text = match &t.kind {
                TokenKind::Word(w) if w == "to" && !out.is_empty() => {
                    self.bump();
                    let hi_t = self.bump();
                    let hi = match &hi_t.kind {
                        TokenKind::Word(w) => parse_int(w),
                        _ => None,
                    }
                    .ok_or_else(|| self.error(&hi_t, "expected an integer after `to`"))?;
                    let last = out.last_mut().expect("checked non-empty");
                    last.hi = hi;
                    last.icode = None;
                    continue;
                }
                TokenKind::Word(w) if !is_keyword(w) => w.clone(),
                TokenKind::Quoted(q) => q.clone(),
                _ => break,
            };
            self.bump();
            out.push(parse_int_range(&text).ok_or_else(|| {
                self.error(
                    &t,
                    format!("expected an integer or range after `{}`", kw.text),
                )
            })?);
        }
        if out.is_empty() {
            return Err(self.error(self.peek(), format!("expected a value after `{}`", kw.text)));
        }
        Ok(out)
    }

    fn float_test(&mut self, kw: &Token, field: FloatField) -> Result<Node, SelectError> {
        if let TokenKind::Op(op) = self.peek().kind {
            self.bump();
            let t = self.bump();
            let v = match &t.kind {
                TokenKind::Word(w) => w.parse::<f64>().ok(),
                _ => None,
            }
            .ok_or_else(|| self.error(&t, "expected a number after the comparison"))?;
            return Ok(Node::Float(field, FloatTest::Compare(op, v)));
        }
        let mut ranges: Vec<(f64, f64)> = Vec::new();
        loop {
            let t = self.peek().clone();
            match &t.kind {
                TokenKind::Word(w) if w == "to" && !ranges.is_empty() => {
                    self.bump();
                    let hi_t = self.bump();
                    let hi = match &hi_t.kind {
                        TokenKind::Word(w) => w.parse::<f64>().ok(),
                        _ => None,
                    }
                    .ok_or_else(|| self.error(&hi_t, "expected a number after `to`"))?;
                    ranges.last_mut().expect("checked non-empty").1 = hi;
                }
                TokenKind::Word(w) if !is_keyword(w) => {
                    let r = match w.split_once(':') {
                        Some((a, b)) => a.parse().ok().zip(b.parse().ok()),
                        None => w.parse().ok().map(|v| (v, v)),
                    };
                    ranges.push(r.ok_or_else(|| self.error(&t, "expected a number or range"))?);
                    self.bump();
                }
                _ => break,
            }
        }
        if ranges.is_empty() {
            return Err(self.error(
                self.peek(),
                format!("expected a comparison or value after `{}`", kw.text),
            ));
        }
        Ok(Node::Float(field, FloatTest::Ranges(ranges)))
    }
}

fn parse_int(s: &str) -> Option<i64> {
    s.parse().ok()
}

/// `10`, `10A` (insertion code), `10:20`, `10-20`, `-5--1`.
fn parse_int_range(s: &str) -> Option<IntRange> {
    // A leading '-' is a sign, so a '-' separator is searched from the second character on.
    let first = s.chars().next().map_or(0, char::len_utf8);
    let split = s
        .find(':')
        .or_else(|| s[first..].find('-').map(|p| p + first));
    if let Some(p) = split {
        let lo = parse_int(&s[..p])?;
        let hi = parse_int(&s[p + 1..])?;
        return Some(IntRange {
            lo,
            hi,
            icode: None,
        });
    }
    if let Some(v) = parse_int(s) {
        return Some(IntRange {
            lo: v,
            hi: v,
            icode: None,
        });
    }
    let last = s.chars().last()?;
    if last.is_ascii_alphabetic() {
        let v = parse_int(&s[..s.len() - 1])?;
        return Some(IntRange {
            lo: v,
            hi: v,
            icode: Some(last),
        });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn int_ranges() {
        let r = |s| parse_int_range(s).map(|r| (r.lo, r.hi, r.icode));
        assert_eq!(r("10"), Some((10, 10, None)));
        assert_eq!(r("10:20"), Some((10, 20, None)));
        assert_eq!(r("10-20"), Some((10, 20, None)));
        assert_eq!(r("-5--1"), Some((-5, -1, None)));
        assert_eq!(r("-5"), Some((-5, -5, None)));
        assert_eq!(r("52A"), Some((52, 52, Some('A'))));
        assert_eq!(r("CA"), None);
        assert_eq!(r("10:"), None);
    }
}
