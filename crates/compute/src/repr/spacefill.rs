//! Spacefill: one sphere per atom, van der Waals sized by default.

use super::color::{atom_colors, ColorTheme};
use super::paint::{paint, StyleOverrides};
use super::sticks::atom_spheres;
use ferromol_data::scene::RenderObject;
use ferromol_data::Structure;

/// Spacefill options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpacefillParams {
    /// Multiplier on van der Waals radii.
    pub size_factor: f32,
    /// Colour theme.
    pub theme: ColorTheme,
}

impl Default for SpacefillParams {
    fn default() -> Self {
        SpacefillParams {
            size_factor: 1.0,
            theme: ColorTheme::Auto,
        }
    }
}

/// Spacefill geometry: spheres at the atoms with `radii` (one per atom); group = atom.
pub fn spacefill_geometry(s: &Structure, radii: Vec<f32>) -> Vec<RenderObject> {
    vec![atom_spheres(s, radii)]
}

/// Spheres at the atoms with their van der Waals radii, coloured by the theme.
pub fn spacefill(s: &Structure, p: &SpacefillParams) -> RenderObject {
    let radii = s
        .atoms
        .element
        .iter()
        .map(|e| e.vdw_radius() * p.size_factor)
        .collect();
    let mut objects = spacefill_geometry(s, radii);
    paint(
        &mut objects,
        &atom_colors(s, p.theme),
        &StyleOverrides::default(),
    );
    objects.pop().expect("one object")
}
