//! ferromol's data model: structures, trajectories, particles, volumes, meshes and tables.
//!
//! Plain data, no graph and no I/O: readers live in `ferromol-io`, the module graph in `ferromol-core`.

pub mod element;
pub mod structure;

pub use structure::*;
pub mod volume;
pub use volume::*;
