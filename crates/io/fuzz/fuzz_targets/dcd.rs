#![no_main]
//! Fuzzes ferromol_io::dcd::read and the streaming `DcdReader`: any input must give `Ok` or an `IoError`, never a panic, hang or huge allocation.

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.dcd");
    let _ = ferromol_io::dcd::read(data, path);
    if let Ok(mut r) = ferromol_io::dcd::DcdReader::new(std::io::Cursor::new(data), path) {
        let n = r.header().nset.max(0) as usize;
        for i in [0, n.saturating_sub(1), n] {
            let _ = r.read_frame(i);
        }
    }
});
