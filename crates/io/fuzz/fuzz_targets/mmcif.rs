#![no_main]
//! Fuzzes ferromol_io::cif::read_mmcif: any input must give `Ok` or an `IoError`, never a panic, hang or huge allocation.

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let _ = ferromol_io::cif::read_mmcif(data, Path::new("fuzz.cif"));
});
