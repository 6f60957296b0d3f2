//! Number parsing straight from byte slices, shared by the PDB and CIF readers.

const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Trims ASCII spaces and tabs on both sides.
pub(crate) fn trim(b: &[u8]) -> &[u8] {
    let mut s = 0;
    let mut e = b.len();
    while s < e && (b[s] == b' ' || b[s] == b'\t') {
        s += 1;
    }
    while e > s && (b[e - 1] == b' ' || b[e - 1] == b'\t' || b[e - 1] == b'\r') {
        e -= 1;
    }
    &b[s..e]
}

/// Parses a decimal float (surrounding blanks allowed), `None` when it is not one.
pub(crate) fn parse_f64(b: &[u8]) -> Option<f64> {
    let b = trim(b);
    let mut i = 0;
    let neg = match b.first()? {
        b'-' => {
            i = 1;
            true
        }
        b'+' => {
            i = 1;
            false
        }
        _ => false,
    };
    let mut mant: u64 = 0;
    let mut digits = 0u32;
    let mut exp: i32 = 0;
    let mut any = false;
    while i < b.len() && b[i].is_ascii_digit() {
        if digits < 19 {
            mant = mant * 10 + (b[i] - b'0') as u64;
            if mant != 0 {
                digits += 1;
            }
        } else {
            exp += 1;
        }
        i += 1;
        any = true;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            if digits < 19 {
                mant = mant * 10 + (b[i] - b'0') as u64;
                if mant != 0 {
                    digits += 1;
                }
                exp -= 1;
            }
            i += 1;
            any = true;
        }
    }
    if !any {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        let mut eneg = false;
        if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
            eneg = b[i] == b'-';
            i += 1;
        }
        let start = i;
        let mut e: i32 = 0;
        while i < b.len() && b[i].is_ascii_digit() {
            e = e.saturating_mul(10).saturating_add((b[i] - b'0') as i32);
            i += 1;
        }
        if i == start {
            return None;
        }
        exp = exp.saturating_add(if eneg { -e } else { e });
    }
    if i != b.len() {
        return None;
    }
    let v = if digits <= 15 && (-22..=22).contains(&exp) {
        let m = mant as f64;
        if exp >= 0 {
            m * POW10[exp as usize]
        } else {
            m / POW10[(-exp) as usize]
        }
    } else {
        // Rare long or extreme numbers: let the standard library round them correctly.
        std::str::from_utf8(b).ok()?.parse::<f64>().ok()?.abs()
    };
    Some(if neg { -v } else { v })
}

/// Parses a float as `f32`.
pub(crate) fn parse_f32(b: &[u8]) -> Option<f32> {
    parse_f64(b).map(|v| v as f32)
}

/// Parses a decimal integer (surrounding blanks allowed).
pub(crate) fn parse_i64(b: &[u8]) -> Option<i64> {
    let b = trim(b);
    let (neg, digits) = match b.first()? {
        b'-' => (true, &b[1..]),
        b'+' => (false, &b[1..]),
        _ => (false, b),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut v: i64 = 0;
    for &c in digits {
        if !c.is_ascii_digit() {
            return None;
        }
        v = v * 10 + (c - b'0') as i64;
    }
    Some(if neg { -v } else { v })
}

/// Looks an element up from a symbol as written in a file, fast for the common organic ones.
pub(crate) fn element_from_symbol(b: &[u8]) -> Option<ferromol_data::Element> {
    use ferromol_data::Element;
    let b = trim(b);
    match b {
        b"C" | b"c" => Some(Element::C),
        b"N" | b"n" => Some(Element::N),
        b"O" | b"o" => Some(Element::O),
        b"H" | b"h" => Some(Element::H),
        b"S" | b"s" => Some(Element::S),
        b"P" | b"p" => Some(Element::P),
        _ if b.is_empty() || b.len() > 3 => None,
        _ => Element::from_symbol(std::str::from_utf8(b).ok()?),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats() {
        for s in [
            "1.5",
            "-0.25",
            " 12.345 ",
            "1e3",
            "-1.5E-2",
            "3.",
            ".5",
            "123456789.123456789",
        ] {
            let want: f64 = s.trim().parse().unwrap();
            assert!((parse_f64(s.as_bytes()).unwrap() - want).abs() <= want.abs() * 1e-15);
        }
        for s in ["", "-", ".", "1.2.3", "abc", "1e", "1x"] {
            assert!(parse_f64(s.as_bytes()).is_none(), "{s}");
        }
        assert_eq!(parse_i64(b" -42"), Some(-42));
        assert_eq!(parse_i64(b"4a"), None);
    }
}
