//! Gaussian surface timings next to Mol*'s (ARCHITECTURE.md §4, Mol* 5.11 in Node, 2 cores).
//!
//! Run with `cargo bench -p ferromol-compute --bench surface`. Prints the median of several
//! runs for density and marching cubes separately, on all threads and on one thread (Mol*'s
//! CPU path is single-threaded).

#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;

use std::time::Instant;

use ferromol_compute::surface::{marching_cubes, structure_density, GaussianParams};
use ferromol_data::Volume;

/// CPU time of all threads of this process in ns (Linux `schedstat`; 0 elsewhere), so
/// single-thread figures stay meaningful on a loaded machine.
fn cpu_ns() -> u64 {
    let Ok(dir) = std::fs::read_dir("/proc/self/task") else {
        return 0;
    };
    dir.filter_map(|e| std::fs::read_to_string(e.ok()?.path().join("schedstat")).ok())
        .filter_map(|t| t.split_whitespace().next()?.parse::<u64>().ok())
        .sum()
}

/// Median wall time and median CPU time in ms of `runs` calls, and the last result.
fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> ((f64, f64), T) {
    let (mut wall, mut cpu) = (Vec::with_capacity(runs), Vec::with_capacity(runs));
    let mut last = None;
    for _ in 0..runs {
        let (t, c) = (Instant::now(), cpu_ns());
        let out = f();
        wall.push(t.elapsed().as_secs_f64() * 1e3);
        cpu.push(cpu_ns().saturating_sub(c) as f64 * 1e-6);
        last = Some(out);
    }
    wall.sort_by(|a, b| a.total_cmp(b));
    cpu.sort_by(|a, b| a.total_cmp(b));
    (
        (wall[runs / 2], cpu[runs / 2]),
        last.expect("at least one run"),
    )
}

fn gyroid(n: usize, periods: f32) -> Volume {
    let w = periods * 2.0 * std::f32::consts::PI / (n - 1) as f32;
    let mut data = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let (x, y, z) = (i as f32 * w, j as f32 * w, k as f32 * w);
                data.push(x.sin() * y.cos() + y.sin() * z.cos() + z.sin() * x.cos());
            }
        }
    }
    Volume {
        dims: [n; 3],
        data,
        axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ..Default::default()
    }
}

/// "wall ms (cpu ms)  Mol* ms  ratio" for one row; the ratio uses wall time.
fn row(name: String, (wall, cpu): (f64, f64), molstar: Option<f64>) {
    let theirs = match molstar {
        Some(m) => format!("{m:>6.0} ms  {:>5.1}x", m / wall),
        None => "     —".to_string(),
    };
    println!("{name:<36} {wall:>7.1} ms ({cpu:>6.1} cpu)  {theirs}");
}

/// The test structure; `FERROMOL_ADK` overrides its path (for running the binary elsewhere).
fn load_adk() -> ferromol_data::Structure {
    match std::env::var("FERROMOL_ADK") {
        Ok(path) => {
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
            pdbmini::parse(&text)
        }
        Err(_) => pdbmini::load("adk_open.pdb"),
    }
}

/// Whether the phase is selected by `SURFACE_BENCH` (a comma list; all when unset).
fn wanted(phase: &str) -> bool {
    std::env::var("SURFACE_BENCH").map_or(true, |v| v.split(',').any(|p| p == phase))
}

fn run(label: &str) {
    let s = load_adk();
    println!(
        "\n[{label}: {} rayon threads]",
        rayon::current_num_threads()
    );
    println!(
        "{:<36} {:>22}  {:>9}  Mol*/ours",
        "case", "ferromol wall (cpu)", "Mol*"
    );
    for (res, molstar_density, molstar_mc) in
        [(0.5f32, Some(200.0), Some(210.0)), (1.0, None, None)]
    {
        let p = GaussianParams {
            resolution: res,
            ..Default::default()
        };
        let runs = |phase| if wanted(phase) { 9 } else { 1 };
        let (td, (v, ids)) = time(runs("density"), || structure_density(&s, &p));
        let (tm, m) = time(runs("mc"), || marching_cubes(&v, p.iso_level(), Some(&ids)));
        let dims = format!("{}x{}x{}", v.dims[0], v.dims[1], v.dims[2]);
        row(format!("adk density {res} Å ({dims})"), td, molstar_density);
        let tri = m.triangles.len() / 1000;
        row(
            format!("adk marching cubes {res} Å ({tri}k tri)"),
            tm,
            molstar_mc,
        );
    }
    if !wanted("gyroid") {
        return;
    }
    let g = gyroid(128, 4.0);
    let (tg, m) = time(7, || marching_cubes(&g, 0.0, None));
    let tri = m.triangles.len() / 1000;
    // Mol*: 750-900 ms; the middle is used for the ratio.
    row(format!("gyroid 128³ MC ({tri}k tri)"), tg, Some(825.0));
}

fn main() {
    if std::env::var("SURFACE_BENCH_ONE").is_err() {
        run("all threads");
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool")
        .install(|| run("one thread"));
}
