//! Helpers shared by the trajectory and particle tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// A file under the repository's `testdata/`.
pub fn testdata(rel: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/")).join(rel)
}

/// A file under the shared data folder next to the repository.
pub fn shared(rel: &str) -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/"
    ))
    .join(rel)
}

/// Reads a file or fails with a message naming it.
pub fn bytes(p: &std::path::Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("test file {} missing: {e}", p.display()))
}

/// Runs `f` on truncations and byte flips of `data`; `f` must not panic (errors are fine).
pub fn fuzz(data: &[u8], truncations: usize, flips: usize, mut f: impl FnMut(&[u8])) {
    let n = data.len();
    let step = (n / truncations.max(1)).max(1);
    let mut cut = 0;
    while cut < n {
        f(&data[..cut]);
        cut += step;
    }
    for cut in 0..n.min(128) {
        f(&data[..cut]);
    }
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut copy = data.to_vec();
    for _ in 0..flips {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let pos = (seed % n as u64) as usize;
        let old = copy[pos];
        copy[pos] = old ^ (1u8 << ((seed >> 60) & 7)) ^ ((seed >> 32) as u8);
        f(&copy);
        copy[pos] = old;
    }
    // Headers are where absurd counts come from: flip each of the first bytes too.
    for pos in 0..n.min(256) {
        let old = copy[pos];
        copy[pos] = !old;
        f(&copy);
        copy[pos] = old;
    }
}
