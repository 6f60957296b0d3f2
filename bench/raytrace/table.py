"""Ratio table of the ray-tracing comparison from run.sh's results.jsonl (the last result of
each renderer/case/N wins): ferromol seconds and speed ratio vs each peer case it matches.
Peers' times include their own scene/acceleration-structure build, so the ratio uses
ferromol's render time plus its BVH build."""
import json
import sys

# peer case -> the ferromol case rendering the same work (rays per pixel, shading terms).
MATCH = {
    ("ovito", "tachyon-plain"): "plain",
    ("ovito", "tachyon-ao1"): "ao12",
    ("ovito", "tachyon"): "tachyon",
    ("ovito", "ospray"): "tachyon",
    ("pymol", "plain"): "plain",
    ("pymol", "ao"): "ao12",
    ("povray", "plain"): "plain",
}
rows = {}
for line in open(sys.argv[1]):
    if line.startswith("{"):
        d = json.loads(line)
        rows[(d["renderer"], d["case"], d["n"])] = d
ns = sorted({k[2] for k in rows})
print("| N | peer (case) | peer s | ferromol case | ferromol render s | ferromol BVH + render s | ferromol speed / peer |")
print("|---|---|---|---|---|---|---|")
for n in ns:
    for (r, c), fc in MATCH.items():
        p = rows.get((r, c, n))
        if p is None:
            continue
        f = rows.get(("ferromol", fc, n))
        b = rows.get(("ferromol", "bvh", n))
        tot = f["seconds"] + (b["seconds"] if b else 0.0) if f and f["seconds"] else None
        ps = "> %d (timeout)" % p["timeout"] if p.get("timeout") else ("error" if p["seconds"] is None else f"{p['seconds']:.2f}")
        fs = f"{f['seconds']:.2f}" if f and f["seconds"] else "n/a"
        if tot and p["seconds"]:
            ratio = f"{p['seconds'] / tot:.2f}×"
        elif p.get("timeout"):
            # The timeout covers the whole peer process (loading included): no ratio.
            ratio = "n/a (timeout incl. loading)"
        else:
            ratio = "n/a"
        ts = f"{tot:.2f}" if tot else "n/a"
        print(f"| {n:,} | {r} {c} | {ps} | {fc} | {fs} | {ts} | {ratio} |")
print()
print("| N | ferromol case | s | M rays/s per core | BVH build s |")
print("|---|---|---|---|---|")
for n in ns:
    b = rows.get(("ferromol", "bvh", n))
    for fc in ("plain", "ao12", "tachyon"):
        f = rows.get(("ferromol", fc, n))
        if f and f["seconds"]:
            print(f"| {n:,} | {fc} | {f['seconds']:.2f} | {f['mrays_per_s_per_core']:.2f} | {b['seconds'] if b else 'n/a'} |")
