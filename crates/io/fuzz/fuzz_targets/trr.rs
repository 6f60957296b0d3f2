#![no_main]
//! Fuzzes ferromol_io::trr::read and the streaming `TrrReader`: any input must give `Ok` or an `IoError`, never a panic, hang or huge allocation.

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.trr");
    let _ = ferromol_io::trr::read(data, path);
    if let Ok(mut r) = ferromol_io::trr::TrrReader::new(std::io::Cursor::new(data), path) {
        let n = r.headers().len();
        for i in [0, n.saturating_sub(1), n] {
            let _ = r.read_frame(i);
        }
    }
});
