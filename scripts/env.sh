# Sourced by the scripts: the tools setup.sh installed come first on PATH, and the
# helpers that build the source-built tools in the background while other work runs.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$root/.tools/node_modules/.bin:$HOME/.cargo/bin:$PATH"

# Starts scripts/install-tools.sh in the background, its output in .tools/install-tools.log.
start_tools() {
  mkdir -p "$root/.tools"
  bash "$root/scripts/install-tools.sh" >"$root/.tools/install-tools.log" 2>&1 &
  TOOLS_PID=$!
}

# Waits for start_tools' build; on failure prints its log and exits.
wait_tools() {
  if ! wait "$TOOLS_PID"; then
    cat "$root/.tools/install-tools.log" >&2
    echo "install-tools failed (log above)" >&2
    exit 1
  fi
  grep -E '^(==>|install-tools:)' "$root/.tools/install-tools.log" || true
}

# Warns when the disk under the checkout has less than $1 GB free, before a build that
# needs about that much fills it and fails halfway with "No space left on device".
warn_if_disk_short() {
  local free_gb
  free_gb=$(df -Pk "$root" | awk 'NR == 2 { printf "%d", $4 / 1048576 }')
  if [ "$free_gb" -lt "$1" ]; then
    echo "warning: $free_gb GB free under $root; a build from nothing needs about $1 GB" \
      "(docs/benchmarks.md, \"Disk\"). Free some, or 'cargo clean' an old target/." >&2
  fi
}
