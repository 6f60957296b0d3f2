//! Wall-clock timings of DSSP and SASA on the benchmark structures (no harness):
//! `cargo bench -p ferromol-compute --bench dssp_sasa`. Prints the median of several runs in ms.

use std::path::Path;
use std::time::Instant;

use ferromol_compute::dssp::{dssp_with, DsspOptions, Flavour};
use ferromol_compute::sasa::sasa;

const SHARED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/structures"
);

/// Median wall time of `runs` calls in ms.
fn median_ms<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(f());
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    println!("rayon threads: {}", rayon::current_num_threads());
    for name in ["adk_open.pdb", "rho.pdb"] {
        let path = Path::new(SHARED).join(name);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let s = ferromol_io::pdb::read(&bytes, &path).expect("read");
        let mk = median_ms(7, || dssp_with(&s, DsspOptions::default()));
        let py = median_ms(7, || {
            dssp_with(
                &s,
                DsspOptions {
                    flavour: Flavour::Pydssp,
                    ..DsspOptions::default()
                },
            )
        });
        let sa = median_ms(5, || sasa(&s, 1.4, 100));
        println!(
            "{name}: {} atoms, {} residues: dssp (mkdssp) {mk:.2} ms, dssp (pydssp) {py:.2} ms, \
             sasa (100 points) {sa:.2} ms",
            s.atom_count(),
            s.residue_count()
        );
    }
}
