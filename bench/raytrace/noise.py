"""AO noise of a render against a high-sample reference of the same renderer (issue #5):
RMSE in 8-bit units over the reference's foreground pixels (not background white), and
the same divided by the reference's foreground standard deviation (noise relative to the
image's contrast, so renderers with different AO strength compare fairly).

usage: noise.py REF.png IMG.png [IMG.png ...]   -> one JSON line per image
"""
import json
import sys

import numpy as np
from PIL import Image


def rgb(path):
    return np.asarray(Image.open(path).convert("RGB")).astype(np.float64)


ref = rgb(sys.argv[1])
fg = np.any(ref < 250, axis=2)
spread = ref[fg].std()
for path in sys.argv[2:]:
    img = rgb(path)
    rmse = float(np.sqrt(((img[fg] - ref[fg]) ** 2).mean()))
    print(json.dumps({"ref": sys.argv[1], "img": path, "rmse": round(rmse, 3),
                      "rel_rmse": round(rmse / spread, 4), "fg_pixels": int(fg.sum())}))
