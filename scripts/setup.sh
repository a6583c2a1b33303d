#!/usr/bin/env bash
# Installs what the build and the tests need, skipping what is already there.
# Idempotent; run by scripts/serve.sh and scripts/test.sh. Downloads nothing but
# packages from the registries (crates.io, npm, Debian): no prebuilt binaries.
#
#   scripts/setup.sh             everything
#   scripts/setup.sh --no-tools  everything but the two tools built from source
#                                (scripts/install-tools.sh), which the callers build
#                                in the background meanwhile
set -euo pipefail
cd "$(dirname "$0")/.."
BINARYEN_VERSION=132.0.0
step() { printf '\n==> %s\n' "$*"; }
SECONDS=0

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  step "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
rustup component list --installed | grep -q '^clippy' || rustup component add clippy
rustup component list --installed | grep -q '^rustfmt' || rustup component add rustfmt

if ! { [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; }; then
  step "apt-get install chromium chromium-driver"
  sudo_=""; [ "$(id -u)" -eq 0 ] || sudo_=sudo
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq chromium chromium-driver >/dev/null
fi

# npm's binaryen, not Debian's 108 (which silently breaks the output): .tools/ goes first on PATH.
if [ "$(.tools/node_modules/.bin/wasm-opt --version 2>/dev/null | awk '{print $3}')" != "${BINARYEN_VERSION%%.*}" ]; then
  step "npm install binaryen@$BINARYEN_VERSION into .tools/"
  mkdir -p .tools
  npm install --prefix .tools --no-audit --no-fund --loglevel=error "binaryen@$BINARYEN_VERSION"
fi

if [ ! -d tests/e2e/node_modules/playwright-core ]; then
  step "npm ci in tests/e2e (playwright-core, drives /usr/bin/chromium; downloads no browser)"
  (cd tests/e2e && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
fi

step "cargo fetch (trunk builds offline)"
cargo fetch --quiet

if [ "${1:-}" != "--no-tools" ]; then
  bash scripts/install-tools.sh
fi
echo "setup: done in ${SECONDS}s"
