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

/// Powers of ten up to 10^7, all exact in `f32`.
const POW10_F32: [f32; 8] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7];

/// Parses a float as `f32`.
#[inline]
pub(crate) fn parse_f32(b: &[u8]) -> Option<f32> {
    // PDB coordinates, occupancies and B-factors (`%8.3f`, `%6.2f`) are short plain decimals:
    // a single pass suffices, and the general parser is only the fallback.
    short_decimal_f32(b).or_else(|| parse_f64(b).map(|v| v as f32))
}

/// A blank-padded `[-]digits[.digits]` with at most 7 digits, or `None` for anything else
/// (other forms go to the general parser). With at most 7 digits the mantissa and the power
/// of ten are exact in `f32`, so one IEEE division rounds the decimal correctly.
#[inline]
fn short_decimal_f32(b: &[u8]) -> Option<f32> {
    let mut i = 0;
    while i < b.len() && b[i] == b' ' {
        i += 1;
    }
    let neg = i < b.len() && b[i] == b'-';
    i += neg as usize;
    let mut mant: u32 = 0;
    let mut digits = 0usize;
    let mut dot = None;
    while i < b.len() {
        let d = b[i].wrapping_sub(b'0');
        if d < 10 {
            mant = mant.wrapping_mul(10).wrapping_add(u32::from(d));
            digits += 1;
        } else if b[i] == b'.' && dot.is_none() {
            dot = Some(digits);
        } else {
            break;
        }
        i += 1;
    }
    if digits == 0 || digits > 7 || b[i..].iter().any(|&c| c != b' ') {
        return None;
    }
    let frac = dot.map_or(0, |d| digits - d);
    let v = mant as f32 / POW10_F32[frac];
    Some(if neg { -v } else { v })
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
        // The short-decimal path rounds correctly: it agrees with the standard library.
        for i in (-999_999i32..=9_999_999).step_by(997) {
            for (s, frac) in [(i, 3usize), (i / 10, 2), (i / 100, 0)] {
                let t = if frac == 0 {
                    format!("{s}")
                } else {
                    let p = 10i32.pow(frac as u32);
                    let sign = if s < 0 { "-" } else { "" };
                    format!("{sign}{}.{:0frac$}", (s / p).abs(), (s % p).abs())
                };
                let padded = format!("{t:>9} ");
                let want: f32 = t.parse().unwrap();
                assert_eq!(parse_f32(padded.as_bytes()), Some(want), "{padded:?}");
            }
        }
        for s in [
            "12.5\r",
            "\t1.5",
            "+1.5",
            "1e2",
            "1.5x",
            "-",
            " . ",
            "12345678.9",
        ] {
            let want = s.trim().parse::<f64>().ok().map(|v| v as f32);
            assert_eq!(parse_f32(s.as_bytes()), want, "{s:?}");
        }
        assert_eq!(parse_i64(b" -42"), Some(-42));
        assert_eq!(parse_i64(b"4a"), None);
    }
}
