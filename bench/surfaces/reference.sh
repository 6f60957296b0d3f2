#!/usr/bin/env bash
# Regenerates testdata/surfaces/molstar_reference.json: Mol*'s Gaussian surface and molecular
# surface (SES) meshes of a few structures (see bench/surfaces/molstar/surfaces.js for exactly
# what is computed), which crates/compute/tests/molstar_reference.rs compares ferromol with.
# Usage: bench/surfaces/reference.sh   (installs npm molstar into bench/surfaces/molstar/)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root/bench/surfaces/molstar"
[ -d node_modules/molstar ] || npm install --no-audit --no-fund --ignore-scripts --silent
t="$root/testdata/structures"
cases=()
for f in adk_open.pdb 1hvr.pdb 1orc.pdb 4ZHL.cif; do
    for r in 0.5 1; do
        cases+=("gaussian:$r:$t/$f" "ses:$r:$t/$f")
    done
done
mkdir -p "$root/testdata/surfaces"
out="$root/testdata/surfaces/molstar_reference.json"
{
    echo "{\"molstar\": \"$(node -p "require('molstar/package.json').version")\","
    echo " \"note\": \"bench/surfaces/molstar/surfaces.js; all atoms of the first model, Mol*'s VdwRadius; Gaussian: radiusOffset 0, smoothness 1.5; SES: probe 1.4, probePositions 30\","
    echo " \"cases\": ["
    node surfaces.js --runs 1 "${cases[@]}" | sed '$!s/$/,/'
    echo "]}"
} > "$out.tmp"
mv "$out.tmp" "$out"
echo "wrote $out"
