//! ferromol's geometric computations on structures: neighbour search and bond perception.
//!
//! Everything here works on `ferromol-data` types and is parallelised with rayon where the
//! input is large enough to pay for it.

pub mod axes;
pub mod bonds;
pub mod grid;
mod templates;

pub use axes::principal_axes;
pub use bonds::{compute_bonds, compute_bonds_with, BondOptions};
pub use grid::NeighbourGrid;
pub mod repr;
pub mod surface;
