"""Shared loader for the ray-tracing comparison: reads a sphere set written by
`sphere-set` (`.sph` + `.json` camera) so every renderer draws the identical spheres."""
import json
import math
import os
import sys

import numpy as np


def load(path):
    """Returns (positions Nx3 float64, radii N, colour index N int, camera dict)."""
    with open(path, "rb") as f:
        if f.read(8) != b"FMSPHERE":
            sys.exit(f"{path}: not a sphere set")
        n = int(np.frombuffer(f.read(8), dtype="<u8")[0])
        rec = np.frombuffer(f.read(n * 20), dtype="<f4").reshape(n, 5)
    with open(os.path.splitext(path)[0] + ".json") as f:
        cam = json.load(f)
    return rec[:, :3].astype(np.float64), rec[:, 3].astype(np.float64), rec[:, 4].astype(np.int64), cam


def basis(cam):
    """Camera forward, right, up unit vectors (right-handed, like ferromol and OVITO)."""
    eye, tgt, up = (np.array(cam[k], dtype=float) for k in ("eye", "target", "up"))
    f = tgt - eye
    dist = float(np.linalg.norm(f))
    f /= dist
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    return f, r, u, dist


def cpu_seconds():
    """User + system CPU seconds of this process, all threads (steadier than wall time on
    a shared machine)."""
    import resource

    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def report(renderer, case, n, seconds, **extra):
    """Prints the one JSON result line run.sh collects."""
    d = {"renderer": renderer, "case": case, "n": n, "seconds": round(seconds, 3)}
    d.update(extra)
    print(json.dumps(d), flush=True)


def horizontal_fov_deg(cam):
    """Horizontal field of view for renderers that take that (POV-Ray)."""
    v = math.radians(cam["fov_y_deg"])
    return math.degrees(2 * math.atan(math.tan(v / 2) * cam["width"] / cam["height"]))
