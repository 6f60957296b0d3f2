#![no_main]
//! Fuzzes ferromol_io::detect::format_from_content: any input must give a format or `None`,
//! never a panic or a hang.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = ferromol_io::detect::format_from_content(data);
});
