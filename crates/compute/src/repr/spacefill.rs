//! Spacefill: one van der Waals sphere per atom.

use super::color::{atom_colors, ColorTheme};
use ferromol_data::scene::{ColorSource, Primitive, RenderObject, Style};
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

/// Spheres at the atoms with their van der Waals radii; group id = atom index.
pub fn spacefill(s: &Structure, p: &SpacefillParams) -> RenderObject {
    let radii = s
        .atoms
        .element
        .iter()
        .map(|e| e.vdw_radius() * p.size_factor)
        .collect();
    RenderObject::new(Primitive::Spheres {
        centers: s.atoms.position.clone(),
        radii,
        groups: None,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(atom_colors(s, p.theme)),
        ..Style::default()
    })
}
