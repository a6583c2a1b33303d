#!/usr/bin/env bash
# Installs what the build and the tests need, skipping what is already there.
# Idempotent; run by scripts/serve.sh and scripts/test.sh. Downloads nothing but
# packages from the registries (crates.io, npm, Debian): no prebuilt binaries.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
TRUNK_VERSION=0.21.14
BINARYEN_VERSION=132.0.0
step() { printf '\n==> %s\n' "$*"; }
SECONDS=0

# wasm-bindgen-cli must match the wasm-bindgen in Cargo.lock exactly.
WASM_BINDGEN_VERSION=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)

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

if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  step "cargo install wasm-bindgen-cli $WASM_BINDGEN_VERSION"
  # Not --locked: its lock file pins a crate version the registry mirror lacks.
  # From / so that the project's .cargo/config.toml (its rustflags) does not build the tools.
  (cd / && cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force)
fi

if [ "$(trunk --version 2>/dev/null || true)" != "trunk $TRUNK_VERSION" ]; then
  step "cargo install trunk $TRUNK_VERSION"
  (cd / && cargo install trunk --version "$TRUNK_VERSION" --locked --force)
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
echo "setup: done in ${SECONDS}s"
