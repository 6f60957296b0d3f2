//! Helpers shared by the structure reader tests (included with `mod`).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use ferromol_data::Structure;

/// Path of a test file copied into the repository.
pub fn testdata(name: &str) -> PathBuf {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../testdata/structures"
    ))
    .join(name)
}

/// Path of a large file in the shared data set.
pub fn shared(name: &str) -> PathBuf {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/structures"
    ))
    .join(name)
}

/// Reads a file or fails with a clear message.
pub fn bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("test file {} missing: {e}", path.display()))
}

/// Figures of model 1 as the MANIFEST counts them: atoms, residues, distinct author chains.
pub fn model1(s: &Structure) -> (usize, usize, usize) {
    (
        s.model_atoms(0).len(),
        s.model_residues(0).len(),
        s.author_chain_names(0).len(),
    )
}

/// Atoms with an alternate location in model 1.
pub fn altlocs(s: &Structure) -> usize {
    s.model_atoms(0)
        .filter(|&i| !matches!(s.atoms.alt_loc[i as usize], ' ' | '\0'))
        .count()
}

/// Residues with an insertion code in model 1.
pub fn insertions(s: &Structure) -> usize {
    s.model_residues(0)
        .filter(|&r| s.residues.insertion_code[r as usize] != ' ')
        .count()
}

/// Asserts the internal ranges of a structure are consistent.
pub fn check_hierarchy(s: &Structure) {
    let n = s.atom_count() as u32;
    let mut next = 0;
    for (r, range) in s.residues.atoms.iter().enumerate() {
        assert_eq!(range.start, next, "residue {r} not contiguous");
        assert!(range.end > range.start, "empty residue {r}");
        for a in range.clone() {
            assert_eq!(s.atoms.residue[a as usize], r as u32);
        }
        next = range.end;
    }
    assert_eq!(next, n);
    for (c, range) in s.chains.residues.iter().enumerate() {
        for r in range.clone() {
            assert_eq!(s.residues.chain[r as usize], c as u32);
        }
    }
    for (m, range) in s.models.chains.iter().enumerate() {
        for c in range.clone() {
            assert_eq!(s.chains.model[c as usize], m as u32);
        }
    }
    for b in &s.bonds {
        assert!(b.a < b.b && b.b < n);
    }
}

/// Truncates and corrupts `data` in many ways and runs `read` on each: it must never panic.
pub fn robustness(data: &[u8], read: impl Fn(&[u8]) -> bool) {
    let n = data.len();
    let steps = 97.min(n.max(1));
    for k in 0..steps {
        let cut = n * k / steps;
        let _ = read(&data[..cut]);
    }
    let mut rng: u64 = 0x9e3779b97f4a7c15;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    // More rounds on demand: FERROMOL_FUZZ_ROUNDS=20000 cargo test --release robustness
    let rounds: usize = std::env::var("FERROMOL_FUZZ_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(120);
    for _ in 0..rounds {
        let mut d = data.to_vec();
        for _ in 0..1 + next() % 8 {
            if d.is_empty() {
                break;
            }
            let i = (next() as usize) % d.len();
            d[i] = next() as u8;
        }
        let _ = read(&d);
    }
}
