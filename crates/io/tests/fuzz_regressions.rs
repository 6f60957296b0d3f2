//! Inputs the fuzz targets in `crates/io/fuzz` found crashing a reader, minimised; each must now
//! give an `IoError` (or a value) without panicking, hanging or allocating without bound.

use std::path::Path;

/// Reads a minimised crash input from `tests/fuzz_regressions/`.
fn input(name: &str) -> Vec<u8> {
    let p = format!(
        "{}/tests/fuzz_regressions/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&p).unwrap_or_else(|e| panic!("fuzz regression input {p} missing: {e}"))
}

/// Reads an input with `read_mmcif`, which must fail with an error naming the file.
fn mmcif_fails(name: &str) -> String {
    let e = ferromol_io::cif::read_mmcif(&input(name), Path::new(name))
        .expect_err("a hostile input must be rejected");
    let msg = e.to_string();
    assert!(msg.contains(name), "error does not name the file: {msg}");
    msg
}

/// `oper_expression` with many wide ranges: each range was expanded to id strings before the
/// product was checked, so a 30 KB file took seconds and gigabytes.
#[test]
fn mmcif_assembly_wide_ranges_fail_fast() {
    let t = std::time::Instant::now();
    let msg = mmcif_fails("mmcif_assembly_wide_ranges.cif");
    assert!(msg.contains("oper_expression"), "{msg}");
    assert!(t.elapsed().as_secs() < 5, "took {:?}", t.elapsed());
}

/// A 2 KB BinaryCIF whose columns RunLength-expand to 64 M values each: 2.7 GB before the fix.
#[test]
fn bcif_runlength_bomb_is_rejected() {
    let name = "bcif_runlength_bomb.bcif";
    let e = ferromol_io::cif::read_bcif(&input(name), Path::new(name))
        .expect_err("a RunLength bomb must be rejected");
    let msg = e.to_string();
    assert!(msg.contains(name) && msg.contains("RunLength"), "{msg}");
}
