#!/usr/bin/env bash
# Builds the workbench in release mode and serves it on http://127.0.0.1:8080.
# It opens on a built-in demo (the simulator's paper-joint-braking scenario).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/env.sh
# No live-reload script: the page's Content-Security-Policy allows no inline script but
# trunk's own loader.
exec trunk serve --release --no-autoreload "$@"
