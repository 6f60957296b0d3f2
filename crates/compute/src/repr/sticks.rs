//! Atoms and bonds as spheres and cylinders: ball-and-stick and licorice geometry.

use ferromol_data::scene::{CylinderCaps, Primitive, RenderObject};
use ferromol_data::Structure;

/// Bond cylinders of one radius whose halves carry the groups of their atoms.
pub(crate) fn bond_cylinders(s: &Structure, radius: f32, caps: CylinderCaps) -> RenderObject {
    let pos = &s.atoms.position;
    RenderObject::new(Primitive::Cylinders {
        starts: s.bonds.iter().map(|b| pos[b.a as usize]).collect(),
        ends: s.bonds.iter().map(|b| pos[b.b as usize]).collect(),
        radii: vec![radius],
        caps,
        groups: Some(s.bonds.iter().map(|b| [b.a, b.b]).collect()),
    })
}

/// Spheres at the atoms with the given radii (one per atom, or one for all); group = atom.
pub(crate) fn atom_spheres(s: &Structure, radii: Vec<f32>) -> RenderObject {
    RenderObject::new(Primitive::Spheres {
        centers: s.atoms.position.clone(),
        radii,
        groups: None,
    })
}

/// Ball-and-stick geometry: atom spheres of `radii` (per atom) and bond cylinders of
/// `bond_radius`, both grouped by atom.
pub fn ball_and_stick_geometry(
    s: &Structure,
    radii: Vec<f32>,
    bond_radius: f32,
) -> Vec<RenderObject> {
    vec![
        atom_spheres(s, radii),
        bond_cylinders(s, bond_radius, CylinderCaps::Flat),
    ]
}

/// Licorice geometry: bonds as sticks of `radius` and atoms as spheres of the same radius,
/// so sticks meet in smooth joints and lone atoms (ions, waters without hydrogens) still show.
pub fn licorice_geometry(s: &Structure, radius: f32) -> Vec<RenderObject> {
    vec![
        atom_spheres(s, vec![radius]),
        bond_cylinders(s, radius, CylinderCaps::None),
    ]
}
