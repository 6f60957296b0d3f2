//! ferromol's geometric computations on structures: neighbour search, bond perception,
//! secondary structure (DSSP), solvent-accessible surface area, Gaussian surfaces with
//! marching cubes, cartoon geometry (ribbons, arrows, tubes and base blocks), and
//! representations (render objects for the engines).
//!
//! Everything here works on `ferromol-data` types and is parallelised with rayon where the
//! input is large enough to pay for it.

pub mod axes;
pub mod bonds;
pub mod dssp;
pub mod grid;
mod pages;
mod templates;

pub use axes::principal_axes;
pub use bonds::{compute_bonds, compute_bonds_with, BondOptions};
pub use dssp::{assign_secondary, dssp, dssp_codes, DsspOptions};
pub use grid::NeighbourGrid;
pub use sasa::{sasa, sasa_with, SasaOptions, SasaResult};
pub mod cartoon;
pub mod repr;
pub mod sasa;
pub mod simd;
pub mod surface;
