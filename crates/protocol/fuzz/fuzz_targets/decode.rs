#![no_main]
//! Fuzzes `ferromol_protocol::decode`, the one entry point for frames from the network (a
//! server decodes every client's frames, a client the server's): any input must give `Ok` or
//! a `ProtocolError`, never a panic, hang or huge allocation. A frame that decodes must also
//! apply to a client's scene copy without panicking, and encode again into a frame that
//! decodes to the same message.

use ferromol_protocol::apply::SceneCopy;
use ferromol_protocol::{decode, encode, EncodeOptions, Quantization};
use libfuzzer_sys::fuzz_target;

/// Small enough that the fuzzer's own memory limit is never what stops a bomb.
const MAX_LEN: usize = 1 << 24;

fuzz_target!(|data: &[u8]| {
    let Ok(msg) = decode(data, MAX_LEN) else {
        return;
    };
    let mut copy = SceneCopy::default();
    let _ = copy.apply(&msg);
    let _ = copy.apply(&msg);
    let opts = EncodeOptions {
        quantization: Quantization::Float32,
        ..Default::default()
    };
    // Float32 keeps the values as decoded, so the message must come back equal.
    let again = decode(&encode(&msg, opts), usize::MAX / 2).expect("a decoded message re-encodes");
    assert!(again == msg || format!("{again:?}") == format!("{msg:?}"), "round trip changed {msg:?}");
});
