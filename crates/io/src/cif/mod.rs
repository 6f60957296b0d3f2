//! CIF formats: text CIF/mmCIF and BinaryCIF, sharing one category/column model.

pub mod assembly;
pub mod bcif;
pub mod doc;
pub mod lexer;
pub mod mmcif;
pub mod msgpack;
pub(crate) mod num;
pub mod write;

pub use bcif::{parse_bcif, read_bcif};
pub use doc::{Block, Category, Column, ColumnData, Document};
pub use lexer::parse;
pub use mmcif::{block_to_structure, read_mmcif};
pub use write::{write_mmcif, write_mmcif_to};

/// Reads mmCIF or BinaryCIF, told apart by the first byte (a MessagePack map starts BinaryCIF).
pub fn read(bytes: &[u8], path: &std::path::Path) -> crate::Result<ferromol_data::Structure> {
    match bytes.first() {
        Some(0x80..=0x8f | 0xde | 0xdf) => read_bcif(bytes, path),
        _ => read_mmcif(bytes, path),
    }
}
