#!/usr/bin/env bash
# The scale benchmark of the web client: a ~1 M-atom spacefill (6ZU5 tiled COPIES times, as
# MMPLD) served by `ferromol serve`'s session and server over loopback; prints bytes per atom
# on the wire for each quantization and codec, a native client's connect → decoded scene,
# and headless chromium's page load → first frame with its steps (results: RESULTS.md).
# Usage: bench/web/run.sh   (env: COPIES=6, BACKEND=webgl2|webgpu, PROFILE=release|dev,
#                            WASM=--release or empty for the debug client build)
set -euo pipefail
cd "$(dirname "$0")/../.."
crates/webclient/build.sh ${WASM---release}
[ -d crates/webclient/e2e/node_modules/playwright-core ] ||
  (cd crates/webclient/e2e && npm install --no-audit --no-fund --silent)
cargo run --profile "${PROFILE:-release}" -p ferromol-web --bin serve-bench -- \
  "${COPIES:-6}" --browser="${BACKEND:-webgl2}"
