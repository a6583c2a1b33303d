//! One wheel's share of a re-run, in headless Chromium, on the 10-minute 1 kHz log:
//! - in the worker: its answer to a `run` (the configuration read, `analyse_wheel`,
//!   `wheel_metrics`) encoded into the reply's column buffers, as the worker posts it,
//!   the buffers coming back as the page returns them;
//! - on the page: decoding that reply, which copies the seven columns in.
//!
//! Four wheels, two per worker on two cores, then the page's decoding, the preview's block
//! indexes and its drawing, are a re-run (issue 6's 200 ms). Run with `scripts/bench.sh`.
#![cfg(target_arch = "wasm32")]

use std::time::Duration;

use roadid_core::{Config, Wheel};
use roadid_web::workers::message::{Reply, Request, Spares};
use roadid_web::workers::worker::Worker;
use wasm_bindgen_test::{wasm_bindgen_bench, wasm_bindgen_test_configure, Criterion};

wasm_bindgen_test_configure!(run_in_browser);

/// The core benchmark's log generator (braking on wet asphalt), shared, not copied.
#[allow(dead_code)]
#[path = "../../crates/core/benches/common/mod.rs"]
mod common;

#[wasm_bindgen_bench]
fn one_wheel_of_a_rerun(c: &mut Criterion) {
    let log = common::synthetic_log(common::LOG_SECONDS, common::LOG_RATE_HZ);
    let samples = log.len();
    let mut worker = Worker::default();
    worker.handle(Request::Log {
        generation: 1,
        log: Box::new(log),
        truth: Box::default(),
    });
    let config_json = roadid_io::write_config(&Config::default());
    let run = || Request::Run {
        job: 1,
        generation: 1,
        wheel: Wheel::FrontLeft,
        config_json: config_json.clone(),
    };
    *c = std::mem::take(c)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    let mut spares = Spares::default();
    c.bench_function("worker/one wheel's run, 600k samples (wasm)", |b| {
        b.iter(|| {
            let reply = worker.handle(run()).expect("a run is answered");
            let out = reply.encode_with(&mut spares);
            spares.reclaim_result(&out.message);
            out.transfer.length()
        })
    });
    let reply = worker.handle(run()).expect("a run is answered");
    let out = reply.encode_with(&mut spares);
    c.bench_function("page/decode one wheel's result, 600k samples (wasm)", |b| {
        b.iter(|| match Reply::decode(&out.message) {
            Ok(Reply::Result { series, .. }) => series.slip.len(),
            _ => 0,
        })
    });
    assert!(matches!(
        Reply::decode(&out.message),
        Ok(Reply::Result { series, .. }) if series.slip.len() == samples
    ));
}
