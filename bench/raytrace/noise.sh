#!/usr/bin/env bash
# Time-to-equal-noise at 1 spp (issue #5): ferromol (stratified AO, packets) at several AO
# sample counts, the old ferromol (random AO; RT_BASE_BIN) at 12, and OVITO Tachyon at 12,
# each against a 256-sample reference of the same renderer (noise.py); CPU seconds paired.
# usage: bench/raytrace/noise.sh N [FERROMOL_AO_COUNTS...]   (default 4 6 8 12)
set -u
cd "$(dirname "$0")/../.."
OUT=target/rt-bench/noise; mkdir -p "$OUT"
PY=target/rt-bench-venv/bin/python
BIN=${RT_BIN:-target/release/rt-compare}
N=$1; shift
COUNTS=("$@"); [ ${#COUNTS[@]} -eq 0 ] && COUNTS=(4 6 8 12)
SET=target/rt-bench/set-$N.sph
[ -f "$SET" ] || target/release/sphere-set "$N" "$SET" >&2
export PYTHONPATH=bench/raytrace
echo "# $(date -u +%T) N=$N load: $(cut -d' ' -f1-3 /proc/loadavg)"
[ -f "$OUT/ferromol-ao256-$N.png" ] || "$BIN" "$SET" "$OUT" ao256 | grep -v '"bvh"'
[ -f "$OUT/ovito-tachyon-ao256-$N.png" ] || "$PY" bench/raytrace/ovito_render.py "$SET" "$OUT/ovito-tachyon-ao256-$N.png" tachyon-ao256
for c in "${COUNTS[@]}"; do
  echo "# $(date -u +%T) ao$c load: $(cut -d' ' -f1-3 /proc/loadavg)"
  "$BIN" "$SET" "$OUT" "ao$c" | grep -v '"bvh"'
done
if [ -n "${RT_BASE_BIN:-}" ]; then
  mkdir -p "$OUT/base"
  "$RT_BASE_BIN" "$SET" "$OUT/base" ao12 | grep -v '"bvh"'
  "$PY" bench/raytrace/noise.py "$OUT/ferromol-ao256-$N.png" "$OUT/base/ferromol-ao12-$N.png"
fi
"$PY" bench/raytrace/ovito_render.py "$SET" "$OUT/ovito-tachyon-ao1-$N.png" tachyon-ao1
"$PY" bench/raytrace/noise.py "$OUT/ferromol-ao256-$N.png" $(for c in "${COUNTS[@]}"; do echo "$OUT/ferromol-ao$c-$N.png"; done)
"$PY" bench/raytrace/noise.py "$OUT/ovito-tachyon-ao256-$N.png" "$OUT/ovito-tachyon-ao1-$N.png"
echo "# done $(date -u +%T)"
