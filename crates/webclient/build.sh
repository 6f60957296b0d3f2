#!/usr/bin/env bash
# Builds the browser client: the wasm32 library, then wasm-bindgen's JS glue, into
# target/webclient/pkg (what `ferromol serve --assets` and the browser test serve under /pkg/).
# Usage: crates/webclient/build.sh [--release]
set -euo pipefail
cd "$(dirname "$0")/../.."
profile=debug
args=()
if [ "${1:-}" = "--release" ]; then profile=release; args=(--release); fi
want=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
if ! command -v wasm-bindgen >/dev/null 2>&1 || [ "$(wasm-bindgen --version | cut -d' ' -f2)" != "$want" ]; then
  echo "wasm-bindgen $want is needed: cargo install wasm-bindgen-cli --version $want" >&2
  exit 1
fi
cargo build -p ferromol-webclient --target wasm32-unknown-unknown --locked "${args[@]}"
out=target/webclient/pkg
mkdir -p "$out"
wasm-bindgen --target web --no-typescript --out-dir "$out" \
  "target/wasm32-unknown-unknown/$profile/ferromol_webclient.wasm"
echo "client built into $out ($(du -h "$out/ferromol_webclient_bg.wasm" | cut -f1) wasm)"
