//! Backbone trace: cylinders joining consecutive backbone atoms (CA of amino acids, P of
//! nucleotides — C4' where a nucleotide has no phosphate) of each continuous polymer segment,
//! with spheres at the joints.

use crate::cartoon::{find_atom, polymer_segments, SegmentKind};
use ferromol_data::scene::{CylinderCaps, Primitive, RenderObject};
use ferromol_data::Structure;

/// Backbone geometry of the first model: sticks and joint spheres of `radius`, grouped by
/// backbone atom (each stick half by its end's residue).
pub fn backbone_geometry(s: &Structure, radius: f32) -> Vec<RenderObject> {
    let (mut centers, mut atoms) = (Vec::new(), Vec::new());
    let (mut starts, mut ends, mut groups) = (Vec::new(), Vec::new(), Vec::new());
    for seg in polymer_segments(s, 0) {
        let joints: Vec<u32> = seg
            .residues
            .iter()
            .map(|t| match seg.kind {
                SegmentKind::Protein => t.atom,
                SegmentKind::Nucleic => find_atom(s, t.residue as usize, &["P"]).unwrap_or(t.atom),
            })
            .collect();
        let pos = |a: u32| s.atoms.position[a as usize];
        for &a in &joints {
            centers.push(pos(a));
            atoms.push(a);
        }
        for w in joints.windows(2) {
            starts.push(pos(w[0]));
            ends.push(pos(w[1]));
            groups.push([w[0], w[1]]);
        }
    }
    vec![
        RenderObject::new(Primitive::Spheres {
            centers,
            radii: vec![radius],
            groups: Some(atoms),
        }),
        RenderObject::new(Primitive::Cylinders {
            starts,
            ends,
            radii: vec![radius],
            caps: CylinderCaps::None,
            groups: Some(groups),
        }),
    ]
}
