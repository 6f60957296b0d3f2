#![no_main]
//! Fuzzes ferromol_io::netcdf (AMBER NetCDF trajectories): any input must give `Ok` or an `IoError`, never a panic, hang or huge allocation.

use ferromol_data::TrajectorySource;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.nc");
    if let Ok(mut r) = ferromol_io::netcdf::AmberNetcdfReader::new(std::io::Cursor::new(data), path) {
        let n = r.frame_count();
        for i in [0, n.saturating_sub(1), n] {
            let _ = r.read_frame(i);
        }
    }
});
