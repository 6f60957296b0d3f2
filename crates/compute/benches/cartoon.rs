//! Cartoon mesh timing on a large cryo-EM ribosome (6ZU5, 165 k atoms, protein and RNA).
//!
//! Run with `cargo bench -p ferromol-compute --bench cartoon`. Prints the median of several
//! runs on all threads and on one thread; secondary structure comes from the file (DSSP runs
//! first, and is timed separately, when the file has none).

use std::path::Path;
use std::time::Instant;

use ferromol_compute::cartoon::{cartoon_geometry, cartoon_mesh, polymer_segments, CartoonParams};
use ferromol_data::SecondaryStructure;

/// Median wall time in ms of `runs` calls, and the last result.
fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut wall = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let out = f();
        wall.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some(out);
    }
    wall.sort_by(|a, b| a.total_cmp(b));
    (wall[runs / 2], last.expect("at least one run"))
}

fn main() {
    let path = std::env::var("FERROMOL_6ZU5").unwrap_or_else(|_| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/structures/mmcif_6zu5.cif"
        )
        .to_string()
    });
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let mut s = ferromol_io::cif::read_mmcif(&bytes, Path::new(&path))
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    let from_file = s
        .residues
        .secondary
        .iter()
        .filter(|&&c| c != SecondaryStructure::Coil)
        .count();
    let (t_dssp, ()) = time(1, || {
        ferromol_compute::dssp::assign_secondary(&mut s, false)
    });
    println!(
        "6zu5: {} atoms, {} residues, {from_file} with secondary structure from the file; \
         assign_secondary {t_dssp:.1} ms",
        s.atom_count(),
        s.residue_count()
    );
    let p = CartoonParams::default();
    let (m, info) = cartoon_geometry(&s, &p);
    println!(
        "{} pieces, {} arrows, {} base blocks, {} vertices, {} triangles",
        info.pieces,
        info.arrowheads.len(),
        info.base_blocks.len(),
        m.positions.len(),
        m.triangles.len()
    );
    drop(m);
    let report = |label: &str| {
        let (ts, _) = time(7, || polymer_segments(&s, 0));
        let (t, m) = time(7, || cartoon_mesh(&s, &p));
        println!(
            "[{label}] cartoon_mesh {t:>7.1} ms (of which tracing {ts:.1} ms), {} vertices",
            m.positions.len()
        );
    };
    report(&format!("{} threads", rayon::current_num_threads()));
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool")
        .install(|| report("1 thread"));
}
