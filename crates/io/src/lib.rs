//! Readers and writers for the file formats molecular and particle scientists use.
//!
//! Every reader takes bytes (already decompressed) plus the path for messages, and returns
//! plain `ferromol-data` values or an [`IoError`] naming the file and the line or byte offset.

pub mod error;

pub use error::{IoError, Location, Result};

pub mod ccp4;
pub mod cube;
pub mod dx;
pub mod lammps;
pub mod mol2;
pub(crate) mod molcommon;
pub mod prmtop;
pub mod psf;
pub mod sdf;
pub mod xyz;
