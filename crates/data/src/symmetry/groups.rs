//! General positions of common space groups (International Tables for Crystallography,
//! Vol. A, standard settings), for files that name their group but list no operators.

use super::xyz::parse_xyz;
use crate::structure::Operator;

/// One table entry: names without spaces, general positions, centring translations
/// besides 0,0,0.
type Group = (
    &'static [&'static str],
    &'static [&'static str],
    &'static [[f32; 3]],
);

const GROUPS: &[Group] = &[
    (&["P1"], &["x,y,z"], &[]),
    (&["P-1"], &["x,y,z", "-x,-y,-z"], &[]),
    (&["P2", "P121"], &["x,y,z", "-x,y,-z"], &[]),
    (&["P21", "P1211"], &["x,y,z", "-x,y+1/2,-z"], &[]),
    (&["C2", "C121"], &["x,y,z", "-x,y,-z"], &[[0.5, 0.5, 0.0]]),
    (&["P222"], &["x,y,z", "-x,-y,z", "-x,y,-z", "x,-y,-z"], &[]),
    (
        &["P2221"],
        &["x,y,z", "-x,-y,z+1/2", "-x,y,-z+1/2", "x,-y,-z"],
        &[],
    ),
    (
        &["P21212"],
        &["x,y,z", "-x,-y,z", "-x+1/2,y+1/2,-z", "x+1/2,-y+1/2,-z"],
        &[],
    ),
    (
        &["P212121"],
        &[
            "x,y,z",
            "-x+1/2,-y,z+1/2",
            "-x,y+1/2,-z+1/2",
            "x+1/2,-y+1/2,-z",
        ],
        &[],
    ),
    (
        &["C2221"],
        &["x,y,z", "-x,-y,z+1/2", "-x,y,-z+1/2", "x,-y,-z"],
        &[[0.5, 0.5, 0.0]],
    ),
    (
        &["C222"],
        &["x,y,z", "-x,-y,z", "-x,y,-z", "x,-y,-z"],
        &[[0.5, 0.5, 0.0]],
    ),
    (
        &["I222"],
        &["x,y,z", "-x,-y,z", "-x,y,-z", "x,-y,-z"],
        &[[0.5, 0.5, 0.5]],
    ),
    (&["P4"], &["x,y,z", "-x,-y,z", "-y,x,z", "y,-x,z"], &[]),
    (
        &["P41"],
        &["x,y,z", "-x,-y,z+1/2", "-y,x,z+1/4", "y,-x,z+3/4"],
        &[],
    ),
    (
        &["P43"],
        &["x,y,z", "-x,-y,z+1/2", "-y,x,z+3/4", "y,-x,z+1/4"],
        &[],
    ),
    (
        &["P4212"],
        &[
            "x,y,z",
            "-x,-y,z",
            "-y+1/2,x+1/2,z",
            "y+1/2,-x+1/2,z",
            "-x+1/2,y+1/2,-z",
            "x+1/2,-y+1/2,-z",
            "y,x,-z",
            "-y,-x,-z",
        ],
        &[],
    ),
    (
        &["P41212"],
        &[
            "x,y,z",
            "-x,-y,z+1/2",
            "-y+1/2,x+1/2,z+1/4",
            "y+1/2,-x+1/2,z+3/4",
            "-x+1/2,y+1/2,-z+1/4",
            "x+1/2,-y+1/2,-z+3/4",
            "y,x,-z",
            "-y,-x,-z+1/2",
        ],
        &[],
    ),
    (
        &["P43212"],
        &[
            "x,y,z",
            "-x,-y,z+1/2",
            "-y+1/2,x+1/2,z+3/4",
            "y+1/2,-x+1/2,z+1/4",
            "-x+1/2,y+1/2,-z+3/4",
            "x+1/2,-y+1/2,-z+1/4",
            "y,x,-z",
            "-y,-x,-z+1/2",
        ],
        &[],
    ),
    (&["P3"], &["x,y,z", "-y,x-y,z", "-x+y,-x,z"], &[]),
    (&["P31"], &["x,y,z", "-y,x-y,z+1/3", "-x+y,-x,z+2/3"], &[]),
    (&["P32"], &["x,y,z", "-y,x-y,z+2/3", "-x+y,-x,z+1/3"], &[]),
    (
        &["H3", "R3:H"],
        &["x,y,z", "-y,x-y,z", "-x+y,-x,z"],
        &[
            [2.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
            [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0],
        ],
    ),
    (
        &["P3121"],
        &[
            "x,y,z",
            "-y,x-y,z+1/3",
            "-x+y,-x,z+2/3",
            "y,x,-z",
            "x-y,-y,-z+2/3",
            "-x,-x+y,-z+1/3",
        ],
        &[],
    ),
    (
        &["P3221"],
        &[
            "x,y,z",
            "-y,x-y,z+2/3",
            "-x+y,-x,z+1/3",
            "y,x,-z",
            "x-y,-y,-z+1/3",
            "-x,-x+y,-z+2/3",
        ],
        &[],
    ),
    (
        &["P61"],
        &[
            "x,y,z",
            "-y,x-y,z+1/3",
            "-x+y,-x,z+2/3",
            "-x,-y,z+1/2",
            "y,-x+y,z+5/6",
            "x-y,x,z+1/6",
        ],
        &[],
    ),
    (
        &["P65"],
        &[
            "x,y,z",
            "-y,x-y,z+2/3",
            "-x+y,-x,z+1/3",
            "-x,-y,z+1/2",
            "y,-x+y,z+1/6",
            "x-y,x,z+5/6",
        ],
        &[],
    ),
];

/// The space-group name as the table keys it: no spaces, upper case.
fn key(name: &str) -> String {
    name.chars()
        .filter(|c| !c.is_whitespace() && *c != '\'' && *c != '"')
        .collect::<String>()
        .to_ascii_uppercase()
}

/// The fractional operators of a space group named in Hermann–Mauguin notation, centring
/// included; `None` for a group the table lacks.
pub fn space_group_operators(name: &str) -> Option<Vec<Operator>> {
    let k = key(name);
    let (_, ops, centring) = GROUPS
        .iter()
        .find(|(names, _, _)| names.contains(&k.as_str()))?;
    let base: Vec<Operator> = ops
        .iter()
        .map(|o| parse_xyz(o).expect("table operators parse"))
        .collect();
    let mut out = base.clone();
    for t in *centring {
        for m in &base {
            let mut c = *m;
            for i in 0..3 {
                c[i][3] += t[i];
            }
            out.push(c);
        }
    }
    Some(out)
}

/// The names the table knows (for error messages).
pub fn known_space_groups() -> Vec<&'static str> {
    GROUPS.iter().map(|(n, _, _)| n[n.len() - 1]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `a · b` of fractional operators, translations reduced to `[0, 1)`.
    fn product(a: &Operator, b: &Operator) -> Operator {
        let mut m = [[0.0f32; 4]; 3];
        for i in 0..3 {
            for j in 0..4 {
                let mut s: f32 = (0..3).map(|k| a[i][k] * b[k][j]).sum();
                if j == 3 {
                    s += a[i][3];
                }
                m[i][j] = s;
            }
        }
        m
    }

    fn same(a: &Operator, b: &Operator) -> bool {
        (0..3).all(|i| {
            (0..3).all(|j| (a[i][j] - b[i][j]).abs() < 1e-5) && {
                let d = a[i][3] - b[i][3];
                (d - d.round()).abs() < 1e-5
            }
        })
    }

    #[test]
    fn every_table_group_is_closed_and_distinct() {
        for (names, _, _) in GROUPS {
            let ops = space_group_operators(names[0]).unwrap();
            for (i, a) in ops.iter().enumerate() {
                for b in &ops[i + 1..] {
                    assert!(!same(a, b), "{}: duplicate operator", names[0]);
                }
                for b in &ops {
                    let p = product(a, b);
                    assert!(
                        ops.iter().any(|o| same(o, &p)),
                        "{}: {a:?} · {b:?} not in the group",
                        names[0]
                    );
                }
            }
        }
        assert_eq!(space_group_operators("P 1 21 1").unwrap().len(), 2);
        assert_eq!(space_group_operators("C 2 2 21").unwrap().len(), 8);
        assert_eq!(space_group_operators("H 3").unwrap().len(), 9);
        assert!(space_group_operators("P 63 2 2").is_none());
    }
}
