//! Unlit pixel-width geometry: bonds as lines (each split at its midpoint into its atoms'
//! colours) and atoms as points.

use ferromol_data::scene::{Primitive, RenderObject};
use ferromol_data::Structure;

/// Lines geometry: two half-segments per bond, each grouped by its atom, plus a point for each
/// atom without bonds (ions, waters) so nothing selected disappears.
pub fn lines_geometry(s: &Structure, width_px: f32) -> Vec<RenderObject> {
    let pos = &s.atoms.position;
    let n = s.bonds.len() * 2;
    let (mut starts, mut ends, mut groups) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    let mut bonded = vec![false; s.atom_count()];
    for b in &s.bonds {
        let (a, c) = (pos[b.a as usize], pos[b.b as usize]);
        let mid = [
            0.5 * (a[0] + c[0]),
            0.5 * (a[1] + c[1]),
            0.5 * (a[2] + c[2]),
        ];
        starts.extend([a, c]);
        ends.extend([mid, mid]);
        groups.extend([b.a, b.b]);
        bonded[b.a as usize] = true;
        bonded[b.b as usize] = true;
    }
    let lone: Vec<u32> = (0..s.atom_count() as u32)
        .filter(|&a| !bonded[a as usize])
        .collect();
    vec![
        RenderObject::new(Primitive::Lines {
            starts,
            ends,
            width_px,
            groups: Some(groups),
        }),
        RenderObject::new(Primitive::Points {
            positions: lone.iter().map(|&a| pos[a as usize]).collect(),
            size_px: width_px * 3.0,
            groups: Some(lone),
        }),
    ]
}

/// Points geometry: one square point of `size_px` pixels per atom; group = atom.
pub fn points_geometry(s: &Structure, size_px: f32) -> Vec<RenderObject> {
    vec![RenderObject::new(Primitive::Points {
        positions: s.atoms.position.clone(),
        size_px,
        groups: None,
    })]
}
