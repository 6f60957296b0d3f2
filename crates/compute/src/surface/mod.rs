//! Molecular surfaces: Gaussian density, solvent-excluded (SES) and solvent-accessible (SAS)
//! distance fields, marching cubes and mesh post-processing.
//!
//! [`gaussian_surface`] follows Mol*'s Gaussian surface (same density, grid, padding and iso
//! level); [`ses_surface`] gives Mol*'s molecular surface (same grid, probe and iso level) from
//! a field of its own, the distance to a sampled SAS (see [`ses`]); both run in parallel.

pub mod density;
mod density_rows;
mod fused;
pub mod marching_cubes;
mod mc_bits;
pub mod mc_tables;
mod sampling;
pub mod sas;
pub mod ses;
mod slabs;
pub mod smooth;

pub use density::{
    first_model_atoms, gaussian_density, structure_density, GaussianParams, NO_ATOM,
};
pub use fused::gaussian_mesh;
pub use marching_cubes::marching_cubes;
pub use sas::sas_field;
pub use ses::{ses_field, MolecularSurfaceParams};
pub use smooth::{laplacian_smooth, recompute_normals, smooth_colors, Adjacency};

use ferromol_data::{Mesh, Structure};

/// Mol*'s Gaussian surface of a structure's first model; vertex groups are atom indices.
/// The same mesh as [`marching_cubes`] of [`structure_density`] at `p.iso_level()`, made
/// without the grid ([`gaussian_mesh`]).
pub fn gaussian_surface(s: &Structure, p: &GaussianParams) -> Mesh {
    let (pos, radii, first) = first_model_spheres(s);
    let mut m = gaussian_mesh(pos, &radii, p);
    if first > 0 {
        if let Some(g) = &mut m.groups {
            g.iter_mut()
                .filter(|g| **g != NO_ATOM)
                .for_each(|g| *g += first);
        }
    }
    m
}

/// Which distance-field surface to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MolecularSurfaceKind {
    /// Solvent-excluded surface: where the probe's surface can reach (Mol*'s molecular surface).
    #[default]
    Ses,
    /// Solvent-accessible surface: where the probe's centre can reach.
    Sas,
}

/// The first model's atom positions and van der Waals radii, and the index of its first atom.
fn first_model_spheres(s: &Structure) -> (&[[f32; 3]], Vec<f32>, u32) {
    let atoms = first_model_atoms(s);
    let radii = s.atoms.element[atoms.clone()]
        .iter()
        .map(|e| e.vdw_radius())
        .collect();
    (&s.atoms.position[atoms.clone()], radii, atoms.start as u32)
}

/// The SES or SAS of a structure's first model (van der Waals radii); vertex groups are atom
/// indices into the structure.
pub fn molecular_surface(
    s: &Structure,
    kind: MolecularSurfaceKind,
    p: &MolecularSurfaceParams,
) -> Mesh {
    let (pos, radii, first) = first_model_spheres(s);
    let (v, ids, iso) = match kind {
        MolecularSurfaceKind::Ses => {
            let (v, ids) = ses_field(pos, &radii, p);
            (v, ids, p.probe_radius.max(0.0))
        }
        MolecularSurfaceKind::Sas => {
            let (v, ids) = sas_field(pos, &radii, p);
            (v, ids, 0.0)
        }
    };
    let mut m = marching_cubes(&v, iso, Some(&ids));
    if let Some(g) = &mut m.groups {
        // A vertex between two points whose projections were all buried has no atom yet:
        // give it the nearest one, so every group names an atom.
        if g.contains(&NO_ATOM) {
            let grid = crate::NeighbourGrid::new(pos, 4.0);
            for (g, q) in g.iter_mut().zip(&m.positions) {
                if *g == NO_ATOM {
                    *g = grid.k_nearest(*q, 1).first().map_or(0, |n| n.0);
                }
            }
        }
        g.iter_mut().for_each(|g| *g += first);
    }
    m
}

/// Mol*'s molecular (solvent-excluded) surface of a structure's first model.
pub fn ses_surface(s: &Structure, p: &MolecularSurfaceParams) -> Mesh {
    molecular_surface(s, MolecularSurfaceKind::Ses, p)
}

/// The solvent-accessible surface of a structure's first model.
pub fn sas_surface(s: &Structure, p: &MolecularSurfaceParams) -> Mesh {
    molecular_surface(s, MolecularSurfaceKind::Sas, p)
}
