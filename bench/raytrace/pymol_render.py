"""PyMOL side of the ray-tracing comparison: the sphere set as PyMOL spheres at the shared
camera, timed `cmd.ray(1920, 1080)`; prints one JSON line.

usage: pymol_render.py SET.sph OUT.png CASE   (plain: PyMOL defaults without shadows;
ao: ambient_occlusion_mode 1 + shadows)
"""
import sys
import time

import pymol
from pymol import cmd
from chempy import Atom, models

import common

path, out, case = sys.argv[1:4]
pos, rad, ci, cam = common.load(path)
n = len(rad)
pymol.finish_launching(["pymol", "-qc"])
model = models.Indexed()
elems = ["C", "N", "O", "S"]
for k in range(n):
    a = Atom()
    a.coord = [float(pos[k, 0]), float(pos[k, 1]), float(pos[k, 2])]
    a.symbol = elems[ci[k]]
    a.name = elems[ci[k]]
    a.resn = "SPH"
    a.resi = str(k % 9999 + 1)
    a.vdw = 0.5
    model.add_atom(a)
cmd.load_model(model, "set")
cmd.hide("everything")
cmd.show("spheres")
cmd.set("sphere_scale", 1.0)
for i, (e, c) in enumerate(zip(elems, cam["palette"])):
    cmd.set_color(f"pal{i}", list(c))
    cmd.color(f"pal{i}", f"elem {e}")
cmd.bg_color("white")
cmd.set("field_of_view", cam["fov_y_deg"])
f, r, u, dist = common.basis(cam)
# set_view: column-major world->camera rotation (rows r, u, -f), camera offset, origin, slabs.
rot = [r, u, -f]
view = [rot[row][col] for col in range(3) for row in range(3)]
view += [0.0, 0.0, -dist] + list(map(float, cam["target"]))
view += [max(dist - 2 * cam["edge"], 0.1), dist + 2 * cam["edge"], 0.0]
cmd.set_view(view)
cmd.set("depth_cue", 0)
if case == "plain":
    cmd.set("ray_shadows", 0)
    cmd.set("antialias", 0)
elif case == "ao":
    cmd.set("ambient_occlusion_mode", 1)
    cmd.set("ray_shadows", 1)
    cmd.set("antialias", 0)
else:
    sys.exit(f"unknown case {case}")
cmd.set("ray_opaque_background", 1)
t = time.perf_counter()
cmd.ray(cam["width"], cam["height"])
dt = time.perf_counter() - t
cmd.png(out)
common.report("pymol", case, n, dt, threads=int(cmd.get("max_threads")))
