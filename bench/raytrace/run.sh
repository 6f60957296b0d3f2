#!/usr/bin/env bash
# Ray-tracing speed comparison (issue #5): ferromol's CPU ray tracer vs OVITO (Tachyon,
# OSPRay), PyMOL `ray` and POV-Ray on identical sphere sets and one shared camera.
# usage: bench/raytrace/run.sh [N...]   (default 100000 1000000)
# env: RT_TIMEOUT (seconds per render, default 600), RT_SKIP (space-separated renderer
# cases to skip, e.g. "pymol-ao ospray"), RT_NO_INSTALL=1 to skip installs.
# Writes target/rt-bench/{results.jsonl, *.png, side-by-side-N.png} and prints the table.
set -u
cd "$(dirname "$0")/../.."
OUT=target/rt-bench
VENV=target/rt-bench-venv
TIMEOUT=${RT_TIMEOUT:-600}
SKIP=" ${RT_SKIP:-} "
SIZES=("$@")
[ ${#SIZES[@]} -eq 0 ] && SIZES=(100000 1000000)
mkdir -p "$OUT"
note() { echo "## $*" >&2; }

if [ "${RT_NO_INSTALL:-0}" != 1 ]; then
  [ -x "$VENV/bin/python" ] || python3 -m venv "$VENV" || note "venv failed"
  "$VENV/bin/pip" install -q numpy pillow || note "numpy/pillow install failed"
  "$VENV/bin/pip" install -q ovito || note "SKIP: pip install ovito failed (no Tachyon/OSPRay)"
  "$VENV/bin/pip" install -q pymol-open-source || note "SKIP: pip install pymol-open-source failed (no PyMOL)"
  command -v povray >/dev/null || apt-get install -y -q povray >/dev/null 2>&1 || note "SKIP: apt-get install povray failed (no POV-Ray)"
fi
PY="$VENV/bin/python"
have_ovito=0; "$PY" -c "import ovito" 2>/dev/null && have_ovito=1
have_pymol=0; "$PY" -c "import pymol" 2>/dev/null && have_pymol=1
have_pov=0; command -v povray >/dev/null && have_pov=1
export PYTHONPATH=bench/raytrace

cargo build --release -q -p ferromol-raytrace --bin sphere-set --bin rt-compare || exit 1
BIN=target/release

{
  echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
  "$PY" -c "import ovito; print('# ovito', ovito.version_string)" 2>/dev/null
  "$PY" -c "import pymol.cmd as c; print('# pymol', c.get_version()[0])" 2>/dev/null
  povray --version 2>&1 | grep -m1 POV-Ray | sed 's/^/# /'
} | tee "$OUT/versions.txt"

# run NAME CMD...: one timed render under the timeout; a JSON line either way.
run() {
  local name=$1 n=$2; shift 2
  case "$SKIP" in *" $name "*) note "skip $name"; return;; esac
  echo "# $(date -u +%T) $name N=$n load: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
  local res rc
  res=$(timeout "$TIMEOUT" "$@" 2>"$OUT/$name-$n.log"); rc=$?
  if [ $rc -eq 124 ]; then
    echo "{\"renderer\": \"${name%%-*}\", \"case\": \"${name#*-}\", \"n\": $n, \"seconds\": null, \"timeout\": $TIMEOUT}"
  elif [ $rc -ne 0 ] || [ -z "$res" ]; then
    echo "{\"renderer\": \"${name%%-*}\", \"case\": \"${name#*-}\", \"n\": $n, \"seconds\": null, \"error\": \"rc $rc, see $OUT/$name-$n.log\"}"
  else
    echo "$res" | grep '^{'
  fi
}

for N in "${SIZES[@]}"; do
  SET="$OUT/set-$N.sph"
  [ -f "$SET" ] || "$BIN/sphere-set" "$N" "$SET" >&2
  {
    echo "# $(date -u +%T) ferromol N=$N load: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
    timeout "$TIMEOUT" "$BIN/rt-compare" "$SET" "$OUT" plain ao12 tachyon 2>"$OUT/ferromol-$N.log" \
      || echo "{\"renderer\": \"ferromol\", \"case\": \"partial\", \"n\": $N, \"seconds\": null, \"timeout\": $TIMEOUT}"
    if [ $have_ovito = 1 ]; then
      for c in tachyon-plain tachyon-ao1 tachyon ospray; do
        run "ovito-$c" "$N" "$PY" bench/raytrace/ovito_render.py "$SET" "$OUT/ovito-$c-$N.png" "$c"
      done
    fi
    if [ $have_pymol = 1 ]; then
      for c in plain ao; do
        run "pymol-$c" "$N" "$PY" bench/raytrace/pymol_render.py "$SET" "$OUT/pymol-$c-$N.png" "$c"
      done
    fi
    if [ $have_pov = 1 ]; then
      "$PY" bench/raytrace/povray_scene.py "$SET" "$OUT/set-$N.pov"
      # Timed as a whole process: POV-Ray's parse + bounding + render.
      run "povray-plain" "$N" "$PY" -c "
import subprocess, time, common
t = time.perf_counter()
subprocess.run(['povray', '+I$OUT/set-$N.pov', '+O$OUT/povray-plain-$N.png', '+W1920', '+H1080', '-D', '-GA', '+FN'], check=True, capture_output=True)
common.report('povray', 'plain', $N, time.perf_counter() - t)"
      rm -f "$OUT/set-$N.pov"
    fi
  } | tee -a "$OUT/results.jsonl"
  "$PY" bench/raytrace/side_by_side.py "$OUT/side-by-side-$N.png" 480 \
    "ferromol plain=$OUT/ferromol-plain-$N.png" "ferromol 12spp AO12 shadows=$OUT/ferromol-tachyon-$N.png" \
    "Tachyon plain=$OUT/ovito-tachyon-plain-$N.png" "Tachyon AA12 AO12 shadows=$OUT/ovito-tachyon-$N.png" \
    "OSPRay defaults=$OUT/ovito-ospray-$N.png" "PyMOL ray AO=$OUT/pymol-ao-$N.png" \
    "PyMOL ray plain=$OUT/pymol-plain-$N.png" "POV-Ray plain=$OUT/povray-plain-$N.png" 2>/dev/null
done
"$PY" bench/raytrace/table.py "$OUT/results.jsonl"
