#!/usr/bin/env bash
# For developers: trunk's own server on http://127.0.0.1:8080, which watches the tree,
# rebuilds on every change and reloads the page (its live-reload script is allowed by the
# development build's Content-Security-Policy, scripts/csp.mjs). Its watcher can die of
# file events while another build writes into the tree; to use the workbench, run
# scripts/serve.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/env.sh
ROADID_DEV=1 exec trunk serve --release "$@"
