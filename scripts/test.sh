#!/usr/bin/env bash
# Runs every test, and fails if any fails:
#   formatting and the code's layout (imports grouped, no import loop, no long function in
#   web/), clippy (host and wasm32) and rustdoc, native cargo test, wasm-bindgen-test in
#   headless Chromium (core and web app), the Python package (its wheel and pytest),
#   scripts/serve.sh answering with the release build,
#   and the end-to-end tests in tests/e2e (a real Chromium against that build on loopback).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --no-tools
source scripts/env.sh
# A test run builds each graph once: incremental caches would only fill the disk (about
# 1.5 GB from nothing, and growing with every run; docs/benchmarks.md, "Disk").
export CARGO_INCREMENTAL=0
warn_if_disk_short 8
# trunk and wasm-bindgen-cli build in the background until the wasm tests need them.
start_tools
WASM_CRATES=(-p roadid-core -p roadid-sim -p roadid-io -p roadid-report -p roadid-web)
SERVE_PORT=${ROADID_TEST_PORT:-18080}
passed=0
run() {
  local name=$1; shift
  printf '\n==> %s\n' "$name"
  local start=$SECONDS
  "$@"
  passed=$((passed + 1))
  printf '<== %s: ok in %ss\n' "$name" $((SECONDS - start))
}

# scripts/serve.sh itself, on a spare port: it builds the release app, then must answer
# with the page and its wasm; it is stopped after. The end-to-end tests use its dist/.
serve_answers() {
  bash scripts/serve.sh --port "$SERVE_PORT" &
  SERVE_PID=$!
  trap 'kill "$SERVE_PID" 2>/dev/null || true' EXIT
  local base="http://127.0.0.1:$SERVE_PORT/" page="" deadline=$((SECONDS + 3600))
  until page=$(curl -sf "$base" 2>/dev/null); do
    kill -0 "$SERVE_PID" 2>/dev/null || { echo "serve.sh exited before it answered"; return 1; }
    [ "$SECONDS" -lt "$deadline" ] || { echo "serve.sh did not answer within an hour"; return 1; }
    sleep 2
  done
  grep -q '<title>roadid' <<<"$page" || { echo "serve.sh answered without the workbench"; return 1; }
  local wasm served
  for wasm in dist/*.wasm; do
    served=$(curl -s -o /dev/null -w '%{http_code} %{content_type}' "$base${wasm#dist/}")
    [ "$served" = "200 application/wasm" ] || { echo "serve.sh served $wasm as: $served"; return 1; }
  done
  kill "$SERVE_PID"
  echo "serve.sh answered 200 on $base with the workbench and its wasm"
}

run "cargo fmt --check" cargo fmt --all --check
run "imports grouped: std, external, crate" python3 scripts/group-imports.py --check
run "no import loops between modules" python3 scripts/import-loops.py
run "no function in web/ over 80 lines" python3 scripts/long-functions.py web
run "clippy (host)" cargo clippy --workspace --all-targets --locked -- -D warnings
run "clippy (wasm32)" cargo clippy "${WASM_CRATES[@]}" --lib --tests --target wasm32-unknown-unknown --locked -- -D warnings
run "clippy (wasm32 benchmarks)" cargo clippy -p roadid-core --bench pipeline_wasm -p roadid-sim --bench generate_wasm -p roadid-io --bench csv_parse_wasm --bench mdf_read_wasm -p roadid-web --bench redraw_wasm --bench worker_wasm --target wasm32-unknown-unknown --locked -- -D warnings
run "rustdoc (no broken links)" env RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked
# The real-MDF corpus (crates/io/tests/corpus.rs) lives beside the checkout; where it is
# not, its test is skipped, and said here.
if [ ! -d ../shared/mdf-corpus ]; then
  echo "warning: ../shared/mdf-corpus is not here: the MDF corpus test is skipped"
  export ROADID_SKIP_CORPUS=1
fi
run "cargo test (native)" cargo test --workspace --locked
# The Python package: its abi3 wheel built by maturin from the same crates, then pytest
# against the CLI (the debug build cargo test made), pandas, polars, DuckDB, asammdf and a
# Dask LocalCluster.
python_package() {
  bash scripts/setup-python.sh
  ROADID_BIN="$PWD/target/debug/roadid" .tools/venv/bin/python -m pytest -q -p no:cacheprovider tests/python
}
run "Python package (maturin wheel, pytest)" python_package
run "trunk and wasm-bindgen-cli built" wait_tools
run "wasm-bindgen-test (headless Chromium)" cargo test -p roadid-core -p roadid-web --target wasm32-unknown-unknown --locked
run "scripts/serve.sh answers (release build)" serve_answers
run "end-to-end (tests/e2e, Chromium)" bash -c 'cd tests/e2e && node --test'
echo
echo "checks: $passed passed, 0 failed"
