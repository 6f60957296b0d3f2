//! Molecular surfaces: Gaussian density, marching cubes and mesh post-processing.
//!
//! [`gaussian_surface`] follows Mol*'s Gaussian surface (same density, grid, padding and iso
//! level), computed in parallel.

pub mod density;
pub mod marching_cubes;
pub mod mc_tables;
pub mod smooth;

pub use density::{
    first_model_atoms, gaussian_density, structure_density, GaussianParams, NO_ATOM,
};
pub use marching_cubes::marching_cubes;
pub use smooth::{laplacian_smooth, recompute_normals, smooth_colors, Adjacency};

use ferromol_data::{Mesh, Structure};

/// Mol*'s Gaussian surface of a structure's first model; vertex groups are atom indices.
pub fn gaussian_surface(s: &Structure, p: &GaussianParams) -> Mesh {
    let (v, ids) = structure_density(s, p);
    marching_cubes(&v, p.iso_level(), Some(&ids))
}
