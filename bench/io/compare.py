#!/usr/bin/env python3
"""Puts ferromol-bench and peers.py JSON lines side by side: ratios ferromol speed / peer speed.

Usage: compare.py FERROMOL_OUTPUT PEERS_OUTPUT  (files holding each program's stdout; only the
lines starting with '{' are read). Prints a Markdown table. For each peer row the ferromol rows
of the same case with the same `repeat` flag; when the files hold several rounds, each row's
fastest round is used are used (falling back to the single-pass rows);
`file` rows read the whole file inside the timing, `stream` rows run the streaming reader on the
open file (trajectories), `mem` rows parse a buffer read before timing.
"""

import json
import sys


def load(path):
    """The JSON rows of a file; of rows measured in several rounds, the fastest round's."""
    best = {}
    with open(path) as f:
        for line in f:
            if not line.startswith("{"):
                continue
            r = json.loads(line)
            key = (r["tool"], r["case"], r["source"], r["threads"], r["repeat"], r.get("api"))
            if key not in best or r["throughput"] > best[key]["throughput"]:
                r["rounds"] = best.get(key, {}).get("rounds", 0) + 1
                best[key] = r
            else:
                best[key]["rounds"] += 1
    return list(best.values())


def human(x):
    for f, s in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if x >= f:
            return f"{x / f:.1f} {s}"
    return f"{x:.1f}"


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    ours, peers = load(argv[1]), load(argv[2])
    # Column order: the ferromol variants a peer is compared with.
    # `stream` is what `open_trajectory` does for XTC, TRR and DCD (a reader on the open file).
    cols = [("file", 1), ("file", "par"), ("stream", 1), ("stream", "par"), ("mem", 1),
            ("mem", "par")]

    def pick(case, repeat, source, threads):
        rows = [r for r in ours if r["case"] == case and r["source"] == source]
        rows = [r for r in rows if (r["threads"] == 1) == (threads == 1)]
        same = [r for r in rows if r["repeat"] == repeat]
        rows = same or [r for r in rows if not r["repeat"]]
        return rows[0] if rows else None

    head = ["case", "peer", "repeat", "peer speed"]
    for src, thr in cols:
        label = f"ferromol {src} {'1T' if thr == 1 else 'par'}"
        head += [label, "ratio"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for p in peers:
        unit = "atoms/s" if p["unit"] == "atoms/s" else "af/s"
        peer = human(p["throughput"])
        if p["repeat"] and p.get("cpu_throughput"):
            peer = f"{peer} (cpu {human(p['cpu_throughput'])})"
        cells = [p["case"], f"{p['tool']} {p['version']}", "yes" if p["repeat"] else "no",
                 f"{peer} {unit}"]
        for src, thr in cols:
            r = pick(p["case"], p["repeat"], src, thr)
            if r is None:
                cells += ["–", "–"]
            elif p["repeat"] and r.get("cpu_throughput") and p.get("cpu_throughput"):
                # Long runs: CPU time, free of the time other processes held the core.
                ratio = r["cpu_throughput"] / p["cpu_throughput"]
                cells += [human(r["cpu_throughput"]) + " (cpu)", f"**{ratio:.2f}×**"]
            else:
                cells += [human(r["throughput"]), f"**{r['throughput'] / p['throughput']:.2f}×**"]
        print("| " + " | ".join(cells) + " |")
    print()
    print("Units: atoms/s for structures, atom-frames/s (af/s) for trajectories; "
          "ratio = ferromol throughput / peer throughput (> 1: ferromol faster). "
          "Single-pass rows (repeat = no) compare best wall times. Repeat rows compare "
          "thread CPU times where both sides have one (marked cpu: single-threaded ferromol "
          "rows), wall times otherwise (parallel rows).")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
