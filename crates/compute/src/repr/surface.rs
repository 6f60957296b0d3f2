//! Surface representations: Mol*'s Gaussian surface and molecular (SES) surface, and the
//! solvent-accessible surface, as mesh objects.

use super::color::{atom_colors, ColorTheme};
use crate::surface::{
    gaussian_surface, molecular_surface, GaussianParams, MolecularSurfaceKind,
    MolecularSurfaceParams,
};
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

/// SES / SAS options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MolecularSurfaceRepr {
    /// Which surface.
    pub kind: MolecularSurfaceKind,
    /// Probe, grid and probe positions; a resolution ≤ 0 picks the automatic quality.
    pub params: MolecularSurfaceParams,
    /// Colour theme (vertex colours follow the atom that set each vertex's field value).
    pub theme: ColorTheme,
}

impl Default for MolecularSurfaceRepr {
    fn default() -> Self {
        MolecularSurfaceRepr {
            kind: MolecularSurfaceKind::Ses,
            params: MolecularSurfaceParams::default(),
            theme: ColorTheme::Chain,
        }
    }
}

/// The SES or SAS mesh of the first model; a resolution ≤ 0 uses the same atom-count quality
/// table as the Gaussian surface.
pub fn molecular_surface_mesh(s: &Structure, p: &MolecularSurfaceRepr) -> Mesh {
    let mut q = p.params;
    if q.resolution <= 0.0 {
        q.resolution = GaussianParams::auto_resolution(s.atom_count());
    }
    molecular_surface(s, p.kind, &q)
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
