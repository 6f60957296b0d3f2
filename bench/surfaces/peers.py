"""scikit-image marching cubes and freesasa timings for bench/surfaces/run.sh.

Usage: python peers.py EXPORT_DIR RUNS
Reads the adk Gaussian density and the ~13 k-atom structure that the ferromol bench exported,
prints `case<TAB>tool<TAB>cpu ms` lines (median CPU time over RUNS; both tools run on one
thread: scikit-image always, freesasa with n-threads 1), and a few facts on stderr.
"""
import statistics
import sys
import time

import numpy as np
import freesasa
import skimage
from skimage.measure import marching_cubes


def cpu_ms(runs, f):
    times = []
    out = None
    for _ in range(runs):
        t = time.process_time()
        out = f()
        times.append((time.process_time() - t) * 1e3)
    return statistics.median(times), out


def main():
    folder, runs = sys.argv[1], int(sys.argv[2])
    nx, ny, nz, iso = open(f"{folder}/adk_density.txt").read().split()
    nx, ny, nz, iso = int(nx), int(ny), int(nz), float(iso)
    # ferromol writes x fastest: as a C array that is shape (nz, ny, nx).
    vol = np.fromfile(f"{folder}/adk_density.f32", dtype="<f4").reshape(nz, ny, nx)
    ms, (verts, faces, _, _) = cpu_ms(runs, lambda: marching_cubes(vol, level=iso))
    print(f"mc adk density\tscikit-image {skimage.__version__}\t{ms:.2f}")
    print(f"scikit-image: {len(faces)} triangles on {nx}x{ny}x{nz}", file=sys.stderr)

    s = freesasa.Structure(f"{folder}/sasa13k.pdb")
    sr = freesasa.Parameters({"algorithm": freesasa.ShrakeRupley, "n-points": 100, "n-threads": 1})
    ms, r = cpu_ms(runs, lambda: freesasa.calc(s, sr))
    print(f"sasa 13k\tfreesasa SR100 1 thread\t{ms:.2f}")
    lr = freesasa.Parameters({"n-threads": 1})
    ms_lr, r_lr = cpu_ms(runs, lambda: freesasa.calc(s, lr))
    print(f"sasa 13k\tfreesasa default (Lee-Richards 20) 1 thread\t{ms_lr:.2f}")
    print(f"freesasa: {s.nAtoms()} atoms, SR total {r.totalArea():.0f} Å², LR total {r_lr.totalArea():.0f} Å²",
          file=sys.stderr)


main()
