#!/usr/bin/env bash
# The Python package, built and installed for the tests: a venv in .tools/venv with
# tests/python/requirements.txt (from PyPI, installed again only when the file changes),
# then the abi3 wheel built by maturin from crates/python into the workspace's target/
# (reusing its release build of the crates) and installed into the venv.
# Run by scripts/test.sh; prints the wheel's path last.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
venv=.tools/venv
stamp=$venv/.requirements.sha256
want=$(sha256sum tests/python/requirements.txt | cut -d' ' -f1)
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  printf '\n==> python venv with tests/python/requirements.txt\n'
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r tests/python/requirements.txt
  echo "$want" >"$stamp"
fi
rm -f target/wheels/roadid-*.whl
"$venv/bin/maturin" build --release --locked --quiet -m crates/python/Cargo.toml --out target/wheels >&2
wheel=$(ls target/wheels/roadid-*.whl)
"$venv/bin/pip" install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheel" >&2
echo "$wheel"
