//! Name patterns: literal text or shell-style wildcards (`*` any run, `?` one character).

/// A compiled name pattern.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Pattern {
    /// Matches exactly this text.
    Exact(String),
    /// Wildcard pattern, as characters.
    Glob(Vec<char>),
}

impl Pattern {
    /// Compiles a value; quoted values are always literal.
    pub fn new(text: &str, quoted: bool) -> Pattern {
        if !quoted && text.contains(['*', '?']) {
            Pattern::Glob(text.chars().collect())
        } else {
            Pattern::Exact(text.to_string())
        }
    }

    /// Whether `s` matches, case-sensitively.
    pub fn matches(&self, s: &str) -> bool {
        match self {
            Pattern::Exact(e) => e == s,
            Pattern::Glob(g) => glob(g, s, false),
        }
    }

    /// Whether `s` matches, ignoring ASCII case (element symbols).
    pub fn matches_ignore_case(&self, s: &str) -> bool {
        match self {
            Pattern::Exact(e) => e.eq_ignore_ascii_case(s),
            Pattern::Glob(g) => glob(g, s, true),
        }
    }
}

/// Iterative wildcard match with single-star backtracking: O(len(p) · len(s)) worst case.
fn glob(p: &[char], s: &str, fold: bool) -> bool {
    let s: Vec<char> = s.chars().collect();
    let eq = |a: char, b: char| a == b || (fold && a.eq_ignore_ascii_case(&b));
    let (mut pi, mut si) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while si < s.len() {
        if pi < p.len() && (p[pi] == '?' || (p[pi] != '*' && eq(p[pi], s[si]))) {
            pi += 1;
            si += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some((pi, si));
            pi += 1;
        } else if let Some((sp, ss)) = star {
            // Let the last star swallow one more character and retry.
            pi = sp + 1;
            si = ss + 1;
            star = Some((sp, ss + 1));
        } else {
            return false;
        }
    }
    p[pi..].iter().all(|c| *c == '*')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wildcards() {
        let p = |t| Pattern::new(t, false);
        assert!(p("C*").matches("CA"));
        assert!(p("C*").matches("C"));
        assert!(!p("C*").matches("NC"));
        assert!(p("?A").matches("CA"));
        assert!(!p("?A").matches("CAA"));
        assert!(p("*'").matches("O5'"));
        assert!(p("H*1").matches("HG21"));
        assert!(!p("H*1").matches("HG12"));
        assert!(p("*").matches(""));
        assert!(Pattern::new("C*", true).matches("C*"));
        assert!(!Pattern::new("C*", true).matches("CA"));
        assert!(p("fe").matches_ignore_case("Fe"));
        assert!(p("c?").matches_ignore_case("CL"));
    }
}
