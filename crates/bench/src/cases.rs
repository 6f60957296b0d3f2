//! The benchmark cases: which reader runs on which file, from which source, on how many threads.

use crate::{Case, Source, Work};
use ferromol_data::Frame;
use ferromol_io::{cif, compress, dcd, gro, pdb, trr, xtc};
use std::path::Path;

const PDB: &str = "structures/rho.pdb";
const MMCIF: &str = "structures/mmcif_6zu5.cif";
const GRO: &str = "md/gromacs/adk_oplsaa.gro";
const XTC: &str = "md/gromacs/adk_oplsaa.xtc";
const DCD: &str = "md/charmm_namd/adk_dims.dcd";
const TRR: &str = "md/gromacs/cobrotoxin.trr";

/// Reads a file as the `File` source does: the OS read plus transparent decompression.
fn load(path: &Path) -> Vec<u8> {
    let raw = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    compress::decompress(raw, path).unwrap_or_else(|e| panic!("{e}"))
}

/// The bytes a case parses: the preloaded buffer for `Mem`, a fresh read otherwise.
fn with_bytes<T>(src: Source, path: &Path, bytes: &[u8], f: impl FnOnce(&[u8]) -> T) -> T {
    match src {
        Source::Mem => f(bytes),
        Source::File | Source::Stream => f(&load(path)),
    }
}

fn frames_work(frames: &[Frame]) -> Work {
    let atoms = frames.first().map_or(0, |f| f.positions.len());
    assert!(
        frames.iter().all(|f| f.positions.len() == atoms),
        "frames differ in atom count"
    );
    Work {
        atoms,
        frames: frames.len(),
    }
}

fn structure_case(case: &'static str, file: &'static str, src: Source, repeat: bool) -> Case {
    Case {
        case,
        file,
        source: src,
        threads: 1,
        repeat,
        run: Box::new(move |path, bytes| {
            with_bytes(src, path, bytes, |b| {
                let s = match case {
                    "pdb" => pdb::read(b, path),
                    _ => cif::read_mmcif(b, path),
                }
                .unwrap_or_else(|e| panic!("{e}"));
                Work {
                    atoms: s.atom_count(),
                    frames: 1,
                }
            })
        }),
    }
}

/// XTC decoded frame by frame on the calling thread.
fn xtc_sequential(b: &[u8], path: &Path) -> Work {
    let (_, spans) = xtc::index(b, path).unwrap_or_else(|e| panic!("{e}"));
    let mut w = Work {
        atoms: 0,
        frames: 0,
    };
    for s in &spans {
        let range = s.offset as usize..(s.offset + s.len) as usize;
        let f = xtc::decode_frame(&b[range], s.offset, path).unwrap_or_else(|e| panic!("{e}"));
        w.atoms = f.positions.len();
        w.frames += 1;
    }
    w
}

fn xtc_case(src: Source, threads: usize, repeat: bool) -> Case {
    Case {
        case: "xtc",
        file: XTC,
        source: src,
        threads,
        repeat,
        run: Box::new(move |path, bytes| {
            if src == Source::Stream {
                let f = std::fs::File::open(path).unwrap_or_else(|e| panic!("{e}"));
                let mut r = xtc::XtcReader::new(f, path).unwrap_or_else(|e| panic!("{e}"));
                let n = r.spans().len();
                let frames: Vec<Frame> = if threads == 1 {
                    (0..n)
                        .map(|i| r.read_frame(i).unwrap_or_else(|e| panic!("{e}")))
                        .collect()
                } else {
                    let all: Vec<usize> = (0..n).collect();
                    r.read_frames_parallel(&all)
                        .unwrap_or_else(|e| panic!("{e}"))
                };
                return frames_work(&frames);
            }
            with_bytes(src, path, bytes, |b| {
                if threads == 1 {
                    xtc_sequential(b, path)
                } else {
                    frames_work(&xtc::read(b, path).unwrap_or_else(|e| panic!("{e}")))
                }
            })
        }),
    }
}

fn dcd_case(src: Source, repeat: bool) -> Case {
    Case {
        case: "dcd",
        file: DCD,
        source: src,
        threads: 1,
        repeat,
        run: Box::new(move |path, bytes| {
            if src == Source::Stream {
                let f = std::fs::File::open(path).unwrap_or_else(|e| panic!("{e}"));
                let mut r = dcd::DcdReader::new(f, path).unwrap_or_else(|e| panic!("{e}"));
                let mut frames = Vec::new();
                // The reader knows its frame count only through the trait.
                let n = ferromol_data::TrajectorySource::frame_count(&r);
                for i in 0..n {
                    frames.push(r.read_frame(i).unwrap_or_else(|e| panic!("{e}")));
                }
                return frames_work(&frames);
            }
            with_bytes(src, path, bytes, |b| {
                let (_, frames) = dcd::read(b, path).unwrap_or_else(|e| panic!("{e}"));
                frames_work(&frames)
            })
        }),
    }
}

fn trr_case(src: Source, repeat: bool) -> Case {
    Case {
        case: "trr",
        file: TRR,
        source: src,
        threads: 1,
        repeat,
        run: Box::new(move |path, bytes| {
            with_bytes(src, path, bytes, |b| {
                frames_work(&trr::read(b, path).unwrap_or_else(|e| panic!("{e}")))
            })
        }),
    }
}

fn gro_case(src: Source, repeat: bool) -> Case {
    Case {
        case: "gro",
        file: GRO,
        source: src,
        threads: 1,
        repeat,
        run: Box::new(move |path, bytes| {
            with_bytes(src, path, bytes, |b| {
                let g = gro::read(b, path).unwrap_or_else(|e| panic!("{e}"));
                Work {
                    atoms: g.structure.atom_count(),
                    frames: g.trajectory.frames.len(),
                }
            })
        }),
    }
}

/// Every case, in the order they are printed; `pool` is the rayon pool size.
pub fn all(pool: usize) -> Vec<Case> {
    let mut v = Vec::new();
    let sources = [Source::Mem, Source::File];
    for (case, file) in [("pdb", PDB), ("mmcif", MMCIF)] {
        for repeat in [false, true] {
            for src in sources {
                v.push(structure_case(case, file, src, repeat));
            }
        }
    }
    for repeat in [false, true] {
        for src in sources {
            v.push(gro_case(src, repeat));
        }
    }
    let threads = [1, pool];
    let threads = &threads[..if pool > 1 { 2 } else { 1 }];
    for repeat in [false, true] {
        for src in [Source::Mem, Source::File, Source::Stream] {
            for &t in threads {
                v.push(xtc_case(src, t, repeat));
            }
        }
    }
    for repeat in [false, true] {
        for src in [Source::Mem, Source::File, Source::Stream] {
            v.push(dcd_case(src, repeat));
        }
    }
    for repeat in [false, true] {
        for src in sources {
            v.push(trr_case(src, repeat));
        }
    }
    v
}
