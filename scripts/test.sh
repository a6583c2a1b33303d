#!/usr/bin/env bash
# Runs every test, and fails if any fails:
#   formatting, clippy (host and wasm32) and rustdoc, native cargo test, wasm-bindgen-test in
#   headless Chromium (core and web app), the release build, and the end-to-end tests
#   in tests/e2e (a real Chromium against the build served on loopback).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/env.sh
WASM_CRATES=(-p roadid-core -p roadid-sim -p roadid-io -p roadid-report -p roadid-web)
passed=0
run() {
  local name=$1; shift
  printf '\n==> %s\n' "$name"
  local start=$SECONDS
  "$@"
  passed=$((passed + 1))
  printf '<== %s: ok in %ss\n' "$name" $((SECONDS - start))
}
run "cargo fmt --check" cargo fmt --all --check
run "clippy (host)" cargo clippy --workspace --all-targets --locked -- -D warnings
run "clippy (wasm32)" cargo clippy "${WASM_CRATES[@]}" --lib --tests --target wasm32-unknown-unknown --locked -- -D warnings
run "clippy (wasm32 benchmarks)" cargo clippy -p roadid-core --bench pipeline_wasm -p roadid-sim --bench generate_wasm -p roadid-io --bench csv_parse_wasm -p roadid-web --bench redraw_wasm --bench worker_wasm --target wasm32-unknown-unknown --locked -- -D warnings
run "rustdoc (no broken links)" env RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked
run "cargo test (native)" cargo test --workspace --locked
run "wasm-bindgen-test (headless Chromium)" cargo test -p roadid-core -p roadid-web --target wasm32-unknown-unknown --locked
run "trunk build --release" trunk build --release
run "end-to-end (tests/e2e, Chromium)" bash -c 'cd tests/e2e && node --test'
echo
echo "checks: $passed passed, 0 failed"
