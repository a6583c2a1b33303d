//! The full pipeline in wasm, in headless Chromium: the same log and the same code as
//! `pipeline/10min_1kHz` in `pipeline.rs`, so the two times give the wasm/native ratio.
//!
//! Run with `scripts/bench.sh` (or `cargo bench -p roadid-core --bench pipeline_wasm
//! --target wasm32-unknown-unknown`). Native builds compile this file to nothing.
#![cfg(target_arch = "wasm32")]

use std::time::Duration;

use roadid_core::Config;
use wasm_bindgen_test::{wasm_bindgen_bench, wasm_bindgen_test_configure, Criterion};

mod common;
use common::{assert_identifies, count_identified, synthetic_log, LOG_RATE_HZ, LOG_SECONDS};

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_bench]
fn pipeline_10min_1khz(c: &mut Criterion) {
    let log = synthetic_log(LOG_SECONDS, LOG_RATE_HZ);
    let config = Config::default();
    assert_identifies(&log, &config);
    *c = std::mem::take(c)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    c.bench_function("pipeline/10min_1kHz (wasm)", |b| {
        b.iter(|| count_identified(&log, &config))
    });
}
