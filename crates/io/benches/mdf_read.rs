//! MDF4 read rate natively, in MB/s of file: every channel of a 101 MB uncompressed file
//! and of its `##DZ` (transposed deflate) twin, through `roadid_io::mdf::read_groups`.
//! The same input as `mdf_read_wasm.rs`; see `scripts/bench.sh`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

#[path = "common/mdf.rs"]
mod common;

fn read(c: &mut Criterion) {
    for (name, bytes) in [
        ("mdf/read/plain", common::big_mf4()),
        ("mdf/read/dz", common::big_mf4_dz()),
    ] {
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_function(format!("{} MB", bytes.len() / 1_000_000), |b| {
            b.iter(|| roadid_io::mdf::read_groups(bytes.clone(), "bench.mf4", &[]).map(|g| g.len()))
        });
        group.finish();
    }
}

criterion_group!(benches, read);
criterion_main!(benches);
