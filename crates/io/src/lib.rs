//! Readers and writers for the file formats molecular and particle scientists use.
//!
//! Every reader takes bytes (already decompressed) plus the path for messages, and returns
//! plain `ferromol-data` values or an [`IoError`] naming the file and the line or byte offset.

pub mod ccp4;
pub mod cif;
pub mod compress;
pub mod cube;
pub mod dcd;
pub mod detect;
pub mod dx;
pub mod error;
pub mod gro;
pub mod lammps;
pub mod mesh_out;
pub mod mmpld;
pub mod mol2;
pub(crate) mod molcommon;
pub mod netcdf;
pub mod open;
pub mod pdb;
pub mod prmtop;
pub mod psf;
pub mod sdf;
pub mod trr;
pub mod xtc;
pub mod xyz;

pub use detect::{detect, read_bytes, read_structure, Format};
pub use error::{IoError, Location, Result};
