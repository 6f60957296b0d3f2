#!/usr/bin/env bash
# Paired ferromol-vs-Tachyon runs (issue #5): each ferromol case and its OVITO Tachyon
# counterpart back to back, so both see the same machine load; wall and CPU seconds.
# usage: bench/raytrace/paired.sh N [CASE...]   (cases: plain ao12 tachyon; default all)
# env: RT_BIN (a ferromol rt-compare binary, default target/release/rt-compare),
# RT_REPEAT (rounds, default 1). Needs run.sh's venv (target/rt-bench-venv) and sets.
set -u
cd "$(dirname "$0")/../.."
OUT=target/rt-bench
PY=target/rt-bench-venv/bin/python
BIN=${RT_BIN:-target/release/rt-compare}
N=$1; shift
CASES=("$@"); [ ${#CASES[@]} -eq 0 ] && CASES=(plain ao12 tachyon)
SET="$OUT/set-$N.sph"
[ -f "$SET" ] || target/release/sphere-set "$N" "$SET" >&2
export PYTHONPATH=bench/raytrace
for round in $(seq "${RT_REPEAT:-1}"); do
  for c in "${CASES[@]}"; do
    case $c in plain) t=tachyon-plain;; ao12) t=tachyon-ao1;; tachyon) t=tachyon;; *) echo "unknown case $c" >&2; exit 2;; esac
    echo "# round $round $(date -u +%T) N=$N $c load: $(cut -d' ' -f1-3 /proc/loadavg)"
    "$BIN" "$SET" "$OUT" "$c" | grep -v '"bvh"'
    "$PY" bench/raytrace/ovito_render.py "$SET" "$OUT/ovito-$t-$N.png" "$t"
  done
done
