//! Throughput of the full pipeline, and the incremental window beside the naive one.
//!
//! - `pipeline/10min_1kHz`: a 10-minute, 1 kHz, four-wheel log (2.4 M wheel-samples),
//!   0.2 s window, default configuration, through `identify_log` (one thread).
//!   Throughput is in wheel-samples.
//! - `pipeline/10min_1kHz_torque_at_start`: the same with `adapt_torque_timing` off
//!   (Eq. (4)'s torque at the interval's start): what the torque's timing costs.
//! - `pipeline/10min_1kHz_by_wheel/{1,N}`: the same through `identify_wheels` (each wheel
//!   its own sink) on one thread and on one per core, up to four.
//! - `window/incremental` vs `window/naive`: the same 0.2 s window of samples scored
//!   against the six roads per new sample, by running sums and by recomputing Eq. (14).
//! - `fusion/speed_timing/10min_1kHz`: the reader's check of that log's vehicle speed
//!   against its a_x (is it slow or late?), which every log with both measured pays;
//!   `fusion/fuse_speed/10min_1kHz` the fused speed, which a slow or late one pays too.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use roadid_core::window::{brute_force_mse, RecognitionWindow};
use roadid_core::{paper_road_table, Config};

mod common;
use common::{
    assert_identifies, count_identified, count_identified_by_wheel, synthetic_log, LOG_RATE_HZ,
    LOG_SECONDS,
};

fn pipeline(c: &mut Criterion) {
    let log = synthetic_log(LOG_SECONDS, LOG_RATE_HZ);
    let config = Config::default();
    assert_identifies(&log, &config);
    let mut group = c.benchmark_group("pipeline");
    group.sample_size(10);
    group.throughput(Throughput::Elements(4 * log.len() as u64));
    group.bench_function("10min_1kHz", |b| b.iter(|| count_identified(&log, &config)));
    let mut at_start = config.clone();
    at_start.estimator.adapt_torque_timing = false;
    group.bench_function("10min_1kHz_torque_at_start", |b| {
        b.iter(|| count_identified(&log, &at_start))
    });
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    for threads in [1, cores.min(4)] {
        group.bench_function(BenchmarkId::new("10min_1kHz_by_wheel", threads), |b| {
            b.iter(|| count_identified_by_wheel(threads, &log, &config))
        });
    }
    group.finish();
}

fn window(c: &mut Criterion) {
    let roads = paper_road_table();
    let samples: Vec<(f64, f64)> = (0..5000)
        .map(|i| {
            (
                0.02 + 0.15 * ((i as f64) * 0.37).sin().abs(),
                0.9 + 0.1 * (i as f64 * 0.11).cos(),
            )
        })
        .collect();
    let window_len = 200; // 0.2 s at 1 kHz
    let mut group = c.benchmark_group("window");
    group.throughput(Throughput::Elements(samples.len() as u64));
    group.bench_function(BenchmarkId::new("incremental", window_len), |b| {
        b.iter(|| {
            let mut w = RecognitionWindow::new(&roads, 0.2);
            let mut acc = 0.0;
            for (i, &(s, mu)) in samples.iter().enumerate() {
                w.push(i as f64 * 1e-3, s, mu);
                acc += w.fit().map_or(0.0, |f| f.best_mse);
            }
            acc
        })
    });
    group.bench_function(BenchmarkId::new("naive", window_len), |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..samples.len() {
                let from = (i + 1).saturating_sub(window_len);
                let mse = brute_force_mse(&samples[from..=i], &roads);
                acc += mse.iter().cloned().fold(f64::INFINITY, f64::min);
            }
            acc
        })
    });
    group.finish();
}

fn fusion(c: &mut Criterion) {
    let log = synthetic_log(LOG_SECONDS, LOG_RATE_HZ);
    let (t, v, a) = (
        &log.time_s,
        &log.vehicle_speed_m_s,
        &log.longitudinal_accel_m_s2,
    );
    let mut group = c.benchmark_group("fusion");
    group.sample_size(10);
    group.throughput(Throughput::Elements(log.len() as u64));
    group.bench_function("speed_timing/10min_1kHz", |b| {
        b.iter(|| roadid_core::fusion::speed_timing(t, v, a))
    });
    let timing = roadid_core::fusion::speed_timing(t, v, a);
    group.bench_function("fuse_speed/10min_1kHz", |b| {
        b.iter(|| roadid_core::fusion::fuse_speed(t, v, a, &timing))
    });
    group.finish();
}

criterion_group!(benches, pipeline, window, fusion);
criterion_main!(benches);
