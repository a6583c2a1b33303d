#!/usr/bin/env bash
# Runs the benchmarks side by side and prints the figures docs/benchmarks.md reports:
#   criterion natively (pipeline, incremental vs naive window), then the same pipeline
#   in wasm in headless Chromium (wasm-bindgen-test's bench harness), then the ratio;
#   then the simulator generating each scenario at 1 kHz, natively and in wasm; the CSV
#   parse rate, natively and in wasm; the MDF4 read rate (plain and ##DZ), natively and in wasm; the DBC decode rate; a plot redraw after a zoom, one wheel's block
#   indexes (beside the one-pass reference) and metrics, in wasm; one wheel's run as a
#   Web Worker answers it and the page's decoding of the reply, in wasm; and the
#   workbench's longest main-thread task in Chromium (tests/e2e/measure-main-thread.mjs);
#   a 1 GB MDF4 file opened in the workbench, its worker's and page's memory
#   (tests/e2e/measure-big-file.mjs);
#   sweep throughput natively (1 and 2 threads) and in 1 and 2 Web Workers
#   (tests/e2e/measure-sweep.mjs); the CSV result writer beside the former one; and
#   roadid identify end to end on a 10-minute log (scripts/bench/long_log.py) to CSV and
#   Parquet, beside the paper's plain method in numpy (scripts/bench/paper_numpy.py),
#   with the result files' sizes.
# Not part of scripts/test.sh: timings are reported, never asserted.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/env.sh
native=$(mktemp) wasm=$(mktemp) sim_native=$(mktemp) sim_wasm=$(mktemp) csv_native=$(mktemp) csv_wasm=$(mktemp) mdf_native=$(mktemp) mdf_wasm=$(mktemp) can=$(mktemp) redraw=$(mktemp) worker=$(mktemp)
trap 'rm -f "$native" "$wasm" "$sim_native" "$sim_wasm" "$csv_native" "$csv_wasm" "$mdf_native" "$mdf_wasm" "$can" "$redraw" "$worker"' EXIT
cargo bench -p roadid-core --bench pipeline --locked -- --warm-up-time 1 --measurement-time 5 | tee "$native"
cargo bench -p roadid-core --bench pipeline_wasm --target wasm32-unknown-unknown --locked | tee "$wasm"
cargo bench -p roadid-sim --bench generate --locked -- --warm-up-time 1 --measurement-time 3 | tee "$sim_native"
cargo bench -p roadid-sim --bench generate_wasm --target wasm32-unknown-unknown --locked | tee "$sim_wasm"
cargo bench -p roadid-io --bench csv_parse --locked -- --warm-up-time 1 --measurement-time 5 | tee "$csv_native"
cargo bench -p roadid-io --bench csv_parse_wasm --target wasm32-unknown-unknown --locked | tee "$csv_wasm"
cargo bench -p roadid-io --bench mdf_read --locked -- --warm-up-time 1 --measurement-time 5 | tee "$mdf_native"
cargo bench -p roadid-io --bench mdf_read_wasm --target wasm32-unknown-unknown --locked | tee "$mdf_wasm"
cargo bench -p roadid-can --bench decode --locked -- --warm-up-time 1 --measurement-time 3 | tee "$can"
cargo bench -p roadid-web --bench redraw_wasm --target wasm32-unknown-unknown --locked | tee "$redraw"
cargo bench -p roadid-web --bench worker_wasm --target wasm32-unknown-unknown --locked | tee "$worker"
# The median of criterion's "time: [low median high]" after a benchmark's name, in ms.
median_ms() {
  sed 's/\x1b\[[0-9;]*m//g' "$1" | grep -A1 "$2" | grep -o 'time: *\[[^]]*\]' | head -1 |
    awk '{ v = $4; u = $5; if (u == "s") v *= 1000; if (u == "µs") v /= 1000; print v }'
}
n=$(median_ms "$native" 'pipeline/10min_1kHz')
w=$(median_ms "$wasm" 'pipeline/10min_1kHz (wasm)')
inc=$(median_ms "$native" 'window/incremental/200')
naive=$(median_ms "$native" 'window/naive/200')
echo
echo "pipeline native: $n ms, wasm (headless Chromium): $w ms, wasm/native: $(awk -v a="$w" -v b="$n" 'BEGIN { printf "%.2f", a / b }')"
echo "pipeline native throughput: $(awk -v t="$n" 'BEGIN { printf "%.2f", 2.4 / (t / 1000) }') M wheel-samples/s"
for threads in 1 2; do
  t=$(median_ms "$native" "pipeline/10min_1kHz_by_wheel/$threads")
  echo "  one wheel after another on $threads thread(s), as the CLI's plot and report run: $t ms, $(awk -v t="$t" 'BEGIN { printf "%.2f", 2.4 / (t / 1000) }') M wheel-samples/s"
done
echo "window: incremental $inc ms, naive $naive ms, naive/incremental: $(awk -v a="$naive" -v b="$inc" 'BEGIN { printf "%.0f", a / b }')"
mb=$(sed 's/\x1b\[[0-9;]*m//g' "$csv_wasm" | grep -o 'input: [0-9]*' | awk '{ print $2 / 1e6 }')
cn=$(median_ms "$csv_native" 'csv/read_csv/100MB')
cw=$(median_ms "$csv_wasm" 'csv/read_csv/100MB (wasm)')
ln=$(median_ms "$csv_native" 'csv/load_log/100MB')
echo "read_csv of $mb MB: native $cn ms ($(awk -v m="$mb" -v t="$cn" 'BEGIN { printf "%.0f", m / (t / 1000) }') MB/s), wasm $cw ms ($(awk -v m="$mb" -v t="$cw" 'BEGIN { printf "%.0f", m / (t / 1000) }') MB/s), wasm/native $(awk -v a="$cw" -v b="$cn" 'BEGIN { printf "%.2f", a / b }'); load_log native $ln ms"
for kind in plain dz; do
  bytes=$(sed 's/\x1b\[[0-9;]*m//g' "$mdf_wasm" | grep -o "input $kind: [0-9]*" | awk '{ print $3 / 1e6 }')
  mn=$(median_ms "$mdf_native" "mdf/read/$kind/")
  mw=$(median_ms "$mdf_wasm" "mdf/read/$kind (wasm)")
  echo "MDF4 read ($kind, $bytes MB of file): native $mn ms ($(awk -v m="$bytes" -v t="$mn" 'BEGIN { printf "%.0f", m / (t / 1000) }') MB/s), wasm $mw ms, wasm/native $(awk -v a="$mw" -v b="$mn" 'BEGIN { printf "%.2f", a / b }')"
done
echo "DBC decode of 1M frames: $(median_ms "$can" 'dbc/decode/1M frames') ms"
echo "plot redraw after a zoom (wasm): 10k samples $(median_ms "$redraw" 'redraw 10k samples') ms, 1M samples $(median_ms "$redraw" 'redraw 1M samples') ms"
echo "one wheel's block indexes, 600k samples (wasm): $(median_ms "$redraw" 'block indexes of one wheel') ms, one-pass reference $(median_ms "$redraw" 'block indexes one pass') ms; its metrics $(median_ms "$redraw" 'metrics of one wheel') ms"
echo "a re-run, per wheel, 600k samples (wasm): the worker's run $(median_ms "$worker" "worker/one wheel's run") ms, the page's decoding of its reply $(median_ms "$worker" 'page/decode one wheel') ms"
echo "simulate, 1 kHz (ms): scenario, native, wasm, wasm/native"
for name in $(cargo run -q --release --locked -p roadid-cli -- simulate --list | awk '{ print $1 }'); do
  a=$(median_ms "$sim_native" "simulate/$name\b")
  b=$(median_ms "$sim_wasm" "simulate/$name (wasm)")
  echo "  $name, $a, $b, $(awk -v a="$b" -v b="$a" 'BEGIN { printf "%.2f", a / b }')"
done
echo
echo "the workbench's main thread in Chromium (release build):"
trunk build --release
(cd tests/e2e && npm ci --silent --no-audit --no-fund >/dev/null 2>&1 || true; node measure-main-thread.mjs)
echo
echo "a 1 GB, 500-channel MDF4 file opened in the workbench (the channels the mapping uses):"
(cd tests/e2e && node measure-big-file.mjs)
echo
echo "sweep throughput, natively and in Chromium's Web Workers:"
cargo build --release --locked -p roadid-cli
(cd tests/e2e && node measure-sweep.mjs)
echo
echo "end to end on a 10-minute, 1 kHz, four-wheel log, each a cold process, side by side:"
long=$(mktemp -d)
cargo bench -p roadid-results --bench csv_write --locked -- --warm-up-time 1 --measurement-time 3 | tee "$long/csv_write"
echo "CSV writer, 240k wheel-rows: default $(median_ms "$long/csv_write" 'csv/write/default') ms, full $(median_ms "$long/csv_write" 'csv/write/full') ms, a String per field (the former writer) $(median_ms "$long/csv_write" 'csv/write/format_per_field') ms"
trap 'rm -f "$native" "$wasm" "$sim_native" "$sim_wasm" "$csv_native" "$csv_wasm" "$mdf_native" "$mdf_wasm" "$can" "$redraw" "$worker"; rm -rf "$long"' EXIT
target/release/roadid simulate paper-joint-braking --out "$long/jb.csv"
python3 scripts/bench/long_log.py "$long/jb.csv" "$long/long.csv"
target/release/roadid config default >"$long/config.json"
# numpy for the reference, in the tests' venv (the system's python3 may have none).
bash scripts/setup-python.sh >/dev/null
# The wall seconds of one run of a command; a run that fails stops the benchmark (a
# command substitution does not inherit `set -e`, and a failure's time is no figure).
seconds() {
  local start end
  start=$(date +%s.%N)
  if ! "$@" >/dev/null 2>&1; then
    echo "bench.sh: failed: $*" >&2
    kill -TERM $$
    exit 1
  fi
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }'
}
size_mb() { awk -v b="$(stat -c %s "$1")" 'BEGIN { printf "%.1f", b / 1e6 }'; }
identification=time,wheel,road,mu_max,s_op,confidence,flags
echo "input: $(size_mb "$long/long.csv") MB of CSV, 2.4 M wheel-samples"
for run in 1 2 3; do
  csv=$(seconds target/release/roadid identify "$long/long.csv" --out "$long/out.csv")
  parquet=$(seconds target/release/roadid identify "$long/long.csv" --out "$long/out.parquet")
  some=$(seconds target/release/roadid identify "$long/long.csv" --out "$long/some.csv" --columns "$identification")
  numpy=$(seconds .tools/venv/bin/python scripts/bench/paper_numpy.py "$long/long.csv" "$long/config.json" "$long/numpy.csv")
  echo "  run $run: CSV $csv s, Parquet $parquet s ($(awk -v t="$parquet" 'BEGIN { printf "%.2f", 2.4 / t }') M wheel-samples/s), CSV of the identification columns $some s, numpy reference $numpy s; numpy/CSV $(awk -v a="$numpy" -v b="$csv" 'BEGIN { printf "%.1f", a / b }')"
done
target/release/roadid identify "$long/long.csv" --out "$long/some.parquet" --columns "$identification" 2>/dev/null
target/release/roadid identify "$long/long.csv" --out "$long/changes.csv" --changes --precision 3 2>/dev/null
for f in out.csv out.parquet some.csv some.parquet changes.csv; do
  echo "  $f: $(size_mb "$long/$f") MB, $(awk -v a="$(stat -c %s "$long/$f")" -v b="$(stat -c %s "$long/long.csv")" 'BEGIN { printf "%.2f", a / b }') of the input"
done
echo
echo "fleet runs on Dask (roadid.fleet on a LocalCluster; the wheel from scripts/setup-python.sh):"
target/release/roadid simulate paper-braking --rate 1000 --out "$long/short.csv"
.tools/venv/bin/python scripts/bench/fleet_scaling.py "$long/long.csv" "$long/short.csv" "$long/fleet"
