#!/usr/bin/env python3
"""Times the established readers (gemmi, MDAnalysis, mdtraj) on the cases ferromol-bench times.

Prints a table and one JSON line per measurement, in the shape ferromol-bench prints
(tool, version, case, source, threads, repeat, file, atoms, frames, reps, runs, seconds,
throughput, unit), so bench/io/compare.py can compute ratios. Every measurement is the best
of --runs runs after one warm-up run; rows with repeat=true repeat the operation so that one
run lasts at least --min-time seconds. Peers read from the file (their usual entry points),
so they compare with ferromol's `file` rows. Only iteration is timed for trajectories: the
Universe / topology is built once, outside the timing.
"""

import argparse
import json
import os
import sys
import time
import warnings

PDB = "structures/rho.pdb"
MMCIF = "structures/mmcif_6zu5.cif"
GRO = "md/gromacs/adk_oplsaa.gro"
XTC = "md/gromacs/adk_oplsaa.xtc"
PSF = "md/charmm_namd/adk.psf"
DCD = "md/charmm_namd/adk_dims.dcd"
TPR = "md/gromacs/cobrotoxin.tpr"
TRR = "md/gromacs/cobrotoxin.trr"


def measure(fn, runs, repeat, min_time):
    """Best wall and thread-CPU seconds per call of fn over `runs` runs, after a warm-up.

    fn returns (atoms, frames). The peers' readers run on the calling thread, so its CPU time
    is their work without the time other processes held the core.
    """
    t0 = time.perf_counter()
    work = fn()
    warm = max(time.perf_counter() - t0, 1e-9)
    reps = max(1, int(-(-min_time // warm))) if repeat else 1
    best = best_cpu = float("inf")
    for _ in range(runs):
        c = time.thread_time()
        t = time.perf_counter()
        for _ in range(reps):
            w = fn()
        best = min(best, (time.perf_counter() - t) / reps)
        best_cpu = min(best_cpu, (time.thread_time() - c) / reps)
        if w != work:
            raise RuntimeError(f"work differs between runs: {w} vs {work}")
    return work, reps, best, best_cpu


def cases(data):
    """Yields (tool, version, case, file, api, repeatable, fn) for every peer measurement."""
    p = lambda rel: os.path.join(data, rel)  # noqa: E731

    import gemmi

    def gemmi_read(rel):
        def fn():
            st = gemmi.read_structure(p(rel))
            return st[0].count_atom_sites(), 1

        return fn

    yield "gemmi", gemmi.__version__, "pdb", PDB, "gemmi.read_structure", True, gemmi_read(PDB)
    yield "gemmi", gemmi.__version__, "mmcif", MMCIF, "gemmi.read_structure", True, gemmi_read(MMCIF)

    import MDAnalysis as mda

    mver = mda.__version__

    def mda_parse(rel):
        def fn():
            u = mda.Universe(p(rel))
            return len(u.atoms), 1

        return fn

    def mda_iter(top, traj):
        u = mda.Universe(p(top), p(traj))

        def fn():
            n = 0
            for ts in u.trajectory:
                n += 1
                pos = ts.positions  # noqa: F841 (the coordinates are what is read)
            return u.atoms.n_atoms, n

        return fn

    yield "MDAnalysis", mver, "pdb", PDB, "Universe(pdb)", True, mda_parse(PDB)
    yield "MDAnalysis", mver, "gro", GRO, "Universe(gro)", True, mda_parse(GRO)
    for case, top, traj in (("xtc", GRO, XTC), ("dcd", PSF, DCD), ("trr", TPR, TRR)):
        fn = mda_iter(top, traj)
        yield "MDAnalysis", mver, case, traj, "iterate Universe(top, traj).trajectory", True, fn

    import mdtraj as md

    tver = md.version.version if hasattr(md, "version") else md.__version__

    def md_load(top, traj):
        topology = md.load_topology(p(top))

        def fn():
            t = md.load(p(traj), top=topology)
            return t.n_atoms, t.n_frames

        return fn

    yield "mdtraj", tver, "xtc", XTC, "md.load(xtc, top=Topology)", True, md_load(GRO, XTC)
    yield "mdtraj", tver, "dcd", DCD, "md.load(dcd, top=Topology)", True, md_load(PSF, DCD)


def human(x):
    for f, s in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if x >= f:
            return f"{x / f:.1f} {s}"
    return f"{x:.1f} "


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../shared/data")
    ap.add_argument("--data", default=default, help="the shared data folder")
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--min-time", type=float, default=0.5)
    ap.add_argument("--case", action="append", help="only these cases (pdb, mmcif, xtc, ...)")
    a = ap.parse_args()
    # The readers' C code chats on stdout (mdtraj's dcdplugin prints per file opened): keep fd 1
    # for our own lines and point the C-level stdout at /dev/null.
    sys.stdout.flush()
    out = os.fdopen(os.dup(1), "w", buffering=1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    sys.stdout = out

    print(f"peers.py: best of {a.runs} runs after warm-up; repeat rows last >= {a.min_time} s per run")
    print(f"{'tool':<11} {'version':<13} {'case':<6} {'repeat':>6} {'atoms':>8} {'frames':>6} "
          f"{'reps':>6} {'ms/op':>11} {'throughput':>16} {'cpu ms/op':>11}  api")
    lines = []
    for tool, ver, case, rel, api, repeatable, fn in cases(a.data):
        # Imports reset filters; MDAnalysis warns it cannot cache offsets next to read-only data.
        warnings.simplefilter("ignore")
        if a.case and case not in a.case:
            continue
        for repeat in ((False, True) if repeatable else (False,)):
            (atoms, frames), reps, secs, cpu = measure(fn, a.runs, repeat, a.min_time)
            unit = "atoms/s" if case in ("pdb", "mmcif", "gro") else "atom-frames/s"
            tp = atoms * frames / secs
            print(f"{tool:<11} {ver:<13} {case:<6} {'yes' if repeat else 'no':>6} {atoms:>8} "
                  f"{frames:>6} {reps:>6} {secs * 1e3:>11.3f} {human(tp):>14}"
                  f"{'/s' if unit == 'atoms/s' else 'af/s'} {cpu * 1e3:>11.3f}  {api}", flush=True)
            lines.append(dict(tool=tool, version=ver, case=case, source="file", threads=1,
                              repeat=repeat, file=rel, atoms=atoms, frames=frames, reps=reps,
                              runs=a.runs, seconds=secs, throughput=tp, cpu_seconds=cpu,
                              cpu_throughput=atoms * frames / cpu, unit=unit, api=api))
    for l in lines:
        print(json.dumps(l))
    return 0


if __name__ == "__main__":
    sys.exit(main())
