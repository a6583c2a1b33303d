//! MDF4 read rate natively, in MB/s of file: every channel of a 101 MB uncompressed file
//! and of its `##DZ` (transposed deflate) twin, through `roadid_io::mdf::read_groups`.
//! The same input as `mdf_read_wasm.rs`; see `scripts/bench.sh`. Beside it, the same
//! files read channel by channel (`roadid_io::mdf_select`), all channels and two.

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

/// The same files read channel by channel through a `Source` (`roadid_io::mdf_select`):
/// all 20 channels, and 2 of them (what a mapping of a wide file reads).
fn select(c: &mut Criterion) {
    use roadid_io::mdf_select::{Catalogue, Opened};
    for (name, bytes) in [
        ("mdf/select/plain", common::big_mf4()),
        ("mdf/select/dz", common::big_mf4_dz()),
    ] {
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        let all: Vec<String> = (0..20).map(|c| format!("ch{c:02}")).collect();
        for (label, names) in [("20 channels", &all[..]), ("2 channels", &all[..2])] {
            group.bench_function(label, |b| {
                b.iter(|| {
                    let source: &dyn roadid_io::Source = &bytes;
                    let Ok(Opened::Selectable(catalogue)) = Catalogue::open(source, "bench.mf4")
                    else {
                        panic!("the benchmark file is plain")
                    };
                    catalogue.read(source, names).map(|t| t.channels.len())
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, read, select);
criterion_main!(benches);
