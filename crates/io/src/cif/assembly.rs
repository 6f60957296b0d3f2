//! Biological assemblies from `pdbx_struct_assembly*` and `pdbx_struct_oper_list`, including the
//! `oper_expression` grammar: `1`, `1,2,5`, `1-4`, and products such as `(1-5)(6-10)`.

use std::collections::HashMap;
use std::path::Path;

use ferromol_data::{Assembly, AssemblyGenerator, Operator};

use super::doc::Block;
use crate::{IoError, Result};

/// Most operators one generator may expand to; beyond it the file is treated as hostile.
const MAX_OPERATORS: usize = 1 << 20;

/// Parses an operator expression into groups of operator ids; the product of the groups is
/// taken left to right, so `(A)(B)` applies `B` first, then `A`.
pub fn parse_oper_expression(expr: &str) -> Option<Vec<Vec<String>>> {
    let e: String = expr.chars().filter(|c| !c.is_whitespace()).collect();
    if e.is_empty() {
        return None;
    }
    let mut groups = Vec::new();
    // Ids listed over all groups: many wide ranges would otherwise allocate without bound
    // before the product is checked.
    let mut budget = MAX_OPERATORS;
    if e.contains('(') {
        let mut rest = e.as_str();
        while !rest.is_empty() {
            let body = rest.strip_prefix('(')?;
            let close = body.find(')')?;
            groups.push(parse_group(&body[..close], &mut budget)?);
            rest = &body[close + 1..];
        }
    } else {
        groups.push(parse_group(&e, &mut budget)?);
    }
    Some(groups)
}

fn parse_group(g: &str, budget: &mut usize) -> Option<Vec<String>> {
    let mut out = Vec::new();
    for item in g.split(',') {
        if item.is_empty() {
            return None;
        }
        let mut take = |n: usize| budget.checked_sub(n).map(|left| *budget = left);
        if let Some((a, b)) = item.split_once('-') {
            if let (Ok(a), Ok(b)) = (a.parse::<i64>(), b.parse::<i64>()) {
                let d = b
                    .checked_sub(a)
                    .filter(|d| (0..MAX_OPERATORS as i64).contains(d))?;
                take(d as usize + 1)?;
                out.extend((a..=b).map(|k| k.to_string()));
                continue;
            }
        }
        take(1)?;
        out.push(item.to_string());
    }
    Some(out)
}

/// Product `a · b` of two affine operators (`b` applied first).
pub fn compose(a: &Operator, b: &Operator) -> Operator {
    let mut m = [[0.0f32; 4]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let mut s: f32 = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            if j == 3 {
                s += a[i][3];
            }
            *v = s;
        }
    }
    m
}

/// The operators of `pdbx_struct_oper_list` by id.
fn operators(block: &Block, path: &Path) -> Result<HashMap<String, Operator>> {
    let mut out = HashMap::new();
    let Some(cat) = block.category("pdbx_struct_oper_list") else {
        return Ok(out);
    };
    let Some(id) = cat.column("id") else {
        return Ok(out);
    };
    for r in 0..cat.rows() {
        let mut m: Operator = [[0.0; 4]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                let name = if j == 3 {
                    format!("vector[{}]", i + 1)
                } else {
                    format!("matrix[{}][{}]", i + 1, j + 1)
                };
                *v = match cat.column(&name) {
                    Some(c) => c.float(r).ok_or_else(|| {
                        c.error(path, r, format!("invalid pdbx_struct_oper_list.{name}"))
                    })? as f32,
                    None => (i == j) as u8 as f32,
                };
            }
        }
        out.insert(id.str(r).into_owned(), m);
    }
    Ok(out)
}

/// Reads every assembly of `block` with its generators and expanded operators.
pub fn assemblies(block: &Block, path: &Path) -> Result<Vec<Assembly>> {
    let mut out: Vec<Assembly> = Vec::new();
    if let Some(cat) = block.category("pdbx_struct_assembly") {
        if let Some(id) = cat.column("id") {
            for r in 0..cat.rows() {
                out.push(Assembly {
                    id: id.str(r).into_owned(),
                    details: cat
                        .column("details")
                        .map(|c| c.str(r).into_owned())
                        .unwrap_or_default(),
                    generators: Vec::new(),
                });
            }
        }
    }
    let Some(gen) = block.category("pdbx_struct_assembly_gen") else {
        return Ok(out);
    };
    let (Some(aid), Some(expr), Some(asyms)) = (
        gen.column("assembly_id"),
        gen.column("oper_expression"),
        gen.column("asym_id_list"),
    ) else {
        return Ok(out);
    };
    let ops = operators(block, path)?;
    for r in 0..gen.rows() {
        let e = expr.str(r);
        let groups = parse_oper_expression(&e)
            .ok_or_else(|| expr.error(path, r, format!("invalid oper_expression '{e}'")))?;
        let total = groups
            .iter()
            .try_fold(1usize, |acc, g| acc.checked_mul(g.len()))
            .filter(|&n| n <= MAX_OPERATORS)
            .ok_or_else(|| expr.error(path, r, "oper_expression expands to too many operators"))?;
        let mut expanded: Vec<(String, Operator)> = Vec::with_capacity(total);
        expanded.push((
            String::new(),
            [[1., 0., 0., 0.], [0., 1., 0., 0.], [0., 0., 1., 0.]],
        ));
        for g in &groups {
            let mut next = Vec::with_capacity(expanded.len() * g.len());
            for (pid, pm) in &expanded {
                for id in g {
                    let m = ops.get(id).ok_or_else(|| {
                        expr.error(
                            path,
                            r,
                            format!("operator '{id}' not in pdbx_struct_oper_list"),
                        )
                    })?;
                    let name = if pid.is_empty() {
                        id.clone()
                    } else {
                        format!("{pid}x{id}")
                    };
                    next.push((name, compose(pm, m)));
                }
            }
            expanded = next;
        }
        let chains = asyms
            .str(r)
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect();
        let id = aid.str(r).into_owned();
        let k = match out.iter().position(|a| a.id == id) {
            Some(k) => k,
            None => {
                out.push(Assembly {
                    id,
                    ..Default::default()
                });
                out.len() - 1
            }
        };
        out[k].generators.push(AssemblyGenerator {
            chains,
            operators: expanded,
        });
    }
    Ok(out)
}

/// The crystal symmetry operators the file lists (fractional), from `space_group_symop`
/// (mmCIF) or `symmetry_equiv` (core CIF); empty when it lists none.
pub fn crystal_operators(block: &Block, path: &Path) -> Result<Vec<Operator>> {
    for (cat, col) in [
        ("space_group_symop", "operation_xyz"),
        ("symmetry_equiv", "pos_as_xyz"),
    ] {
        let Some(c) = block.category(cat).and_then(|c| c.column(col)) else {
            continue;
        };
        return (0..c.len())
            .map(|r| {
                ferromol_data::symmetry::parse_xyz(&c.str(r))
                    .map_err(|e| c.error(path, r, format!("_{cat}.{col}: {e}")))
            })
            .collect();
    }
    Ok(Vec::new())
}

/// An error for a missing required category.
pub(crate) fn missing(path: &Path, what: &str) -> IoError {
    IoError::whole(path, format!("no _{what} category"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expressions() {
        let g = parse_oper_expression("1").unwrap();
        assert_eq!(g, vec![vec!["1"]]);
        let g = parse_oper_expression("1,2,5").unwrap();
        assert_eq!(g, vec![vec!["1", "2", "5"]]);
        let g = parse_oper_expression("(1-4)").unwrap();
        assert_eq!(g[0].len(), 4);
        let g = parse_oper_expression("(1-5)(6-10)").unwrap();
        assert_eq!((g.len(), g[0].len(), g[1][4].as_str()), (2, 5, "10"));
        let g = parse_oper_expression("(X0)(1-3,P)").unwrap();
        assert_eq!(g, vec![vec!["X0"], vec!["1", "2", "3", "P"]]);
        assert!(parse_oper_expression("(1-").is_none());
        assert!(parse_oper_expression("").is_none());
        assert!(parse_oper_expression("5-1").is_none());
        assert!(parse_oper_expression("1-9000000000000000000").is_none());
    }
}
