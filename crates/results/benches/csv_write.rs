//! CSV output of an identification, beside the way the CLI wrote it before this crate.
//!
//! - `csv/write/default`: 60 s of the simulator's joint braking at 1 kHz (240 k
//!   wheel-rows), every column at six significant digits, into a buffer.
//! - `csv/write/full`: the same at full (round-trip) precision.
//! - `csv/write/format_per_field`: the former writer, one `format!` `String` per field
//!   and `{x}` shortest formatting, as the reference the ratio is taken against.
//!
//! Throughput is in wheel-rows; each benchmark also prints its output's size.

use std::io::Write;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use roadid_core::{identify_log, Config, Wheel, WheelEstimate};
use roadid_results::{CsvRows, OutputOptions, Precision};

fn estimates() -> (Vec<f64>, Vec<[WheelEstimate; 4]>, Vec<String>) {
    let config = Config::default();
    let mut time = Vec::new();
    let mut rows = Vec::new();
    for seed in 1..=6 {
        let scenario = roadid_sim::scenario("paper-joint-braking").expect("a scenario");
        let options = roadid_sim::SimOptions {
            seed,
            rate_hz: 1000.0,
        };
        let sim = roadid_sim::simulate(&scenario, options);
        let offset = time.last().copied().unwrap_or(0.0);
        identify_log(&sim.log, &config, |i, e| {
            time.push(offset + sim.log.time_s[i]);
            rows.push(*e);
        })
        .expect("the default configuration is valid");
    }
    let roads = config.roads.iter().map(|r| r.name.clone()).collect();
    (time, rows, roads)
}

fn write_rows(
    options: &OutputOptions,
    time: &[f64],
    rows: &[[WheelEstimate; 4]],
    roads: &[String],
) -> Vec<u8> {
    let mut out = Vec::with_capacity(64 << 20);
    let mut csv = CsvRows::new(options.clone(), roads, rows.len());
    csv.header(&mut out);
    for (i, (t, e)) in time.iter().zip(rows).enumerate() {
        csv.sample(&mut out, i, *t, e);
    }
    out
}

/// The writer `roadid identify` used before: a `String` per field.
fn format_per_field(time: &[f64], rows: &[[WheelEstimate; 4]], roads: &[String]) -> Vec<u8> {
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    let mut out = Vec::with_capacity(64 << 20);
    for (t, e4) in time.iter().zip(rows) {
        for (wheel, e) in Wheel::ALL.iter().zip(e4) {
            let id = e.identification;
            let flags: Vec<&str> = e.flags.names().collect();
            let _ = writeln!(
                out,
                "{t},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                wheel.code(),
                opt(e.slip),
                opt(e.mu),
                opt(e.fx_n),
                opt(e.fz_n),
                id.map_or("", |d| roads[d.road].as_str()),
                opt(id.map(|d| d.mu_max)),
                opt(id.map(|d| d.optimal_slip)),
                opt(id.map(|d| d.confidence)),
                opt(id.map(|d| d.mu_max_table)),
                opt(id.map(|d| d.scale)),
                opt(id.map(|d| d.scale_std()).filter(|s| s.is_finite())),
                e.target_slip,
                flags.join("|"),
            );
        }
    }
    out
}

fn csv_write(c: &mut Criterion) {
    let (time, rows, roads) = estimates();
    let default = OutputOptions::default();
    let full = OutputOptions {
        precision: Precision::Full,
        ..OutputOptions::default()
    };
    println!(
        "CSV sizes for {} wheel-rows: default {} bytes, full {} bytes, a String per field {} bytes",
        4 * rows.len(),
        write_rows(&default, &time, &rows, &roads).len(),
        write_rows(&full, &time, &rows, &roads).len(),
        format_per_field(&time, &rows, &roads).len(),
    );
    let mut group = c.benchmark_group("csv/write");
    group.sample_size(10);
    group.throughput(Throughput::Elements(4 * rows.len() as u64));
    group.bench_function("default", |b| {
        b.iter(|| write_rows(&default, &time, &rows, &roads))
    });
    group.bench_function("full", |b| {
        b.iter(|| write_rows(&full, &time, &rows, &roads))
    });
    group.bench_function("format_per_field", |b| {
        b.iter(|| format_per_field(&time, &rows, &roads))
    });
    group.finish();
}

criterion_group!(benches, csv_write);
criterion_main!(benches);
