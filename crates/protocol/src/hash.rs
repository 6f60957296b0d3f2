//! Content hashes of render objects: the identity by which a server recognises an object
//! that a rebuild left unchanged, so it need not send it again.

use crate::object::write_object;
use crate::quant::Quantization;
use crate::wire::Writer;
use ferromol_data::scene::RenderObject;
use std::hash::Hasher;

/// A 64-bit hash of everything in `object` (geometry at full precision, style, flags,
/// instances). Equal objects hash equal; the hash is stable within one build of the server.
pub fn content_hash(object: &RenderObject) -> u64 {
    let mut w = Writer::default();
    write_object(&mut w, object, Quantization::Float32);
    let mut h = std::hash::DefaultHasher::new();
    h.write(&w.buf);
    h.finish()
}
