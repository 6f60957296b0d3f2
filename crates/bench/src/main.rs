//! Reader benchmarks: times ferromol-io's readers on the development data set and prints a
//! table plus one JSON line per measurement (the shape `bench/io/peers.py` prints for gemmi,
//! MDAnalysis and mdtraj, so `bench/io/compare.py` can put them side by side).
//!
//! Every measurement is the best of `--runs` timed runs after one warm-up run; a run repeats
//! the operation `reps` times and reports the time per operation. Rows marked `repeat` choose
//! `reps` so that one run lasts at least `--min-time` seconds, because the sample
//! trajectories decode in milliseconds and the machine is shared (timer and scheduler noise).
//! Single-threaded repeat rows also report the calling thread's CPU time, which leaves out the time
//! other processes held the core (wall time of long runs on a busy machine includes it).

mod cases;

use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Where the bytes come from in a measurement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Parsing an in-memory byte buffer (the file was read once, before timing).
    Mem,
    /// `std::fs::read` + decompression check + parsing, all timed.
    File,
    /// The streaming reader on an open `std::fs::File` (seek + read per frame).
    Stream,
}

impl Source {
    fn name(self) -> &'static str {
        match self {
            Source::Mem => "mem",
            Source::File => "file",
            Source::Stream => "stream",
        }
    }
}

/// What one timed operation produced: how much work it did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Work {
    /// Atoms per frame (or per structure).
    pub atoms: usize,
    /// Frames decoded (1 for a structure).
    pub frames: usize,
}

/// The timed operation of a case: gets the file's path and its bytes (read before timing).
pub type RunFn = Box<dyn Fn(&std::path::Path, &[u8]) -> Work>;

/// One benchmark case: a reader on a file with one source and thread count.
pub struct Case {
    /// Format family shared with the peer script (`pdb`, `mmcif`, `xtc`, ...).
    pub case: &'static str,
    /// Path relative to the data folder.
    pub file: &'static str,
    /// Where the bytes come from.
    pub source: Source,
    /// Threads the reader uses (1, or the rayon pool size).
    pub threads: usize,
    /// Whether one run repeats the operation to last at least `--min-time`.
    pub repeat: bool,
    /// The timed operation.
    pub run: RunFn,
}

struct Opts {
    data: PathBuf,
    runs: usize,
    min_time: f64,
    filter: Vec<String>,
    expect_threads: Option<usize>,
}

fn parse_args() -> Result<Opts, String> {
    let default_data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"));
    let mut o = Opts {
        data: default_data,
        runs: 7,
        min_time: 0.5,
        filter: Vec::new(),
        expect_threads: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--data" => o.data = PathBuf::from(val("--data")?),
            "--runs" => o.runs = val("--runs")?.parse().map_err(|e| format!("--runs: {e}"))?,
            "--min-time" => {
                o.min_time = val("--min-time")?
                    .parse()
                    .map_err(|e| format!("--min-time: {e}"))?
            }
            "--case" => o.filter.push(val("--case")?),
            "--threads" => {
                o.expect_threads = Some(
                    val("--threads")?
                        .parse()
                        .map_err(|e| format!("--threads: {e}"))?,
                )
            }
            "-h" | "--help" => {
                println!(
                    "ferromol-bench [--data DIR] [--runs N] [--min-time SECONDS] [--case NAME]... [--threads N]\n\
                     Times ferromol-io readers; prints a table and JSON lines (lines starting with '{{')."
                );
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    o.runs = o.runs.max(1);
    Ok(o)
}

/// CPU time the calling thread has run, from `/proc/thread-self/schedstat` (Linux), in seconds.
/// Unlike wall time it leaves out the time other processes hold the core, which on a shared
/// machine dominates runs that last longer than a scheduler time slice.
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

/// The result of measuring one case.
struct Measured {
    work: Work,
    reps: usize,
    /// Best wall time per operation.
    seconds: f64,
    /// Best CPU time of the calling thread per operation; only for single-threaded repeat rows.
    cpu_seconds: Option<f64>,
}

/// Best time per operation over `runs` runs of `reps` operations each, after a warm-up.
fn measure(case: &Case, path: &std::path::Path, bytes: &[u8], o: &Opts) -> Measured {
    let t0 = Instant::now();
    let work = (case.run)(path, bytes);
    let warm = t0.elapsed().max(Duration::from_nanos(1));
    let reps = if case.repeat {
        ((o.min_time / warm.as_secs_f64()).ceil() as usize).max(1)
    } else {
        1
    };
    let mut best = f64::INFINITY;
    let mut best_cpu: Option<f64> = None;
    for _ in 0..o.runs {
        let c = thread_cpu_seconds();
        let t = Instant::now();
        for _ in 0..reps {
            let w = (case.run)(path, std::hint::black_box(bytes));
            assert_eq!(w, work, "{}: work differs between runs", case.file);
        }
        best = best.min(t.elapsed().as_secs_f64() / reps as f64);
        // schedstat advances at scheduler ticks (a few ms), so only long runs get a CPU time.
        if let (Some(c0), Some(c1), 1, true) = (c, thread_cpu_seconds(), case.threads, case.repeat)
        {
            let per = (c1 - c0) / reps as f64;
            best_cpu = Some(best_cpu.map_or(per, |b| b.min(per)));
        }
    }
    Measured {
        work,
        reps,
        seconds: best,
        cpu_seconds: best_cpu,
    }
}

fn human(x: f64) -> String {
    if x >= 1e9 {
        format!("{:.2} G", x / 1e9)
    } else if x >= 1e6 {
        format!("{:.1} M", x / 1e6)
    } else if x >= 1e3 {
        format!("{:.1} k", x / 1e3)
    } else {
        format!("{x:.1} ")
    }
}

fn main() {
    let o = match parse_args() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("ferromol-bench: {e}");
            std::process::exit(2);
        }
    };
    let pool = rayon::current_num_threads();
    if let Some(t) = o.expect_threads {
        if t != pool {
            eprintln!("ferromol-bench: rayon pool has {pool} threads, expected {t}");
        }
    }
    let cases: Vec<Case> = cases::all(pool)
        .into_iter()
        .filter(|c| o.filter.is_empty() || o.filter.iter().any(|f| f == c.case))
        .collect();
    let version = env!("CARGO_PKG_VERSION");
    println!(
        "ferromol-bench {version}: best of {} runs after warm-up; repeat rows last >= {} s per run; rayon pool {pool} threads",
        o.runs, o.min_time
    );
    println!(
        "{:<6} {:<6} {:>3} {:>6} {:>8} {:>6} {:>7} {:>11} {:>16} {:>11}  file",
        "case",
        "source",
        "thr",
        "repeat",
        "atoms",
        "frames",
        "reps",
        "ms/op",
        "throughput",
        "cpu ms/op"
    );
    let mut json = Vec::new();
    let mut cached: Option<(PathBuf, Vec<u8>)> = None;
    for c in &cases {
        let path = o.data.join(c.file);
        if cached.as_ref().map(|(p, _)| p != &path).unwrap_or(true) {
            let bytes = match std::fs::read(&path) {
                Ok(b) => b,
                Err(e) => {
                    eprintln!(
                        "ferromol-bench: cannot read {} ({e}); pass --data DIR",
                        path.display()
                    );
                    std::process::exit(1);
                }
            };
            cached = Some((path.clone(), bytes));
        }
        let bytes = &cached.as_ref().expect("just filled").1;
        let m = measure(c, &path, bytes, &o);
        let (work, reps, secs) = (m.work, m.reps, m.seconds);
        let items = (work.atoms * work.frames) as f64;
        let unit = if work.frames == 1 && matches!(c.case, "pdb" | "mmcif" | "gro") {
            "atoms/s"
        } else {
            "atom-frames/s"
        };
        let tp = items / secs;
        println!(
            "{:<6} {:<6} {:>3} {:>6} {:>8} {:>6} {:>7} {:>11.3} {:>14}{} {:>11}  {}",
            c.case,
            c.source.name(),
            c.threads,
            if c.repeat { "yes" } else { "no" },
            work.atoms,
            work.frames,
            reps,
            secs * 1e3,
            human(tp),
            if unit == "atoms/s" { "/s" } else { "af/s" },
            m.cpu_seconds
                .map_or("–".to_string(), |c| format!("{:.3}", c * 1e3)),
            c.file
        );
        json.push(serde_json::json!({
            "tool": "ferromol",
            "version": version,
            "case": c.case,
            "source": c.source.name(),
            "threads": c.threads,
            "repeat": c.repeat,
            "file": c.file,
            "atoms": work.atoms,
            "frames": work.frames,
            "reps": reps,
            "runs": o.runs,
            "seconds": secs,
            "throughput": tp,
            "cpu_seconds": m.cpu_seconds,
            "cpu_throughput": m.cpu_seconds.map(|c| items / c),
            "unit": unit,
        }));
    }
    for j in json {
        println!("{j}");
    }
}
