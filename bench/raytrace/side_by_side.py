"""Downscaled labelled grid of renders for the comparison: side_by_side.py OUT.png W IMG... 
(each IMG `label=path`; missing files are skipped). Cells are W wide, 16:9, two columns."""
import os
import sys

from PIL import Image, ImageDraw

out, w = sys.argv[1], int(sys.argv[2])
items = [a.split("=", 1) for a in sys.argv[3:]]
items = [(l, p) for l, p in items if os.path.exists(p)]
h = w * 9 // 16
cols = 2
rows = (len(items) + cols - 1) // cols
sheet = Image.new("RGB", (cols * w, rows * h), "white")
draw = ImageDraw.Draw(sheet)
for i, (label, p) in enumerate(items):
    im = Image.open(p).convert("RGB").resize((w, h), Image.LANCZOS)
    x, y = (i % cols) * w, (i // cols) * h
    sheet.paste(im, (x, y))
    draw.text((x + 6, y + 4), label, fill=(0, 0, 0))
sheet.quantize(96).save(out, optimize=True)  # palette PNG keeps it small
