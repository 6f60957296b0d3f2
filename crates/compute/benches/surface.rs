//! Surface and SASA timings next to Mol* (Node), scikit-image and freesasa.
//!
//! Run by `bench/surfaces/run.sh`, which measures the peers first and hands their times in
//! `SURFACE_PEERS` (lines `case<TAB>tool<TAB>cpu ms`); alone,
//! `cargo bench -p ferromol-compute --bench surface` prints ferromol's side only.
//! `SURFACE_EXPORT` names a folder to write the fields the peers need (the adk density for
//! scikit-image, the ~13 k-atom SASA structure for freesasa) and exit.
//!
//! Every case reports the median of several runs: wall time on all rayon threads, and CPU
//! time on one thread. The peers run single-threaded, and on a shared machine CPU time is the
//! fairer clock, so each ratio is given twice: peer CPU / ferromol one-thread CPU, and peer CPU
//! / ferromol all-thread wall.

#[path = "../../data/tests/common/pdbmini.rs"]
mod pdbmini;

use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use ferromol_compute::sasa::sasa;
use ferromol_compute::surface::{
    gaussian_surface, marching_cubes, ses_field, structure_density, GaussianParams,
    MolecularSurfaceParams,
};
use ferromol_data::{Structure, Volume};

const SHARED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/structures"
);

/// CPU time of the calling thread in ns (`CLOCK_THREAD_CPUTIME_ID`; 0 elsewhere than Linux).
/// The one-thread figures run the whole kernel on the calling worker of a one-thread pool, so
/// this is exactly its CPU time, page faults included. A per-process clock would also count
/// the global pool's idle workers spinning after the all-thread runs, and
/// `/proc/self/task/*/schedstat`, used before, lags by up to a scheduler tick (4 ms here)
/// for a running thread, as much as a whole marching-cubes run.
fn cpu_ns() -> u64 {
    #[cfg(target_os = "linux")]
    {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `t` is a valid timespec to write to.
        if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0 {
            return t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64;
        }
    }
    0
}

/// Median (wall ms, CPU ms) of `runs` calls; the minimum with `SURFACE_STAT=min`, which other
/// work on a shared machine disturbs less (for before/after comparisons while it is busy).
fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, f64) {
    let (mut wall, mut cpu) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        let (t, c) = (Instant::now(), cpu_ns());
        std::hint::black_box(f());
        wall.push(t.elapsed().as_secs_f64() * 1e3);
        cpu.push(cpu_ns().saturating_sub(c) as f64 * 1e-6);
    }
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    let at = if std::env::var("SURFACE_STAT").is_ok_and(|v| v == "min") {
        0
    } else {
        runs / 2
    };
    (wall[at], cpu[at])
}

/// (all-thread wall ms, one-thread CPU ms) of `f`.
fn both<T>(runs: usize, f: impl Fn() -> T + Sync) -> (f64, f64) {
    let (wall, _) = time(runs, &f);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let (_, cpu1) = one.install(|| time(runs, &f));
    (wall, cpu1)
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

fn load(name: &str) -> Structure {
    let path = Path::new(SHARED).join(name);
    ferromol_io::read_structure(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The ~13 k-atom SASA case: the first protein chains of 6ZU5 up to 13,000 atoms.
fn sasa_case(big: &Structure) -> Structure {
    let mut keep = vec![false; big.atom_count()];
    let mut n = 0;
    for c in 0..big.chain_count() {
        let res = big.chains.residues[c].clone();
        let atoms = big.residues.atoms[res.start as usize].start as usize
            ..big.residues.atoms[res.end as usize - 1].end as usize;
        let protein = (res.start..res.end)
            .any(|r| ferromol_data::residue::is_amino_acid(&big.residues.name[r as usize]));
        if !protein || n + atoms.len() > 13_000 {
            continue;
        }
        n += atoms.len();
        atoms.for_each(|a| keep[a] = true);
    }
    big.subset(&keep)
}

struct Peers(HashMap<String, Vec<(String, f64)>>);

impl Peers {
    fn load() -> Peers {
        let mut m: HashMap<String, Vec<(String, f64)>> = HashMap::new();
        if let Ok(path) = std::env::var("SURFACE_PEERS") {
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
            for line in text.lines() {
                let f: Vec<&str> = line.split('\t').collect();
                if let [case, tool, ms] = f[..] {
                    if let Ok(ms) = ms.trim().parse() {
                        m.entry(case.to_string())
                            .or_default()
                            .push((tool.to_string(), ms));
                    }
                }
            }
        }
        Peers(m)
    }

    fn row(&self, case: &str, what: &str, (wall, cpu1): (f64, f64)) {
        let peers = self.0.get(case).cloned().unwrap_or_default();
        let theirs = peers
            .iter()
            .map(|(tool, ms)| {
                format!(
                    "{tool} {ms:.1} ms: {:.1}x cpu, {:.1}x wall",
                    ms / cpu1,
                    ms / wall
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        println!("{case:<22} {what:<34} {wall:>8.1} ms {cpu1:>8.1} ms  {theirs}");
    }
}

/// Whether case group `name` runs: `SURFACE_CASES` is a comma list of `gaussian`, `ses`, `mc`,
/// `sasa`, `big` (all when unset), for profiling one kernel; `fused` (only when named) times
/// the fused Gaussian surface alone.
fn wanted(name: &str) -> bool {
    std::env::var("SURFACE_CASES").map_or(true, |v| v.split(',').any(|c| c == name))
}

fn main() {
    let adk = pdbmini::load("adk_open.pdb");
    let g05 = GaussianParams {
        resolution: 0.5,
        ..Default::default()
    };
    if let Ok(dir) = std::env::var("SURFACE_EXPORT") {
        let dir = Path::new(&dir);
        std::fs::create_dir_all(dir).expect("export folder");
        let (v, _) = structure_density(&adk, &g05);
        let bytes: Vec<u8> = v.data.iter().flat_map(|x| x.to_le_bytes()).collect();
        std::fs::write(dir.join("adk_density.f32"), bytes).expect("write density");
        let [nx, ny, nz] = v.dims;
        std::fs::write(
            dir.join("adk_density.txt"),
            format!("{nx} {ny} {nz} {}\n", g05.iso_level()),
        )
        .expect("write dims");
        let s = sasa_case(&load("mmcif_6zu5.cif"));
        std::fs::write(dir.join("sasa13k.pdb"), ferromol_io::pdb::write(&s)).expect("write");
        println!("exported to {}", dir.display());
        return;
    }
    if std::env::var_os("SURFACE_SCALAR").is_some() {
        // The baseline SSE2 build of the kernels, for before/after comparisons in one binary.
        ferromol_compute::simd::set_wide_vectors(false);
    }
    let peers = Peers::load();
    let runs: usize = std::env::var("SURFACE_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5);
    println!(
        "rayon threads: {}; AVX2 kernels: {}; columns: all-thread wall, one-thread CPU; \
         ratios peer CPU / ours",
        rayon::current_num_threads(),
        ferromol_compute::simd::wide_vectors()
    );

    if wanted("gaussian") {
        gaussian_rows(&peers, &adk, &g05, runs);
    }
    if std::env::var("SURFACE_CASES").is_ok_and(|v| v.split(',').any(|c| c == "fused")) {
        // Only the fused Gaussian surface, for profiling it alone.
        let fused = both(runs, || gaussian_surface(&adk, &g05));
        peers.row(
            "gaussian adk 0.5 all",
            "surface (fused density + MC)",
            fused,
        );
    }
    if wanted("ses") {
        ses_rows(&peers, &adk, runs);
    }
    if wanted("mc") {
        let g = gyroid(128, 4.0);
        let tri = marching_cubes(&g, 0.0, None).triangles.len();
        let gm = both(runs, || marching_cubes(&g, 0.0, None));
        peers.row(
            "mc gyroid 128",
            &format!("MC {}k triangles", tri / 1000),
            gm,
        );
    }
    if !wanted("sasa") && !wanted("big") {
        return;
    }
    let big = load("mmcif_6zu5.cif");
    if wanted("sasa") {
        let s13 = sasa_case(&big);
        let sr = both(runs, || sasa(&s13, 1.4, 100));
        peers.row(
            "sasa 13k",
            &format!("Shrake-Rupley 100, {} atoms", s13.atom_count()),
            sr,
        );
    }
    if wanted("big") {
        big_rows(&peers, &big, runs.min(3));
    }
}

fn gaussian_rows(peers: &Peers, adk: &Structure, g05: &GaussianParams, runs: usize) {
    let (v, ids) = structure_density(adk, g05);
    let dens = both(runs, || structure_density(adk, g05));
    let mc = both(runs, || marching_cubes(&v, g05.iso_level(), Some(&ids)));
    let [nx, ny, nz] = v.dims;
    peers.row("gaussian adk 0.5", &format!("density {nx}x{ny}x{nz}"), dens);
    peers.row("gaussian adk 0.5 mc", "marching cubes", mc);
    // The surface as callers get it: density planes fed to marching cubes as they are made.
    let fused = both(runs, || gaussian_surface(adk, g05));
    peers.row(
        "gaussian adk 0.5 all",
        "surface (fused density + MC)",
        fused,
    );
    let grid = both(runs, || {
        let (v, ids) = structure_density(adk, g05);
        marching_cubes(&v, g05.iso_level(), Some(&ids))
    });
    peers.row("gaussian adk 0.5 all", "density grid, then MC", grid);
    peers.row("mc adk density", "MC only (vs scikit-image)", mc);
}

fn ses_rows(peers: &Peers, adk: &Structure, runs: usize) {
    let ms = MolecularSurfaceParams::default();
    let radii: Vec<f32> = adk.atoms.element.iter().map(|e| e.vdw_radius()).collect();
    let (sv, sids) = ses_field(&adk.atoms.position, &radii, &ms);
    let field = both(runs, || ses_field(&adk.atoms.position, &radii, &ms));
    let smc = both(runs, || marching_cubes(&sv, ms.probe_radius, Some(&sids)));
    peers.row("ses adk 0.5", "SES field", field);
    peers.row("ses adk 0.5 mc", "marching cubes", smc);
    let total = both(runs, || {
        let (v, ids) = ses_field(&adk.atoms.position, &radii, &ms);
        marching_cubes(&v, ms.probe_radius, Some(&ids))
    });
    peers.row("ses adk 0.5 all", "SES field + marching cubes", total);
}

fn big_rows(peers: &Peers, big: &Structure, few: usize) {
    let g1 = GaussianParams {
        resolution: 1.0,
        ..Default::default()
    };
    let (bv, bids) = structure_density(big, &g1);
    let bd = both(few, || structure_density(big, &g1));
    let bm = both(few, || marching_cubes(&bv, g1.iso_level(), Some(&bids)));
    let [nx, ny, nz] = bv.dims;
    peers.row("gaussian 6zu5 1", &format!("density {nx}x{ny}x{nz}"), bd);
    peers.row("gaussian 6zu5 1 mc", "marching cubes", bm);
    peers.row(
        "gaussian 6zu5 1 all",
        "density + MC (sum)",
        (bd.0 + bm.0, bd.1 + bm.1),
    );
    let fused = both(few, || gaussian_surface(big, &g1));
    peers.row("gaussian 6zu5 1 all", "surface (fused density + MC)", fused);
}
