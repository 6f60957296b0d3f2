//! ferromol's scene protocol: the binary messages a `ferromol serve` server and its browser
//! clients exchange over a WebSocket. Pure Rust with no I/O, so the same code runs in the
//! server and in the wasm32 client. The byte layout is specified in `docs/protocol.md`.
//!
//! Every message is one envelope (16-byte header + payload, optionally lz4-compressed).
//! Positions travel quantized within their array's bounds (16 bits per axis by default,
//! 8 for previews, or full `f32`), ids as varint deltas, colours as RGBA8.

pub mod apply;
mod envelope;
mod error;
mod hash;
mod message;
mod object;
pub mod quant;
pub mod wire;

pub use envelope::{decode, encode, Compression, EncodeOptions, HEADER_LEN, MAGIC};
pub use error::{ProtocolError, Result};
pub use hash::content_hash;
pub use message::{Message, ObjectEntry, PickInfo, SceneSnapshot, SelectMode};
pub use quant::Quantization;

/// The protocol version this build speaks; peers with another version are refused.
/// Version 2 gave objects content hashes, made `Remove` drop one id (`Order` moves them)
/// and dropped the Blinn-Phong `shininess` from materials; version 3 added the shared
/// selection (`Select`, `Marks`); version 4 the per-instance-group colours (colour tag 3).
pub const VERSION: u16 = 4;

/// Sorted, disjoint half-open ranges covering the ascending ids `ids` (the `Marks` form).
pub use ferromol_data::select::id_ranges;

/// The default limit on a decompressed message (bigger messages are refused unread).
pub const DEFAULT_MAX_MESSAGE: usize = 512 << 20;
