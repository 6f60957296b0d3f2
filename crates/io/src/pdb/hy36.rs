//! Hybrid-36 numbers: PDB serials and residue numbers past the decimal column width.
//!
//! Width-`w` fields hold decimals up to `10^w - 1`, then upper-case base-36 numbers starting at
//! `A000…`, then lower-case ones starting at `a000…`.

fn digit36(c: u8, upper: bool) -> Option<u32> {
    match c {
        b'0'..=b'9' => Some((c - b'0') as u32),
        b'A'..=b'Z' if upper => Some((c - b'A') as u32 + 10),
        b'a'..=b'z' if !upper => Some((c - b'a') as u32 + 10),
        _ => None,
    }
}

/// Decodes a hybrid-36 field of width `width` (blanks around allowed); `None` when invalid.
pub fn decode(field: &[u8], width: u32) -> Option<i64> {
    let s = crate::cif::num::trim(field);
    let first = *s.first()?;
    if first.is_ascii_digit() || first == b'-' || first == b'+' {
        return crate::cif::num::parse_i64(s);
    }
    if s.len() != width as usize {
        return None;
    }
    let upper = first.is_ascii_uppercase();
    let mut v: i64 = 0;
    for &c in s {
        v = v * 36 + digit36(c, upper)? as i64;
    }
    let p = 36i64.pow(width - 1);
    let base = v - 10 * p + 10i64.pow(width);
    Some(if upper { base } else { base + 26 * p })
}

/// Encodes `v` as a hybrid-36 field of width `width`, right-aligned; `None` when out of range.
pub fn encode(v: i64, width: u32) -> Option<String> {
    let dec_max = 10i64.pow(width);
    let dec_min = -(10i64.pow(width - 1)) + 1;
    if v >= dec_min && v < dec_max {
        return Some(format!("{v:>w$}", w = width as usize));
    }
    if v < 0 {
        return None;
    }
    let p = 36i64.pow(width - 1);
    let mut n = v - dec_max + 10 * p;
    let upper = n < 36 * p;
    if !upper {
        n -= 26 * p;
        if n >= 36 * p {
            return None;
        }
    }
    let mut out = vec![b'0'; width as usize];
    for slot in out.iter_mut().rev() {
        let d = (n % 36) as u8;
        n /= 36;
        *slot = match d {
            0..=9 => b'0' + d,
            _ if upper => b'A' + d - 10,
            _ => b'a' + d - 10,
        };
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        assert_eq!(decode(b"99999", 5), Some(99999));
        assert_eq!(decode(b"A0000", 5), Some(100000));
        assert_eq!(decode(b"A0001", 5), Some(100001));
        assert_eq!(decode(b"a0000", 5), Some(100000 + 26 * 36i64.pow(4)));
        assert_eq!(decode(b"A000", 4), Some(10000));
        assert_eq!(decode(b"  -12", 5), Some(-12));
        assert_eq!(decode(b"A0a0", 4), None);
        for v in [0, 1, 9999, 10000, 10001, 123456, 2_000_000] {
            assert_eq!(decode(encode(v, 4).unwrap().as_bytes(), 4), Some(v), "{v}");
        }
        for v in [99999, 100000, 5_000_000, 50_000_000] {
            assert_eq!(decode(encode(v, 5).unwrap().as_bytes(), 5), Some(v), "{v}");
        }
    }
}
