//! Labels: text for atoms (element and name), residues (name and number, at the CA or the
//! residue centre) and chains (chain id at the chain centre), as one text render object.

use ferromol_data::scene::{ColorSource, Label, Primitive, RenderObject, Style, TextSize};
use ferromol_data::Structure;

/// What one label names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LabelLevel {
    /// One label per atom; group id = atom index.
    Atom,
    /// One label per residue; group id = residue index.
    Residue,
    /// One label per chain; group id = chain index.
    Chain,
}

impl LabelLevel {
    /// The level a name (`atom`, `residue`, `chain`) gives.
    pub fn parse(name: &str) -> Option<LabelLevel> {
        match name {
            "atom" => Some(LabelLevel::Atom),
            "residue" => Some(LabelLevel::Residue),
            "chain" => Some(LabelLevel::Chain),
            _ => None,
        }
    }
}

/// Label options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelParams {
    /// What the labels name.
    pub level: LabelLevel,
    /// Em height.
    pub size: TextSize,
    /// Text colour.
    pub color: [f32; 4],
    /// Background box colour, if any.
    pub background: Option<[f32; 4]>,
    /// Box padding in em.
    pub padding: f32,
    /// Shift towards the camera in Å; `None` picks one clearing what is labelled.
    pub depth_offset: Option<f32>,
}

impl Default for LabelParams {
    fn default() -> Self {
        LabelParams {
            level: LabelLevel::Residue,
            size: TextSize::World(1.5),
            color: [0.0, 0.0, 0.0, 1.0],
            background: Some([0.95, 0.95, 0.95, 1.0]),
            padding: 0.15,
            depth_offset: None,
        }
    }
}

fn centroid(points: impl Iterator<Item = [f32; 3]>) -> Option<[f32; 3]> {
    let (mut sum, mut n) = ([0.0f64; 3], 0usize);
    for p in points {
        for k in 0..3 {
            sum[k] += p[k] as f64;
        }
        n += 1;
    }
    (n > 0).then(|| sum.map(|v| (v / n as f64) as f32))
}

fn distance(a: [f32; 3], b: [f32; 3]) -> f32 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The labels of `s` at `level` for the atoms `keep` marks (all when `None`), each with its
/// group id, and the radius of what each names (for the depth offset).
pub fn label_texts(
    s: &Structure,
    keep: Option<&[bool]>,
    level: LabelLevel,
) -> (Vec<Label>, Vec<u32>, f32) {
    let kept = |a: usize| keep.is_none_or(|k| k.get(a).copied().unwrap_or(false));
    let (mut labels, mut groups, mut radius) = (Vec::new(), Vec::new(), 0.0f32);
    match level {
        LabelLevel::Atom => {
            for a in (0..s.atom_count()).filter(|&a| kept(a)) {
                let sym = s.atoms.element[a].symbol();
                let name = s.atoms.name[a].trim();
                let text = if name.is_empty() || name.eq_ignore_ascii_case(sym) {
                    sym.to_string()
                } else {
                    format!("{sym} {name}")
                };
                radius = radius.max(s.atoms.element[a].vdw_radius());
                labels.push(Label {
                    position: s.atoms.position[a],
                    text,
                });
                groups.push(a as u32);
            }
        }
        LabelLevel::Residue => {
            for r in 0..s.residue_count() {
                let range = s.residues.atoms[r].clone();
                let atoms: Vec<usize> = (range.start as usize..range.end as usize)
                    .filter(|&a| kept(a))
                    .collect();
                let Some(center) = centroid(atoms.iter().map(|&a| s.atoms.position[a])) else {
                    continue;
                };
                let at = atoms
                    .iter()
                    .find(|&&a| s.atoms.name[a].trim() == "CA")
                    .map_or(center, |&a| s.atoms.position[a]);
                for &a in &atoms {
                    radius = radius.max(distance(at, s.atoms.position[a]) + 1.0);
                }
                let ic = s.residues.insertion_code[r];
                let code = if ic == ' ' || ic == '\0' {
                    String::new()
                } else {
                    ic.to_string()
                };
                labels.push(Label {
                    position: at,
                    text: format!("{} {}{code}", s.residues.name[r], s.residues.seq_id[r]),
                });
                groups.push(r as u32);
            }
        }
        LabelLevel::Chain => {
            for c in 0..s.chain_count() {
                let rr = s.chains.residues[c].clone();
                let atoms: Vec<usize> = (rr.start as usize..rr.end as usize)
                    .flat_map(|r| {
                        let a = s.residues.atoms[r].clone();
                        a.start as usize..a.end as usize
                    })
                    .filter(|&a| kept(a))
                    .collect();
                let Some(center) = centroid(atoms.iter().map(|&a| s.atoms.position[a])) else {
                    continue;
                };
                for &a in &atoms {
                    radius = radius.max(distance(center, s.atoms.position[a]));
                }
                let name = if s.chains.author[c].is_empty() {
                    &s.chains.label[c]
                } else {
                    &s.chains.author[c]
                };
                labels.push(Label {
                    position: center,
                    text: name.clone(),
                });
                groups.push(c as u32);
            }
        }
    }
    (labels, groups, radius)
}

/// One text object labelling `s` (the atoms `keep` marks, all when `None`).
pub fn labels(s: &Structure, keep: Option<&[bool]>, p: &LabelParams) -> RenderObject {
    let (labels, groups, radius) = label_texts(s, keep, p.level);
    let offset_z = p.depth_offset.unwrap_or(radius);
    RenderObject::new(Primitive::Text {
        labels,
        size: p.size,
        offset: [0.0, 0.0, offset_z],
        background: p.background,
        padding: p.padding,
        groups: Some(groups),
    })
    .with_style(Style {
        color: ColorSource::Uniform(p.color),
        ..Style::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn hvr() -> Structure {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../testdata/structures/1hvr.pdb"
        );
        let bytes = std::fs::read(path).unwrap();
        ferromol_io::pdb::read(&bytes, Path::new(path)).unwrap()
    }

    #[test]
    fn residue_chain_and_atom_labels_of_1hvr() {
        let s = hvr();
        let (res, groups, _) = label_texts(&s, None, LabelLevel::Residue);
        assert_eq!(res.len(), s.residue_count());
        assert_eq!(groups.len(), res.len());
        // 1HVR chain A starts PRO 1; its label sits on the CA.
        assert_eq!(res[0].text, "PRO 1");
        let ca = (s.residues.atoms[0].start..s.residues.atoms[0].end)
            .find(|&a| s.atoms.name[a as usize] == "CA")
            .unwrap();
        assert_eq!(res[0].position, s.atoms.position[ca as usize]);
        let (chains, _, r) = label_texts(&s, None, LabelLevel::Chain);
        let names: Vec<&str> = chains.iter().map(|l| l.text.as_str()).collect();
        assert!(names.starts_with(&["A", "B"]), "{names:?}");
        assert!(r > 10.0 && r < 60.0, "{r}");
        let keep: Vec<bool> = s.atoms.name.iter().map(|n| n == "CA").collect();
        let (atoms, g, _) = label_texts(&s, Some(&keep), LabelLevel::Atom);
        assert_eq!(atoms.len(), keep.iter().filter(|&&k| k).count());
        assert_eq!(atoms[0].text, "C CA");
        assert_eq!(g[0] as usize, keep.iter().position(|&k| k).unwrap());
        let o = labels(&s, Some(&keep), &LabelParams::default());
        assert!(o.primitive.validate().is_ok());
        assert_eq!(o.primitive.element_count(), atoms.len());
    }
}
