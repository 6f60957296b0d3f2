//! Backbone trace: cylinders joining consecutive trace atoms (CA of amino acids, C4' — or P —
//! of nucleotides) of each continuous polymer segment, with spheres at the joints.

use crate::cartoon::polymer_segments;
use ferromol_data::scene::{CylinderCaps, Primitive, RenderObject};
use ferromol_data::Structure;

/// Backbone geometry of the first model: sticks and joint spheres of `radius`, grouped by trace
/// atom (each stick half by the residue it starts from).
pub fn backbone_geometry(s: &Structure, radius: f32) -> Vec<RenderObject> {
    let (mut centers, mut atoms) = (Vec::new(), Vec::new());
    let (mut starts, mut ends, mut groups) = (Vec::new(), Vec::new(), Vec::new());
    for seg in polymer_segments(s, 0) {
        for t in &seg.residues {
            centers.push(t.position);
            atoms.push(t.atom);
        }
        for w in seg.residues.windows(2) {
            starts.push(w[0].position);
            ends.push(w[1].position);
            groups.push([w[0].atom, w[1].atom]);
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
