//! ferromol's data model: structures, trajectories, particles, volumes, meshes and tables.
//!
//! Plain data, no graph and no I/O: readers live in `ferromol-io`, the module graph in `ferromol-core`.

pub mod element;
pub mod merge;
pub mod mesh;
pub mod particles;
pub mod residue;
pub mod scene;
pub mod select;
pub mod structure;
mod subset;
pub mod symmetry;
pub mod table;
pub mod trajectory;
pub mod volume;

pub use mesh::Mesh;
pub use particles::*;
pub use structure::*;
pub use table::{Column, Table};
pub use trajectory::*;
pub use volume::*;
