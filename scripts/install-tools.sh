#!/usr/bin/env bash
# Builds the two tools that come from crates.io as source: wasm-bindgen-cli (at exactly
# the wasm-bindgen version in Cargo.lock; its test runner drives headless Chromium) and
# trunk. Skips a tool that is already there at the right version. Downloads nothing but
# crates.
#
# They are build tools, not what ships, so they are built light: no LTO, 16 codegen units,
# opt-level 1, and without the TLS stacks (trunk and wasm-bindgen work offline here, and
# TLS would only serve downloads and https proxies). Both builds share one target folder
# in .tools/, so their common dependencies are built once; it is removed after.
# docs/benchmarks.md ("A fresh machine") has the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
TRUNK_VERSION=0.21.14
WASM_BINDGEN_VERSION=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
SECONDS=0

export CARGO_TARGET_DIR="$root/.tools/cargo-target"
export CARGO_PROFILE_RELEASE_LTO=false
export CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16
export CARGO_PROFILE_RELEASE_OPT_LEVEL=1
export CARGO_PROFILE_RELEASE_DEBUG=false

# From / so that the project's .cargo/config.toml (its wasm runner and flags) does not
# apply to the tools' build.
if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  echo "==> cargo install wasm-bindgen-cli $WASM_BINDGEN_VERSION"
  # Not --locked: its lock file pins a crate version the registry mirror lacks.
  (cd / && cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --no-default-features --force)
fi
if [ "$(trunk --version 2>/dev/null || true)" != "trunk $TRUNK_VERSION" ]; then
  echo "==> cargo install trunk $TRUNK_VERSION"
  (cd / && cargo install trunk --version "$TRUNK_VERSION" --locked --no-default-features --force)
fi
# The shared target folder served only these two builds (about 1.2 GB); a version change
# rebuilds from the registry's sources.
rm -rf "$CARGO_TARGET_DIR"
echo "install-tools: done in ${SECONDS}s"
