#!/usr/bin/env bash
# Surface and SASA benchmark of ferromol against Mol* (Node, CPU path), scikit-image's
# marching cubes and freesasa, in one run (issue #6). Not part of the test suite.
# Usage: bench/surfaces/run.sh   Environment: SURFACE_RUNS (default 5), PEER_RUNS (default 3).
# Installs npm molstar into bench/surfaces/molstar/ and scikit-image + freesasa into
# target/bench-surfaces-venv. Output: the table on stdout; raw peer lines in target/bench-surfaces/.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
out=target/bench-surfaces
venv=target/bench-surfaces-venv
mkdir -p "$out"
runs=${SURFACE_RUNS:-5}
peer_runs=${PEER_RUNS:-3}

[ -d bench/surfaces/molstar/node_modules/molstar ] ||
    (cd bench/surfaces/molstar && npm install --no-audit --no-fund --ignore-scripts --silent)
[ -x "$venv/bin/pip" ] || python3 -m venv "$venv"
"$venv/bin/python" -c "import skimage, freesasa" 2>/dev/null ||
    "$venv/bin/pip" install --quiet scikit-image freesasa numpy

echo "== machine"
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'); nproc: $(nproc); load at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
echo "node $(node --version), molstar $(cd bench/surfaces/molstar && node -p "require('molstar/package.json').version"), $("$venv/bin/python" --version)"

cargo build --release -p ferromol-compute --bench surface --quiet
bin=$(ls -t "${CARGO_TARGET_DIR:-target}"/release/deps/surface-* | grep -v '\.d$' | head -1)
SURFACE_EXPORT="$out" "$bin" > /dev/null

peers="$out/peers.tsv"
: > "$peers"
data=../shared/data/structures
[ -d "$data" ] || data="$root/../shared/data/structures"
echo "== Mol* (CPU ms, median of $peer_runs)"
(cd bench/surfaces/molstar && node surfaces.js --runs "$peer_runs" \
    "gaussian:0.5:$root/testdata/structures/adk_open.pdb" \
    "ses:0.5:$root/testdata/structures/adk_open.pdb" mc128) | tee "$out/molstar.jsonl"
(cd bench/surfaces/molstar && node --max-old-space-size=8000 surfaces.js --runs 1 \
    "gaussian:1:$(cd "$root" && realpath "$data")/mmcif_6zu5.cif") | tee -a "$out/molstar.jsonl"
node -e '
const lines = require("fs").readFileSync(process.argv[1], "utf8").trim().split("\n").map(JSON.parse);
const name = (c) => c.kind === "mc128" ? "mc gyroid 128" :
    `${c.kind} ${c.file.startsWith("adk") ? "adk" : "6zu5"} ${c.resolution}`;
for (const c of lines) {
    const n = name(c), t = `Mol* ${c.clock}`;
    if (c.kind !== "mc128") console.log(`${n}\t${t}\t${c.field_ms}`);
    console.log(`${n}${c.kind === "mc128" ? "" : " mc"}\t${t}\t${c.mc_ms}`);
    if (c.kind !== "mc128") console.log(`${n} all\t${t}\t${c.field_ms + c.mc_ms}`);
}' "$out/molstar.jsonl" >> "$peers"
echo "== scikit-image, freesasa (CPU ms, median of $peer_runs)"
"$venv/bin/python" bench/surfaces/peers.py "$out" "$peer_runs" | tee -a "$peers"

echo "== ferromol (median of $runs) and ratios"
SURFACE_PEERS="$peers" SURFACE_RUNS="$runs" "$bin"
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)"
