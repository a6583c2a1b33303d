#![cfg(not(target_arch = "wasm32"))]
//! Channels read one by one through a [`Source`] ([`roadid_io::mdf_select`]) against the
//! whole file read by [`roadid_io::mdf::read_mdf`]: the same table, value for value (NaN
//! as NaN), for every plain file of the repository's fixtures and of the real corpus
//! (`../shared/mdf-corpus/`), with all channels chosen and with every other one.

use std::path::PathBuf;

use roadid_core::Config;
use roadid_io::mdf_select::{Catalogue, Opened};
use roadid_io::mdf_write::{write_mf4, Column, ColumnGroup};
use roadid_io::{parse_selected, Source, Table, Values};

mod common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn corpus() -> PathBuf {
    std::env::var_os("ROADID_MDF_CORPUS")
        .map_or_else(|| root().join("../shared/mdf-corpus"), PathBuf::from)
}

/// Whether two channel values are the same, NaN equal to NaN.
fn same(a: &Values, b: &Values) -> bool {
    match (a, b) {
        (Values::Number(x), Values::Number(y)) => {
            x.len() == y.len()
                && x.iter()
                    .zip(y)
                    .all(|(p, q)| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan()))
        }
        (x, y) => x == y,
    }
}

/// The whole table restricted to the channels `chosen` names, the time base kept.
fn restricted(whole: &Table, chosen: &[String]) -> Vec<(String, Values)> {
    (whole.channels.iter().enumerate())
        .filter(|(i, c)| *i == 0 || chosen.contains(&c.name))
        .map(|(_, c)| (c.name.clone(), c.values.clone()))
        .collect()
}

/// Reads `bytes` both ways and compares; `None` when the file is not plain (the reason).
fn compare(bytes: &[u8], name: &str) -> Result<usize, &'static str> {
    let source: &dyn Source = &bytes;
    let catalogue = match Catalogue::open(source, name).unwrap() {
        Opened::Selectable(c) => c,
        Opened::Whole(why) => return Err(why),
        Opened::Other => return Err("not a finalised MDF 4 file"),
    };
    let whole = roadid_io::mdf::read_mdf(bytes.to_vec(), name, &[]).unwrap();
    let stub = catalogue.stub();
    let stub_names: Vec<&str> = stub.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        stub_names,
        whole.names(),
        "{name}: the catalogue's channels"
    );
    let units: Vec<&str> = stub.channels.iter().map(|c| c.unit.as_str()).collect();
    let whole_units: Vec<&str> = whole.channels.iter().map(|c| c.unit.as_str()).collect();
    assert_eq!(units, whole_units, "{name}: units");
    let all: Vec<String> = (stub_names[1..].iter())
        .map(|s| s.to_string())
        .filter(|s| catalogue.unreadable(std::slice::from_ref(s)).is_none())
        .collect();
    let every_other: Vec<String> = all.iter().step_by(2).cloned().collect();
    for chosen in [all.clone(), every_other] {
        let read = catalogue.read(source, &chosen).unwrap();
        let got: Vec<(String, Values)> = (read.channels.iter())
            .map(|c| (c.name.clone(), c.values.clone()))
            .collect();
        let want = restricted(&whole, &chosen);
        assert_eq!(got.len(), want.len(), "{name}: channels read");
        for ((gn, gv), (wn, wv)) in got.iter().zip(&want) {
            assert_eq!(gn, wn, "{name}");
            assert!(same(gv, wv), "{name}: channel {gn} differs");
        }
        let unread: Vec<&str> = read.unread.iter().map(|c| c.name.as_str()).collect();
        let want_unread: Vec<&str> = (stub_names[1..].iter().copied())
            .filter(|n| !chosen.iter().any(|c| c == n))
            .collect();
        assert_eq!(unread, want_unread, "{name}: the channels left unread");
        assert_eq!(
            read.names(),
            whole.names(),
            "{name}: every channel, in the file's order"
        );
    }
    Ok(all.len())
}

#[test]
fn the_fixtures_read_channel_by_channel_as_whole() {
    // Plain, split over a data list, compressed, linear conversions, two rates.
    for name in [
        "braking.mf4",
        "braking-dl.mf4",
        "braking-dz.mf4",
        "braking-linear.mf4",
        "braking-multirate.mf4",
    ] {
        let bytes = std::fs::read(root().join("tests/fixtures/mdf").join(name)).unwrap();
        let channels = compare(&bytes, name).unwrap_or_else(|why| panic!("{name}: {why}"));
        assert!(channels >= 10, "{name}: {channels} channels");
    }
    // Not plain: read whole by the caller, said why.
    let unsorted = std::fs::read(root().join("tests/fixtures/mdf/unsorted.mf4")).unwrap();
    assert!(compare(&unsorted, "unsorted.mf4")
        .unwrap_err()
        .contains("unsorted"));
}

#[test]
fn the_real_files_that_are_plain_read_as_whole() {
    let dir = corpus().join("files");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        assert!(
            std::env::var_os("ROADID_SKIP_CORPUS").is_some(),
            "{}: no corpus",
            dir.display()
        );
        return;
    };
    let mut plain = Vec::new();
    for entry in entries {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let bytes = std::fs::read(&path).unwrap();
        if roadid_io::mdf::read_mdf(bytes.clone(), &name, &[]).is_err() {
            continue; // refused whole; corpus.rs says how
        }
        match compare(&bytes, &name) {
            Ok(n) => plain.push(format!("{name} ({n} channels)")),
            Err(why) => eprintln!("{name}: read whole, {why}"),
        }
    }
    eprintln!("read channel by channel as whole: {plain:#?}");
    // asammdf's own files, the decoded CANedge log and five more are plain.
    assert!(plain.len() >= 8, "{plain:?}");
}

/// The braking fixture's table, and its channels after the time as writer columns.
fn braking_columns() -> (Table, Vec<Column>) {
    let table = roadid_io::parse_log(fixture("braking.mf4"), "braking.mf4", &[])
        .unwrap()
        .table;
    let columns = (table.channels[1..].iter())
        .map(|c| Column {
            name: c.name.clone(),
            unit: c.unit.clone(),
            values: c.numbers().unwrap().to_vec(),
            ..Column::default()
        })
        .collect();
    (table, columns)
}

#[test]
fn a_mapping_reads_only_its_channels() {
    // The fixture's channels and twenty more, none of which the estimator reads.
    let (table, mut columns) = braking_columns();
    let rows = table.rows();
    columns.extend((0..20).map(|k| Column {
        name: format!("Extra_{k}"),
        unit: "bar".into(),
        values: (0..rows).map(|i| (i * k) as f64).collect(),
        ..Column::default()
    }));
    let bytes = write_mf4(&[ColumnGroup {
        name: "measurement".into(),
        time_s: table.channels[0].numbers().unwrap().to_vec(),
        columns,
    }]);
    let source: &dyn Source = &bytes;
    let config = Config::default();
    let parsed = parse_selected(source, "braking.mf4", &config, &[], 0).unwrap();
    let whole = roadid_io::parse_log(bytes.clone(), "braking.mf4", &[]).unwrap();
    // The estimator's signals and the truth columns are read; the rest is listed.
    let read: Vec<&str> = parsed
        .table
        .channels
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(read.len(), table.channels.len(), "{read:?}");
    let unread: Vec<&str> = parsed
        .table
        .unread
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(unread.len(), 20);
    assert!(unread.iter().all(|n| n.starts_with("Extra_")), "{unread:?}");
    assert_eq!(
        parsed.table.names(),
        whole.table.names(),
        "the file's order"
    );
    // And the log mapped from it is the whole file's.
    let a = roadid_io::log_from_table(&parsed.table, &[], "braking.mf4", &config).unwrap();
    let b = roadid_io::log_from_table(&whole.table, &[], "braking.mf4", &config).unwrap();
    assert_eq!(a.log, b.log);
    assert_eq!(a.truth, b.truth);
    assert_eq!(a.signals, b.signals);
    assert_eq!(a.summary.channels, b.summary.channels);
    // Under the threshold the file is read whole.
    let small = parse_selected(source, "braking.mf4", &config, &[], u64::MAX).unwrap();
    assert_eq!(small, whole);
}

/// A block of `kind` holding `links` and `data`, appended to `file` (8-byte aligned); its
/// address.
fn append(file: &mut Vec<u8>, kind: &[u8; 4], links: &[u64], data: &[u8]) -> u64 {
    file.resize(file.len().div_ceil(8) * 8, 0);
    let at = file.len() as u64;
    file.extend_from_slice(kind);
    file.extend_from_slice(&[0; 4]);
    file.extend_from_slice(&((24 + 8 * links.len() + data.len()) as u64).to_le_bytes());
    file.extend_from_slice(&(links.len() as u64).to_le_bytes());
    links
        .iter()
        .for_each(|l| file.extend_from_slice(&l.to_le_bytes()));
    file.extend_from_slice(data);
    at
}

fn u64_at(bytes: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap())
}

/// `file` (one data group, one `##DT`) with its records cut into pieces of `piece` bytes,
/// so that records straddle pieces, listed by one `##DL`: each piece a `##DT`, or, with
/// `record` given, a `##DZ` of the records transposed (`record` bytes a record).
fn split(mut file: Vec<u8>, piece: usize, record: Option<usize>) -> Vec<u8> {
    let dg = u64_at(&file, 64 + 24) as usize;
    let dt = u64_at(&file, dg + 24 + 16) as usize;
    let records = file[dt + 24..dt + u64_at(&file, dt + 8) as usize].to_vec();
    let mut pieces = Vec::new();
    for chunk in records.chunks(piece) {
        let at = match record {
            None => append(&mut file, b"##DT", &[], chunk),
            Some(columns) => {
                let rows = chunk.len() / columns;
                let mut transposed: Vec<u8> = (0..columns)
                    .flat_map(|c| (0..rows).map(move |r| (r, c)))
                    .map(|(r, c)| chunk[r * columns + c])
                    .collect();
                transposed.extend_from_slice(&chunk[rows * columns..]);
                let zipped = miniz_oxide::deflate::compress_to_vec_zlib(&transposed, 6);
                let mut data = b"DT".to_vec();
                data.extend([1, 0]);
                data.extend((columns as u32).to_le_bytes());
                data.extend((chunk.len() as u64).to_le_bytes());
                data.extend((zipped.len() as u64).to_le_bytes());
                data.extend(zipped);
                append(&mut file, b"##DZ", &[], &data)
            }
        };
        pieces.push(at);
    }
    let mut links = vec![0];
    links.extend(&pieces);
    let mut data = vec![0u8; 8];
    data[4..8].copy_from_slice(&(pieces.len() as u32).to_le_bytes());
    let dl = append(&mut file, b"##DL", &links, &data);
    file[dg + 24 + 16..dg + 24 + 24].copy_from_slice(&dl.to_le_bytes());
    file
}

#[test]
fn records_straddling_pieces_plain_or_compressed_read_as_whole() {
    let (table, columns) = braking_columns();
    let record = 8 * table.channels.len();
    let file = write_mf4(&[ColumnGroup {
        name: "measurement".into(),
        time_s: table.channels[0].numbers().unwrap().to_vec(),
        columns,
    }]);
    // 1000 bytes a piece: no record of 96 bytes ends on a piece's end but every 12th.
    for (bytes, what) in [
        (split(file.clone(), 1000, None), "plain pieces"),
        (
            split(file.clone(), 1000, Some(record)),
            "transposed ##DZ pieces",
        ),
    ] {
        let n = compare(&bytes, what).unwrap_or_else(|why| panic!("{what}: {why}"));
        assert_eq!(n, table.channels.len() - 1, "{what}");
        // And what was split is what was written.
        let whole = roadid_io::mdf::read_mdf(bytes, what, &[]).unwrap();
        assert_eq!(whole.channels, table.channels, "{what}");
    }
}

/// A file as big as `size` claims, of which `bytes` are the start: what a reader sees of a
/// 1 GB file without 1 GB here. Reads past `bytes` fail, as they would on a file cut short.
struct Claimed {
    bytes: Vec<u8>,
    size: u64,
}

impl Source for Claimed {
    fn size(&self) -> u64 {
        self.size
    }

    fn read_at(&self, at: u64, len: usize) -> Result<Vec<u8>, roadid_io::SourceError> {
        self.bytes
            .as_slice()
            .read_at(at, len)
            .map_err(|_| self.error(at, len))
    }
}

fn fixture(name: &str) -> Vec<u8> {
    std::fs::read(root().join("tests/fixtures/mdf").join(name)).unwrap()
}

#[test]
fn a_big_file_that_cannot_be_read_channel_by_channel_says_why() {
    let config = Config::default();
    let size = roadid_io::MAX_LOG_BYTES + 1;
    // Unsorted records: not plain, and too big to read whole.
    let unsorted = Claimed {
        bytes: fixture("unsorted.mf4"),
        size,
    };
    let e = parse_selected(&unsorted, "big.mf4", &config, &[], 0).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("read channel by channel, and this one cannot be")
            && text.contains("unsorted"),
        "{text}"
    );
    // A CSV that big is refused by the size limit, before it is read.
    let csv = Claimed {
        bytes: b"time,vx\n".repeat(20),
        size,
    };
    let e = parse_selected(&csv, "big.csv", &config, &[], 0).unwrap_err();
    assert!(matches!(e, roadid_io::LogError::TooLarge { .. }), "{e}");
}

#[test]
fn a_file_cut_short_is_an_error_that_says_where() {
    let bytes = fixture("braking.mf4");
    // The data block claims its length; the file ends half way through it.
    let cut = Claimed {
        size: bytes.len() as u64,
        bytes: bytes[..bytes.len() - 20_000].to_vec(),
    };
    let e = parse_selected(&cut, "cut.mf4", &Config::default(), &[], 0).unwrap_err();
    let text = e.to_string();
    let says_where = text.contains("could not read") || text.contains("not a block inside");
    assert!(
        text.contains("cut.mf4") && says_where && text.contains(" 0x"),
        "{text}"
    );
    // A channel group counting more records than its data holds.
    let mut more = bytes.clone();
    let dg = u64_at(&more, 64 + 24) as usize;
    let cg = u64_at(&more, dg + 24 + 8) as usize;
    let cycles = cg + 24 + 8 * u64_at(&more, cg + 16) as usize + 8;
    let claimed = u64_at(&more, cycles) + 10;
    more[cycles..cycles + 8].copy_from_slice(&claimed.to_le_bytes());
    let source: &dyn Source = &more;
    let e = parse_selected(source, "more.mf4", &Config::default(), &[], 0).unwrap_err();
    assert!(
        e.to_string().contains(&format!(
            "counts {claimed} records; its data holds {}",
            claimed - 10
        )),
        "{e}"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(common::fuzz_cases()))]
    /// Random damage anywhere in a plain file, whole, in a data list or compressed, read
    /// channel by channel: an error, or a log whose results can be trusted; never a panic.
    #[test]
    fn damaged_files_read_channel_by_channel_never_panic(
        kind in 0usize..3,
        at in 0usize..65_000,
        len in 1usize..64,
        fill in proptest::num::u8::ANY,
    ) {
        let mut bytes = fixture(["braking.mf4", "braking-dl.mf4", "braking-dz.mf4"][kind]);
        let end = (at + len).min(bytes.len());
        let start = at.min(end);
        bytes[start..end].iter_mut().for_each(|b| *b = fill);
        let source: &dyn Source = &bytes;
        let config = Config::default();
        if let Ok(parsed) = parse_selected(source, "damaged.mf4", &config, &[], 0) {
            if let Ok(loaded) = roadid_io::log_from_table(&parsed.table, &[], "damaged.mf4", &config) {
                common::assert_trustworthy(&loaded);
            }
        }
    }
}
