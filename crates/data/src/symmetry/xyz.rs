//! Symmetry operators in the crystallographic `x,y,z` notation (`-y+1/2,x-y,z+1/3`), as
//! `space_group_symop.operation_xyz` and `symmetry_equiv.pos_as_xyz` write them.

use crate::structure::Operator;

fn number(s: &str) -> Option<f64> {
    match s.split_once('/') {
        Some((a, b)) => {
            let (a, b) = (a.parse::<f64>().ok()?, b.parse::<f64>().ok()?);
            (b != 0.0).then(|| a / b)
        }
        None => s.parse().ok(),
    }
}

/// One row of an operator (`-x+y+1/2`): coefficients of x, y, z and the translation.
fn row(expr: &str) -> Result<[f64; 4], String> {
    let e: String = expr
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .to_ascii_lowercase();
    if e.is_empty() {
        return Err("empty component".into());
    }
    let mut out = [0.0f64; 4];
    let mut terms = Vec::new();
    let mut start = 0;
    for (i, c) in e.char_indices() {
        if (c == '+' || c == '-') && i > start {
            terms.push(&e[start..i]);
            start = i;
        }
    }
    terms.push(&e[start..]);
    for t in terms {
        let (sign, body) = match t.as_bytes()[0] {
            b'-' => (-1.0, &t[1..]),
            b'+' => (1.0, &t[1..]),
            _ => (1.0, t),
        };
        let var = body.find(['x', 'y', 'z']);
        match var {
            Some(p) => {
                let axis = match &body[p..p + 1] {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                let coef = body[..p].trim_end_matches('*');
                let rest = &body[p + 1..];
                let k = if coef.is_empty() {
                    1.0
                } else {
                    number(coef).ok_or_else(|| format!("bad coefficient `{coef}` in `{expr}`"))?
                };
                // `x/2` style divisors after the variable.
                let k = match rest.strip_prefix('/') {
                    Some(d) => {
                        k / number(d)
                            .filter(|&d| d != 0.0)
                            .ok_or_else(|| format!("bad divisor in `{expr}`"))?
                    }
                    None if rest.is_empty() => k,
                    None => return Err(format!("unexpected `{rest}` in `{expr}`")),
                };
                out[axis] += sign * k;
            }
            None => {
                out[3] +=
                    sign * number(body).ok_or_else(|| format!("bad term `{t}` in `{expr}`"))?;
            }
        }
    }
    Ok(out)
}

/// Parses `x,y,z`-style text into a fractional-coordinate operator.
pub fn parse_xyz(text: &str) -> Result<Operator, String> {
    let t = text.trim().trim_matches(['\'', '"']);
    let parts: Vec<&str> = t.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "symmetry operator `{text}` does not have three components"
        ));
    }
    let mut m: Operator = [[0.0; 4]; 3];
    for (i, p) in parts.iter().enumerate() {
        m[i] = row(p)?.map(|v| v as f32);
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operators() {
        assert_eq!(
            parse_xyz("x,y,z").unwrap(),
            [[1., 0., 0., 0.], [0., 1., 0., 0.], [0., 0., 1., 0.]]
        );
        let m = parse_xyz("-y+1/2, X-Y, z+1/3").unwrap();
        assert_eq!(m[0], [0., -1., 0., 0.5]);
        assert_eq!(m[1], [1., -1., 0., 0.]);
        assert!((m[2][3] - 1.0 / 3.0).abs() < 1e-7);
        assert_eq!(parse_xyz("1/2+x,-y,0.5-z").unwrap()[2], [0., 0., -1., 0.5]);
        assert!(parse_xyz("x,y").is_err());
        assert!(parse_xyz("x,y,q").is_err());
        assert!(parse_xyz("x,y,z+1/0").is_err());
    }
}
