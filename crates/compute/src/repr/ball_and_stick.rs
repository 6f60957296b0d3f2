//! Ball-and-stick: small atom spheres joined by bond cylinders coloured half by half.

use super::color::{atom_colors, ColorTheme};
use super::paint::{paint, StyleOverrides};
use super::sticks::ball_and_stick_geometry;
use ferromol_data::scene::RenderObject;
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
    let radii = s
        .atoms
        .element
        .iter()
        .map(|e| e.vdw_radius() * p.atom_scale)
        .collect();
    let mut objects = ball_and_stick_geometry(s, radii, p.bond_radius);
    paint(
        &mut objects,
        &atom_colors(s, p.theme),
        &StyleOverrides::default(),
    );
    objects
}
