//! Ball-and-stick: small atom spheres joined by bond cylinders coloured half by half.

use super::color::{atom_colors, ColorTheme};
use ferromol_data::scene::{ColorSource, CylinderCaps, Primitive, RenderObject, Style};
use ferromol_data::Structure;

/// Ball-and-stick options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallAndStickParams {
    /// Atom sphere radius as a fraction of the van der Waals radius.
    pub atom_scale: f32,
    /// Bond cylinder radius in Å.
    pub bond_radius: f32,
    /// Colour theme.
    pub theme: ColorTheme,
}

impl Default for BallAndStickParams {
    fn default() -> Self {
        BallAndStickParams {
            atom_scale: 0.25,
            bond_radius: 0.15,
            theme: ColorTheme::Element,
        }
    }
}

/// Two objects: atom spheres (group = atom index) and bond cylinders whose halves carry the
/// groups of their atoms, so both share one per-atom colour table.
pub fn ball_and_stick(s: &Structure, p: &BallAndStickParams) -> Vec<RenderObject> {
    let colors = atom_colors(s, p.theme);
    let style = Style {
        color: ColorSource::PerGroup(colors),
        ..Style::default()
    };
    let radii = s
        .atoms
        .element
        .iter()
        .map(|e| e.vdw_radius() * p.atom_scale)
        .collect();
    let atoms = RenderObject::new(Primitive::Spheres {
        centers: s.atoms.position.clone(),
        radii,
        groups: None,
    })
    .with_style(style.clone());
    let pos = &s.atoms.position;
    let bonds = RenderObject::new(Primitive::Cylinders {
        starts: s.bonds.iter().map(|b| pos[b.a as usize]).collect(),
        ends: s.bonds.iter().map(|b| pos[b.b as usize]).collect(),
        radii: vec![p.bond_radius],
        caps: CylinderCaps::Flat,
        groups: Some(s.bonds.iter().map(|b| [b.a, b.b]).collect()),
    })
    .with_style(style);
    vec![atoms, bonds]
}
