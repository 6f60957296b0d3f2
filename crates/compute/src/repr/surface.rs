//! Gaussian surface representation: the Mol*-style molecular surface as a mesh object.

use super::color::{atom_colors, ColorTheme};
use crate::surface::{gaussian_surface, GaussianParams};
use ferromol_data::scene::{ColorSource, Primitive, RenderObject, Style};
use ferromol_data::{Mesh, Structure};

/// Gaussian-surface options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceParams {
    /// Density and grid parameters; a resolution ≤ 0 picks Mol*'s automatic quality.
    pub gaussian: GaussianParams,
    /// Colour theme (vertex colours follow the dominant atom of each vertex).
    pub theme: ColorTheme,
}

impl Default for SurfaceParams {
    fn default() -> Self {
        SurfaceParams {
            gaussian: GaussianParams::default(),
            theme: ColorTheme::Chain,
        }
    }
}

/// The surface mesh of the first model, with Mol*'s automatic resolution when asked for.
pub fn surface_mesh(s: &Structure, p: &SurfaceParams) -> Mesh {
    let mut g = p.gaussian;
    if g.resolution <= 0.0 {
        g.resolution = GaussianParams::auto_resolution(s.atom_count());
    }
    gaussian_surface(s, &g)
}

/// A mesh object whose vertex groups are atom indices, coloured per atom.
pub fn gaussian_surface_object(s: &Structure, p: &SurfaceParams) -> RenderObject {
    mesh_object(s, surface_mesh(s, p), p.theme)
}

/// Wraps a surface mesh (groups = atom indices) as a render object coloured per atom.
pub fn mesh_object(s: &Structure, mesh: Mesh, theme: ColorTheme) -> RenderObject {
    let indices = mesh.triangles.iter().flatten().copied().collect();
    RenderObject::new(Primitive::Mesh {
        positions: mesh.positions,
        normals: mesh.normals,
        indices,
        groups: mesh.groups,
    })
    .with_style(Style {
        color: ColorSource::PerGroup(atom_colors(s, theme)),
        ..Style::default()
    })
}
