"""OVITO side of the ray-tracing comparison: renders a sphere set with OVITO's Tachyon or
OSPRay renderer at the shared camera and prints one JSON line (seconds of
`Viewport.render_image`, which includes the renderer's own scene/BVH build).

usage: ovito_render.py SET.sph OUT.png CASE   (tachyon-plain, tachyon-ao1, tachyon-aoN, tachyon, ospray)
(`tachyon-ao1` is 1 spp with 12 AO samples; `tachyon-aoN`, N > 1, 1 spp with N AO samples.)
"""
import math
import sys
import time

import numpy as np
from ovito.data import DataCollection
from ovito.pipeline import Pipeline, StaticSource
from ovito.vis import OSPRayRenderer, TachyonRenderer, Viewport

import common

path, out, case = sys.argv[1:4]
pos, rad, ci, cam = common.load(path)
n = len(rad)
pal = np.array(cam["palette"], dtype=float)
data = DataCollection()
parts = data.create_particles(count=n)
parts.create_property("Position", data=pos)
parts.create_property("Radius", data=rad)
parts.create_property("Color", data=pal[ci])
pipeline = Pipeline(source=StaticSource(data=data))
pipeline.compute()
pipeline.add_to_scene()
f, r, u, dist = common.basis(cam)
vp = Viewport(
    type=Viewport.Type.Perspective,
    camera_pos=tuple(cam["eye"]),
    camera_dir=tuple(f),
    camera_up=tuple(u),
    fov=math.radians(cam["fov_y_deg"]),
)
if case == "tachyon-plain":
    # No AA, no AO, no shadows: one primary ray per pixel, like ferromol's `plain`.
    renderer = TachyonRenderer(antialiasing=False, ambient_occlusion=False, shadows=False)
elif case == "tachyon-ao1":
    # AO 12 + shadows at one sample per pixel, like ferromol's `ao12`.
    renderer = TachyonRenderer(antialiasing=False, ambient_occlusion=True, ambient_occlusion_samples=12)
elif case.startswith("tachyon-ao") and case[len("tachyon-ao"):].isdigit() and case != "tachyon-ao1":
    # 1 spp with N AO samples + shadows (`tachyon-ao256`: the noise reference).
    renderer = TachyonRenderer(antialiasing=False, ambient_occlusion=True, ambient_occlusion_samples=int(case[len("tachyon-ao"):]))
elif case == "tachyon":
    renderer = TachyonRenderer()  # defaults: AA 12, AO 12 (brightness 0.8), shadows
elif case == "ospray":
    renderer = OSPRayRenderer()  # defaults (scivis-like: ambient + sky light, AO-ish)
else:
    sys.exit(f"unknown case {case}")
t, c = time.perf_counter(), common.cpu_seconds()
vp.render_image(size=(cam["width"], cam["height"]), filename=out, background=(1, 1, 1), renderer=renderer)
common.report("ovito", case, n, time.perf_counter() - t, cpu_seconds=round(common.cpu_seconds() - c, 2))
