//! Answering a client's pick: which atom, residue and chain an element of a scene object
//! shows. Structure representations group their elements by atom index, so the group id
//! names an atom of one of the graph's structures; the structure is the one whose atom
//! lies where the picked element is drawn.

use ferromol_core::{FrameRequest, GetData, Graph};
use ferromol_data::scene::{math, Primitive, RenderObject};
use ferromol_data::select;
use ferromol_data::Structure;
use ferromol_modules::StructureCall;
use ferromol_protocol::PickInfo;
use std::ops::Range;

/// An element drawn for an atom lies on or near its atom (sphere centre, bond half, cartoon
/// surface); farther than this, the structure is not the one the object was drawn from.
const MAX_ATOM_DISTANCE: f32 = 5.0;

/// Where the elements of `group` lie in `p` (before instance transforms).
pub fn group_points(p: &Primitive, group: u32) -> Vec<[f32; 3]> {
    let of = |pos: &[[f32; 3]], groups: &Option<Vec<u32>>| -> Vec<[f32; 3]> {
        pos.iter()
            .enumerate()
            .filter(|(e, _)| {
                groups
                    .as_ref()
                    .map_or(*e as u32 == group, |g| g[*e] == group)
            })
            .map(|(_, p)| *p)
            .collect()
    };
    match p {
        Primitive::Spheres {
            centers, groups, ..
        } => of(centers, groups),
        Primitive::Mesh {
            positions, groups, ..
        }
        | Primitive::Points {
            positions, groups, ..
        } => of(positions, groups),
        Primitive::Lines { starts, groups, .. } => of(starts, groups),
        Primitive::Cylinders {
            starts,
            ends,
            groups,
            ..
        } => (0..starts.len())
            .flat_map(|e| {
                let g = groups.as_ref().map_or([e as u32; 2], |g| g[e]);
                let a = (g[0] == group).then_some(starts[e]);
                let b = (g[1] == group).then_some(ends[e]);
                a.into_iter().chain(b)
            })
            .collect(),
        Primitive::Text { labels, groups, .. } => {
            let pos: Vec<[f32; 3]> = labels.iter().map(|l| l.position).collect();
            of(&pos, groups)
        }
    }
}

/// Describes atom `i` of `s`.
pub fn atom_info(s: &Structure, i: u32) -> Option<PickInfo> {
    let a = &s.atoms;
    let iu = i as usize;
    let position = *a.position.get(iu)?;
    let residue = *a.residue.get(iu)?;
    let r = residue as usize;
    let chain = *s.residues.chain.get(r)?;
    let c = chain as usize;
    Some(PickInfo {
        atom: i,
        atom_name: a.name[iu].clone(),
        element: a.element[iu].symbol().to_string(),
        residue,
        residue_name: s.residues.name[r].clone(),
        seq_id: s.residues.seq_id[r],
        chain,
        // Files without chain ids (MD output) still have a label or a segment.
        chain_name: [&s.chains.author, &s.chains.label, &s.chains.segment]
            .iter()
            .filter_map(|col| col.get(c))
            .map(|n| n.trim())
            .find(|n| !n.is_empty())
            .unwrap_or("?")
            .to_string(),
        position,
    })
}

/// The callee slots of every structure call in `g` (where representations get structures).
fn structure_sources(g: &Graph) -> Vec<String> {
    let mut out: Vec<String> = g
        .calls()
        .iter()
        .filter(|c| c.call == "StructureCall")
        .map(|c| g.callee_path(c.callee))
        .collect();
    out.dedup();
    out
}

/// What element `group` of instance `instance` of `object` shows, if it was drawn from one
/// of `g`'s structures at trajectory frame `frame`.
pub fn describe(
    g: &Graph,
    object: &RenderObject,
    instance: u32,
    group: u32,
    frame: u32,
) -> Option<PickInfo> {
    locate(g, object, instance, group, frame).map(|(info, _)| info)
}

/// Like [`describe`], with the atom range of the picked atom's residue (what a click selects).
pub fn locate(
    g: &Graph,
    object: &RenderObject,
    instance: u32,
    group: u32,
    frame: u32,
) -> Option<(PickInfo, Range<u32>)> {
    let transforms = object.instance_transforms();
    let m = transforms
        .get(instance as usize)
        .copied()
        .unwrap_or(math::IDENTITY);
    let points: Vec<[f32; 3]> = group_points(&object.primitive, group)
        .into_iter()
        .map(|p| math::transform_point(&m, p))
        .collect();
    if points.is_empty() {
        return None;
    }
    let mut best: Option<(f32, PickInfo, Range<u32>)> = None;
    for path in structure_sources(g) {
        let Ok(got) = g.pull::<GetData<StructureCall>>(&path, FrameRequest { frame }) else {
            continue;
        };
        let Some(info) = atom_info(&got.data, group) else {
            continue;
        };
        let d = points
            .iter()
            .map(|p| math::length(math::sub(*p, info.position)))
            .fold(f32::INFINITY, f32::min);
        if d <= MAX_ATOM_DISTANCE && best.as_ref().is_none_or(|b| d < b.0) {
            let residue = got.data.residues.atoms[info.residue as usize].clone();
            best = Some((d, info, residue));
        }
    }
    best.map(|b| (b.1, b.2))
}

/// The atoms (group ids) that selection expression `text` names in the graph's first
/// structure at frame `frame`, as sorted ranges; an empty text selects nothing.
pub fn selection_ranges(g: &Graph, text: &str, frame: u32) -> Result<Vec<Range<u32>>, String> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    let Some(path) = structure_sources(g).into_iter().next() else {
        return Err("the graph has no structure to select in".into());
    };
    let got = g
        .pull::<GetData<StructureCall>>(&path, FrameRequest { frame })
        .map_err(|e| e.to_string())?;
    let atoms =
        select::indices_of(&got.data, text).map_err(|e| format!("selection `{text}`: {e}"))?;
    Ok(select::id_ranges(atoms))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_ends_carry_their_own_groups() {
        let p = Primitive::Cylinders {
            starts: vec![[0.0; 3], [1.0, 0.0, 0.0]],
            ends: vec![[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
            radii: vec![0.2; 2],
            caps: Default::default(),
            groups: Some(vec![[0, 1], [1, 2]]),
        };
        assert_eq!(group_points(&p, 1), vec![[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
        assert!(group_points(&p, 7).is_empty());
    }
}
