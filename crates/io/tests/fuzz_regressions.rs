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

/// Reads a selection input as text.
fn selection(name: &str) -> String {
    String::from_utf8(input(name)).expect("selection inputs are UTF-8")
}

/// 5000 nested `not`s or parentheses overflowed the stack in the recursive-descent parser.
#[test]
fn select_deep_nesting_is_an_error() {
    use ferromol_data::select::Selection;
    for name in ["select_deep_not.txt", "select_deep_parens.txt"] {
        let e = Selection::parse(&selection(name)).expect_err(name);
        assert!(e.message.contains("nested deeper"), "{name}: {e}");
    }
    // Moderate nesting still parses.
    let ok = format!("{}all{}", "(not ".repeat(50), ")".repeat(50));
    assert!(Selection::parse(&ok).is_ok());
}

/// A long `and` chain used to build a tree as deep as the chain is long, which the evaluator and
/// `Drop` walk recursively; it is now balanced.
#[test]
fn select_long_chains_evaluate() {
    use ferromol_data::select::Selection;
    let pdb = format!(
        "{}/../../testdata/structures/1orc.pdb",
        env!("CARGO_MANIFEST_DIR")
    );
    let bytes = std::fs::read(&pdb).unwrap_or_else(|e| panic!("{pdb} missing: {e}"));
    let s = ferromol_io::pdb::read(&bytes, Path::new(&pdb)).unwrap();
    let sel = Selection::parse(&selection("select_long_and_chain.txt")).unwrap();
    assert_eq!(sel.count(&s), s.atom_count());
    let or = format!("{}none", "none or ".repeat(20_000));
    assert_eq!(Selection::parse(&or).unwrap().count(&s), 0);
}

/// `M  CHG` with a count near `usize::MAX / 2`: `1 + 2 * n` overflowed (panic in debug builds).
#[test]
fn sdf_huge_chg_count_is_an_error() {
    let name = "sdf_chg_count_overflow.sdf";
    let e = ferromol_io::sdf::read(&input(name), Path::new(name)).expect_err(name);
    let msg = e.to_string();
    assert!(msg.contains(name) && msg.contains("CHG"), "{msg}");
}
