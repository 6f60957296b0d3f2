#!/usr/bin/env bash
# Paired ferromol-vs-Tachyon runs (issue #5): each ferromol case and its OVITO Tachyon
# counterpart back to back, so both see the same machine load; wall and CPU seconds.
# usage: bench/raytrace/paired.sh N [CASE...]   (cases: plain ao12 tachyon; default all)
# env: RT_BIN (a ferromol rt-compare binary, default target/release/rt-compare),
# RT_BASE_BIN (an older rt-compare run first in each pair, lines prefixed `base`),
# RT_REPEAT (rounds, default 1). Cases `aoN` / `sSaoN` (fewer stratified AO samples) pair
# with Tachyon's `tachyon-ao1` / `tachyon` (the counts they are meant to match in noise). Needs run.sh's venv (target/rt-bench-venv) and sets.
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
    case $c in plain) t=tachyon-plain;; ao*) t=tachyon-ao1;; tachyon|s*ao*) t=tachyon;; *) echo "unknown case $c" >&2; exit 2;; esac
    echo "# round $round $(date -u +%T) N=$N $c load: $(cut -d' ' -f1-3 /proc/loadavg)"
    [ -n "${RT_BASE_BIN:-}" ] && mkdir -p "$OUT/base" && "$RT_BASE_BIN" "$SET" "$OUT/base" "$c" | grep -v '"bvh"' | sed 's/^/base /'
    "$BIN" "$SET" "$OUT" "$c" | sed 's/^/new /'
    [ "${RT_NO_TACHYON:-0}" = 1 ] || "$PY" bench/raytrace/ovito_render.py "$SET" "$OUT/ovito-$t-$N.png" "$t" | sed 's/^/tachyon /'
  done
done
