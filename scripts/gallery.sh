#!/bin/sh
# Renders the representation gallery (every representation × a few colour themes on a protein,
# a protein–DNA complex and a ligand complex, with Mol*'s renders of the same structures) to
# one PNG, plus a text legend beside it.
# Usage: scripts/gallery.sh [OUT.png] [TILE_PX]   (from anywhere; default target/gallery.png, 200)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/target/gallery.png}
case $out in /*) ;; *) out=$(pwd)/$out ;; esac
cd "$root"
exec cargo run -q -p ferromol-cli --example gallery -- "$out" "${2:-200}"
