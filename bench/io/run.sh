#!/usr/bin/env bash
# Reader benchmark of ferromol-io against gemmi, MDAnalysis and mdtraj (issue #3).
# Not part of the test suite. Usage: bench/io/run.sh [--runs N] [--min-time S]
# Environment: FERROMOL_BENCH_DATA (default ../shared/data beside the repository),
#              FERROMOL_BENCH_VENV (default target/bench-venv),
#              FERROMOL_BENCH_CASES (default "pdb mmcif gro xtc dcd trr"),
#              FERROMOL_BENCH_ROUNDS (default 2): peers and ferromol run alternately this many
#              times and the comparison keeps each row's best round, so that a burst of load
#              from other processes does not bias one side.
# Output: the three tables on stdout; raw outputs under target/bench-io/.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
data=${FERROMOL_BENCH_DATA:-$root/../shared/data}
venv=${FERROMOL_BENCH_VENV:-target/bench-venv}
out=target/bench-io
mkdir -p "$out"

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import gemmi, MDAnalysis, mdtraj" 2>/dev/null; then
    "$venv/bin/pip" install --quiet gemmi MDAnalysis mdtraj
fi

echo "== machine"
{
    echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "nproc: $(nproc)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
    echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "rustc: $(rustc --version)"
    echo "python: $("$venv/bin/python" --version 2>&1)"
} | tee "$out/machine.txt"

rounds=${FERROMOL_BENCH_ROUNDS:-2}
cargo build --release -p ferromol-bench --quiet
: > "$out/peers.txt"
: > "$out/ferromol.txt"
# Case by case, so that the two sides of a ratio are measured seconds apart, not minutes.
cases=${FERROMOL_BENCH_CASES:-pdb mmcif gro xtc dcd trr}
for round in $(seq 1 "$rounds"); do
    for case in $cases; do
        echo "== $case: peers (round $round of $rounds)"
        "$venv/bin/python" bench/io/peers.py --data "$data" --case "$case" "$@" | tee -a "$out/peers.txt"
        echo "== $case: ferromol (round $round of $rounds)"
        cargo run --release -p ferromol-bench --quiet -- --data "$data" --case "$case" "$@" |
            tee -a "$out/ferromol.txt"
    done
done

echo "== comparison"
"$venv/bin/python" bench/io/compare.py "$out/ferromol.txt" "$out/peers.txt" | tee "$out/compare.md"
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt"
