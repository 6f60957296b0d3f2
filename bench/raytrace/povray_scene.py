"""POV-Ray side of the ray-tracing comparison: writes the sphere set as a `.pov` scene at the
shared camera (one shadowless white light + ambient, no AA: the `plain` case).

usage: povray_scene.py SET.sph OUT.pov
"""
import sys

import common

path, out = sys.argv[1:3]
pos, rad, ci, cam = common.load(path)
with open(out, "w") as f:
    # POV-Ray is left-handed; `right -x*aspect` mirrors it back to the right-handed view.
    f.write('#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\nbackground { rgb 1 }\n')
    e, t = cam["eye"], cam["target"]
    aspect = cam["width"] / cam["height"]
    f.write(f"camera {{ perspective location <{e[0]},{e[1]},{e[2]}> sky <0,1,0> up y right -x*{aspect}"
            f" angle {common.horizontal_fov_deg(cam)} look_at <{t[0]},{t[1]},{t[2]}> }}\n")
    f.write(f"light_source {{ <{e[0]},{e[1] + cam['edge']},{e[2]}> rgb 1 shadowless }}\n")
    for i, c in enumerate(cam["palette"]):
        f.write(f"#declare T{i} = texture {{ pigment {{ srgb <{c[0]},{c[1]},{c[2]}> }}"
                " finish { ambient 0.15 diffuse 0.75 phong 0.3 } }\n")
    lines = [f"sphere{{<{x:.4f},{y:.4f},{z:.4f}>,{r:.3f} texture{{T{k}}}}}\n"
             for (x, y, z), r, k in zip(pos.tolist(), rad.tolist(), ci.tolist())]
    f.writelines(lines)
