#!/usr/bin/env bash
# Builds the workbench once in release mode and serves dist/ on http://127.0.0.1:8080
# with a plain static server (scripts/static-server.mjs): no file watcher, so nothing a
# build writes meanwhile can stop it. The page opens on a built-in demo (the simulator's
# paper-joint-braking scenario). For a watched, rebuilding server, see scripts/dev.sh.
#
#   scripts/serve.sh [--port N] [--host ADDR]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --no-tools
source scripts/env.sh
warn_if_disk_short 3

# On a new machine trunk and wasm-bindgen-cli build from source in the background while
# the page and the worker build here, with the arguments trunk passes (index.html's
# profiles), so that trunk finds them built.
start_tools
wasm_build() {
  cargo build --target=wasm32-unknown-unknown --manifest-path web/Cargo.toml --offline --locked "$@"
}
wasm_build --profile page --bin roadid-web &
page=$!
wasm_build --profile worker --bin roadid-worker
wait "$page"
wait_tools

trunk build --release
exec node scripts/static-server.mjs "$@" dist
