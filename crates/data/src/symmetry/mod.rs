//! Biological assemblies and crystal symmetry as instance transforms: which copies of which
//! chains a view shows, so renderers draw one geometry with many transforms.

mod groups;
mod xyz;

pub use groups::{known_space_groups, space_group_operators};
pub use xyz::parse_xyz;

use crate::scene::{math, Mat4};
use crate::structure::{Operator, Structure, UnitCell};
use crate::volume::cell_vectors;

/// A named operator in Cartesian space (Å).
#[derive(Debug, Clone, PartialEq)]
pub struct SymmetryOperator {
    /// Name: the assembly's operator ids (`1`, `1x61`) or the crystal operator and cell
    /// translation (`2_565`).
    pub name: String,
    /// The transform.
    pub matrix: Mat4,
}

/// The copies a structure is drawn as: every atom once per operator.
#[derive(Debug, Clone, PartialEq)]
pub struct Instancing {
    /// What made them (`assembly 1`, `unitcell`…).
    pub source: String,
    /// The operators; renderers put them into `RenderObject::instances` in this order.
    pub operators: Vec<SymmetryOperator>,
    /// Colour each copy by its operator instead of the theme (renderers use the operator
    /// theme's colour-blind-safe palette).
    pub color_by_operator: bool,
    /// Assemblies whose generators apply different operator lists to different chains: one
    /// part per distinct list, each drawn as its chains' geometry with its operators.
    /// `operators` is then every part's operators in order. Empty: `operators` apply to all.
    pub parts: Vec<InstancePart>,
}

/// The chains of one generator group and the operators they are drawn with.
#[derive(Debug, Clone, PartialEq)]
pub struct InstancePart {
    /// Chains (label asym ids).
    pub chains: Vec<String>,
    /// The operators of these chains.
    pub operators: Vec<SymmetryOperator>,
}

impl Instancing {
    /// The instance transforms.
    pub fn transforms(&self) -> Vec<Mat4> {
        self.operators.iter().map(|o| o.matrix).collect()
    }
}

/// Which copies to build.
#[derive(Debug, Clone, PartialEq)]
pub enum AssemblySpec {
    /// The deposited coordinates (first model), as they are.
    Asym,
    /// A biological assembly by its `pdbx_struct_assembly.id`.
    Id(String),
    /// The crystal operators, each copy moved so its centre lies in the unit cell.
    UnitCell,
    /// The unit cell and its 26 neighbours (3 × 3 × 3 cells).
    Supercell,
    /// Crystal copies (cells −2…2 around the unit cell) whose bounding sphere comes within
    /// this many Å of the asymmetric unit's (Mol*'s "symmetry" assembly).
    Symmetry(f32),
}

impl AssemblySpec {
    /// Reads `asym`, `unitcell`, `supercell`, `symmetry:RADIUS` or an assembly id.
    pub fn parse(text: &str) -> Result<AssemblySpec, AssemblyError> {
        let t = text.trim();
        Ok(match t {
            "" | "asym" | "model" => AssemblySpec::Asym,
            "unitcell" | "unit-cell" => AssemblySpec::UnitCell,
            "supercell" => AssemblySpec::Supercell,
            _ => match t.strip_prefix("symmetry") {
                Some(r) => {
                    let r = r.trim_start_matches(':');
                    let radius = if r.is_empty() {
                        5.0
                    } else {
                        r.parse::<f32>()
                            .ok()
                            .filter(|v| *v >= 0.0)
                            .ok_or_else(|| AssemblyError(format!("bad symmetry radius `{r}`")))?
                    };
                    AssemblySpec::Symmetry(radius)
                }
                None => AssemblySpec::Id(t.to_string()),
            },
        })
    }
}

/// Why no assembly could be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct AssemblyError(pub String);

/// The 4×4 matrix of a row-major 3×4 operator.
pub fn operator_matrix(op: &Operator) -> Mat4 {
    let mut m = math::IDENTITY;
    for (r, row) in op.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            m[c][r] = *v;
        }
    }
    m
}

fn cell_matrix(cell: &UnitCell) -> Result<Mat4, AssemblyError> {
    if cell.lengths.iter().any(|l| l.is_nan() || *l <= 1.0) {
        return Err(AssemblyError(format!(
            "unit cell {:?} is not a crystal cell",
            cell.lengths
        )));
    }
    let v = cell_vectors(cell.lengths, cell.angles);
    let mut m = math::IDENTITY;
    for (c, row) in v.iter().enumerate() {
        m[c] = [row[0], row[1], row[2], 0.0];
    }
    Ok(m)
}

/// The crystal operators (fractional) of `s`: those the file lists, else its space
/// group's from the built-in table.
pub fn crystal_operators(s: &Structure) -> Result<Vec<Operator>, AssemblyError> {
    if !s.crystal_operators.is_empty() {
        return Ok(s.crystal_operators.clone());
    }
    let cell = s
        .cell
        .as_ref()
        .ok_or_else(|| AssemblyError("no unit cell in the file".into()))?;
    space_group_operators(&cell.space_group).ok_or_else(|| {
        AssemblyError(format!(
            "the file lists no symmetry operators and space group `{}` is not in the built-in \
             table (known: {})",
            cell.space_group,
            known_space_groups().join(", ")
        ))
    })
}

fn centroid(points: &[[f32; 3]]) -> [f32; 3] {
    let mut c = [0.0f64; 3];
    for p in points {
        for k in 0..3 {
            c[k] += p[k] as f64;
        }
    }
    c.map(|v| (v / points.len().max(1) as f64) as f32)
}

/// Cartesian crystal operators for `spec` (unit cell, supercell or symmetry radius).
fn crystal_instancing(s: &Structure, spec: &AssemblySpec) -> Result<Instancing, AssemblyError> {
    let cell = s
        .cell
        .as_ref()
        .ok_or_else(|| AssemblyError("no unit cell in the file".into()))?;
    let to_cart = cell_matrix(cell)?;
    let to_frac = math::invert(&to_cart)
        .ok_or_else(|| AssemblyError("the unit cell is degenerate".into()))?;
    let ops = crystal_operators(s)?;
    let positions = &s.atoms.position;
    let center = centroid(positions);
    let extent = positions
        .iter()
        .map(|p| math::length(math::sub(*p, center)))
        .fold(0.0f32, f32::max);
    let fc = math::transform_point(&to_frac, center);
    let (range, radius) = match spec {
        AssemblySpec::Symmetry(r) => (2, Some(*r)),
        AssemblySpec::Supercell => (1, None),
        _ => (0, None),
    };
    let mut out = Vec::new();
    for (i, op) in ops.iter().enumerate() {
        let frac = operator_matrix(op);
        // The integer shift that brings this copy's centre into the unit cell.
        let moved = math::transform_point(&frac, fc);
        let base = moved.map(|v| -v.floor());
        for dx in -range..=range {
            for dy in -range..=range {
                for dz in -range..=range {
                    let t = [
                        base[0] + dx as f32,
                        base[1] + dy as f32,
                        base[2] + dz as f32,
                    ];
                    let m = math::mul(
                        &to_cart,
                        &math::mul(&math::translation(t), &math::mul(&frac, &to_frac)),
                    );
                    if let Some(r) = radius {
                        let c = math::transform_point(&m, center);
                        if math::length(math::sub(c, center)) > r + 2.0 * extent {
                            continue;
                        }
                    }
                    // Cell translations relative to the copy moved into the cell, PDB-style.
                    let shift = match spec {
                        AssemblySpec::UnitCell => [5, 5, 5],
                        _ => [5 + dx, 5 + dy, 5 + dz],
                    };
                    out.push(SymmetryOperator {
                        name: format!("{}_{}{}{}", i + 1, shift[0], shift[1], shift[2]),
                        matrix: m,
                    });
                }
            }
        }
    }
    let source = match spec {
        AssemblySpec::UnitCell => "unitcell".to_string(),
        AssemblySpec::Supercell => "supercell".to_string(),
        AssemblySpec::Symmetry(r) => format!("symmetry:{r}"),
        _ => unreachable!("crystal specs only"),
    };
    Ok(Instancing {
        source,
        operators: out,
        color_by_operator: false,
        parts: Vec::new(),
    })
}

/// Keeps the first model's atoms whose chain (label asym id) `keep_chain` accepts.
fn first_model_chains(s: &Structure, keep_chain: impl Fn(&str) -> bool) -> Structure {
    let chains = s.models.chains.first().cloned().unwrap_or(0..0);
    let mut keep = vec![false; s.atom_count()];
    for c in chains {
        if !keep_chain(&s.chains.label[c as usize]) {
            continue;
        }
        for r in s.chains.residues[c as usize].clone() {
            for a in s.residues.atoms[r as usize].clone() {
                keep[a as usize] = true;
            }
        }
    }
    s.subset(&keep)
}

/// `s` as `spec` asks: the chains it covers (first model) with [`Structure::instancing`] set
/// to its operators. An assembly whose generators apply different operators to different
/// chains gets one [`InstancePart`] per distinct operator list.
pub fn build_assembly(s: &Structure, spec: &AssemblySpec) -> Result<Structure, AssemblyError> {
    match spec {
        AssemblySpec::Asym => {
            let mut out = first_model_chains(s, |_| true);
            out.instancing = None;
            Ok(out)
        }
        AssemblySpec::Id(id) => {
            let a = s.assemblies.iter().find(|a| a.id == *id).ok_or_else(|| {
                let ids: Vec<&str> = s.assemblies.iter().map(|a| a.id.as_str()).collect();
                AssemblyError(format!(
                    "no assembly `{id}` (the file has: {})",
                    if ids.is_empty() {
                        "none".to_string()
                    } else {
                        ids.join(", ")
                    }
                ))
            })?;
            // Generators with the same operator list draw as one instance list.
            // (chains, operators) per distinct operator list.
            type Group<'a> = (Vec<String>, Vec<&'a (String, Operator)>);
            let mut groups: Vec<Group> = Vec::new();
            for g in &a.generators {
                let names: Vec<&(String, Operator)> = g.operators.iter().collect();
                match groups.iter_mut().find(|(_, ops)| {
                    ops.len() == names.len() && ops.iter().zip(&names).all(|(x, y)| x.0 == y.0)
                }) {
                    Some((chains, _)) => chains.extend(g.chains.iter().cloned()),
                    None => groups.push((g.chains.clone(), names)),
                }
            }
            let to_ops = |ops: &[&(String, Operator)]| -> Vec<SymmetryOperator> {
                ops.iter()
                    .map(|(n, m)| SymmetryOperator {
                        name: n.clone(),
                        matrix: operator_matrix(m),
                    })
                    .collect()
            };
            match groups.as_slice() {
                [] => Err(AssemblyError(format!("assembly `{id}` has no generators"))),
                [(chains, ops)] => {
                    let mut out = first_model_chains(s, |c| chains.iter().any(|x| x == c));
                    out.instancing = Some(Instancing {
                        source: format!("assembly {id}"),
                        operators: to_ops(ops),
                        color_by_operator: false,
                        parts: Vec::new(),
                    });
                    Ok(out)
                }
                _ => {
                    let mut out = first_model_chains(s, |c| {
                        groups.iter().any(|(ch, _)| ch.iter().any(|x| x == c))
                    });
                    let parts: Vec<InstancePart> = groups
                        .iter()
                        .map(|(chains, ops)| InstancePart {
                            chains: chains.clone(),
                            operators: to_ops(ops),
                        })
                        .collect();
                    out.instancing = Some(Instancing {
                        source: format!("assembly {id}"),
                        operators: parts.iter().flat_map(|p| p.operators.clone()).collect(),
                        color_by_operator: false,
                        parts,
                    });
                    Ok(out)
                }
            }
        }
        _ => {
            let inst = crystal_instancing(s, spec)?;
            let mut out = first_model_chains(s, |_| true);
            out.instancing = Some(inst);
            Ok(out)
        }
    }
}

/// `n` distinct colours for colouring by operator: hues evenly around the colour wheel,
/// alternating in lightness so neighbours in the list stay apart.
pub fn operator_palette(n: usize) -> Vec<[f32; 4]> {
    (0..n)
        .map(|i| {
            let h = (i as f32 * 0.618_034).fract() * 6.0;
            let v = if i % 2 == 0 { 0.9 } else { 0.7 };
            let s = 0.65;
            let c = v * s;
            let x = c * (1.0 - ((h % 2.0) - 1.0).abs());
            let (r, g, b) = match h as u32 {
                0 => (c, x, 0.0),
                1 => (x, c, 0.0),
                2 => (0.0, c, x),
                3 => (0.0, x, c),
                4 => (x, 0.0, c),
                _ => (c, 0.0, x),
            };
            let m = v - c;
            [r + m, g + m, b + m, 1.0]
        })
        .collect()
}
