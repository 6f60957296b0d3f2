//! Readers and writers for the file formats molecular and particle scientists use.
//!
//! Every reader takes bytes (already decompressed) plus the path for messages, and returns
//! plain `ferromol-data` values or an [`IoError`] naming the file and the line or byte offset.

pub mod dcd;
pub mod error;
pub mod gro;
pub mod mmpld;
pub mod trr;
pub mod xtc;

pub use error::{IoError, Location, Result};
pub mod cif;
pub mod compress;
pub mod detect;
pub mod pdb;
pub use detect::{detect, read_bytes, read_structure, Format};
