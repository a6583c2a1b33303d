//! MDF4 read rate in wasm, in headless Chromium: the same inputs and calls as
//! `mdf_read.rs`. Run with `scripts/bench.sh`. Native builds compile this file to nothing.
#![cfg(target_arch = "wasm32")]

use std::time::Duration;

use wasm_bindgen_test::{wasm_bindgen_bench, wasm_bindgen_test_configure, Criterion};

#[path = "common/mdf.rs"]
mod common;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_bench]
fn read_mdf(c: &mut Criterion) {
    *c = std::mem::take(c)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(15));
    for (name, bytes) in [("plain", common::big_mf4()), ("dz", common::big_mf4_dz())] {
        wasm_bindgen_test::console_log!("input {name}: {} bytes", bytes.len());
        c.bench_function(&format!("mdf/read/{name} (wasm)"), |b| {
            b.iter(|| roadid_io::mdf::read_groups(bytes.clone(), "bench.mf4", &[]).map(|g| g.len()))
        });
    }
}
