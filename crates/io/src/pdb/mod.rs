//! PDB format: reader and writer.

mod biomt;
pub mod hy36;
mod read;
mod write;

pub use read::{guess_element, read};
pub use write::{write, write_to};
