#!/usr/bin/env bash
# For developers: trunk's own server on http://127.0.0.1:8080, which watches the tree and
# rebuilds on every change (reload the page by hand: the Content-Security-Policy allows no
# inline script but trunk's loader). Its watcher can die of file events while another
# build writes into the tree; to use the workbench, run scripts/serve.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/env.sh
exec trunk serve --release --no-autoreload "$@"
