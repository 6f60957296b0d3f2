//! Helpers shared by the reader tests: finding test files, and damaging them.
#![allow(dead_code)]

/// A file from the repository's `testdata/`.
pub fn load(rel: &str) -> Vec<u8> {
    let p = format!("{}/../../testdata/{rel}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(&p).unwrap_or_else(|e| panic!("test file {p} missing: {e}"))
}

/// A file from the shared data set beside the repository.
pub fn load_shared(rel: &str) -> Vec<u8> {
    let p = format!("{}/../../../shared/data/{rel}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(&p).unwrap_or_else(|e| {
        panic!("shared test file {p} missing (it must lie beside the repo): {e}")
    })
}

/// Truncates at many offsets and overwrites bytes with separators, digits, signs, junk and the
/// format's own `special` characters; the reader may fail but must not panic.
pub fn fuzz<T>(bytes: &[u8], special: &[u8], f: impl Fn(&[u8]) -> T) {
    let step = (bytes.len() / 97).max(1);
    for cut in (0..bytes.len()).step_by(step) {
        let _ = f(&bytes[..cut]);
    }
    let mut b = bytes.to_vec();
    let values: Vec<u8> = [b'\n', b'9', b'-', 0xff, b' ']
        .iter()
        .chain(special)
        .copied()
        .collect();
    for i in (0..b.len()).step_by(step.max(3)) {
        let old = b[i];
        for &v in &values {
            b[i] = v;
            let _ = f(&b);
        }
        b[i] = old;
    }
}

/// `a` within an absolute tolerance of `b`.
pub fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol
}

/// `a` within a tolerance of `b` relative to `b`'s magnitude.
pub fn close_rel(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}
