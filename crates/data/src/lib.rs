//! ferromol's data model: structures, trajectories, particles, volumes, meshes and tables.
//!
//! Plain data, no graph and no I/O: readers live in `ferromol-io`, the module graph in `ferromol-core`.

pub mod element;
pub mod merge;
pub mod particles;
pub mod residue;
pub mod scene;
pub mod select;
pub mod structure;
mod subset;
pub mod trajectory;
pub mod volume;

pub use particles::*;
pub use structure::*;
pub use trajectory::*;
pub use volume::*;
