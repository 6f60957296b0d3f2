//! Tokenizer of the selection language: words, quoted strings, parentheses, comparison operators.

use super::SelectError;

/// Comparison operator of a numeric property test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cmp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==` or `=`
    Eq,
    /// `!=`
    Ne,
}

impl Cmp {
    /// Applies the comparison.
    pub fn test(self, a: f64, b: f64) -> bool {
        match self {
            Cmp::Lt => a < b,
            Cmp::Le => a <= b,
            Cmp::Gt => a > b,
            Cmp::Ge => a >= b,
            Cmp::Eq => a == b,
            Cmp::Ne => a != b,
        }
    }
}

/// Kind of token.
#[derive(Debug, Clone, PartialEq)]
pub enum TokenKind {
    /// Unquoted word: keyword, value, number or range.
    Word(String),
    /// Double-quoted string, always a value (never a keyword, never a wildcard).
    Quoted(String),
    /// `(`
    Open,
    /// `)`
    Close,
    /// Comparison operator.
    Op(Cmp),
    /// End of input.
    End,
}

/// A token with its byte offset and source text.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    /// What the token is.
    pub kind: TokenKind,
    /// Byte offset of its first character.
    pub position: usize,
    /// Source text as written (empty at the end).
    pub text: String,
}

fn is_word_char(c: char) -> bool {
    !c.is_whitespace() && !matches!(c, '(' | ')' | '"' | '<' | '>' | '=' | '!')
}

/// Splits a selection string into tokens, ending with [`TokenKind::End`].
pub fn tokenize(src: &str) -> Result<Vec<Token>, SelectError> {
    let mut tokens = Vec::new();
    let mut chars = src.char_indices().peekable();
    while let Some(&(pos, c)) = chars.peek() {
        if c.is_whitespace() {
            chars.next();
            continue;
        }
        let single = |kind: TokenKind, len: usize| Token {
            kind,
            position: pos,
            text: src[pos..pos + len].to_string(),
        };
        match c {
            '(' => {
                chars.next();
                tokens.push(single(TokenKind::Open, 1));
            }
            ')' => {
                chars.next();
                tokens.push(single(TokenKind::Close, 1));
            }
            '<' | '>' | '=' | '!' => {
                chars.next();
                let eq_follows = matches!(chars.peek(), Some(&(_, '=')));
                if eq_follows {
                    chars.next();
                }
                let op = match (c, eq_follows) {
                    ('<', false) => Cmp::Lt,
                    ('<', true) => Cmp::Le,
                    ('>', false) => Cmp::Gt,
                    ('>', true) => Cmp::Ge,
                    ('=', _) => Cmp::Eq,
                    ('!', true) => Cmp::Ne,
                    _ => {
                        return Err(SelectError::new(
                            pos,
                            "!",
                            "expected `!=`; use `not` to negate",
                        ))
                    }
                };
                tokens.push(single(TokenKind::Op(op), 1 + eq_follows as usize));
            }
            '"' => {
                chars.next();
                let start = pos + 1;
                let end = loop {
                    match chars.next() {
                        Some((p, '"')) => break p,
                        Some(_) => {}
                        None => {
                            return Err(SelectError::new(
                                pos,
                                &src[pos..],
                                "unterminated quoted string",
                            ))
                        }
                    }
                };
                tokens.push(Token {
                    kind: TokenKind::Quoted(src[start..end].to_string()),
                    position: pos,
                    text: src[pos..=end].to_string(),
                });
            }
            _ => {
                let mut end = pos;
                while let Some(&(p, ch)) = chars.peek() {
                    if !is_word_char(ch) {
                        break;
                    }
                    end = p + ch.len_utf8();
                    chars.next();
                }
                let word = src[pos..end].to_string();
                tokens.push(Token {
                    kind: TokenKind::Word(word.clone()),
                    position: pos,
                    text: word,
                });
            }
        }
    }
    tokens.push(Token {
        kind: TokenKind::End,
        position: src.len(),
        text: String::new(),
    });
    Ok(tokens)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_words_operators_and_strings() {
        let t = tokenize("name O5' and (beta>=30) or resname \"A B\"").unwrap();
        let kinds: Vec<_> = t.iter().map(|t| t.kind.clone()).collect();
        assert_eq!(kinds[1], TokenKind::Word("O5'".into()));
        assert_eq!(kinds[3], TokenKind::Open);
        assert_eq!(kinds[5], TokenKind::Op(Cmp::Ge));
        assert_eq!(t[5].position, 18);
        assert_eq!(kinds[10], TokenKind::Quoted("A B".into()));
        assert_eq!(kinds[11], TokenKind::End);
        assert!(tokenize("name \"CA").is_err());
        assert!(tokenize("beta ! 3").is_err());
    }
}
