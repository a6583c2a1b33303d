#![cfg(not(target_arch = "wasm32"))]
//! MDF4 logs written by independent writers (`scripts/make-mdf-fixtures.py`: asammdf, and
//! a block-by-block writer for the unsorted file, checked by asammdf), against their CSV
//! twin `assets/logs/paper-braking.csv`.

use std::path::PathBuf;

use roadid_core::{identify_log, Config};
use roadid_io::{load_log, LoadedLog, LogError, Origin};

mod common;

fn path(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(relative)
}

fn fixture(name: &str) -> Vec<u8> {
    std::fs::read(path(&format!("tests/fixtures/mdf/{name}"))).expect("fixture present")
}

fn load(name: &str) -> Result<LoadedLog, LogError> {
    load_log(fixture(name), name, &Config::default())
}

fn twin() -> LoadedLog {
    let bytes = std::fs::read(path("assets/logs/paper-braking.csv")).unwrap();
    load_log(bytes, "paper-braking.csv", &Config::default()).unwrap()
}

fn close(a: &[f64], b: &[f64], tolerance: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tolerance * (1.0 + y.abs()))
}

/// (road, μmax) of the front-left wheel at every sample.
fn identification(loaded: &LoadedLog) -> Vec<Option<(usize, f64)>> {
    let mut out = Vec::new();
    identify_log(&loaded.log, &Config::default(), |_, e| {
        out.push(e[0].identification.map(|id| (id.road, id.mu_max)))
    })
    .unwrap();
    out
}

/// Plain, split over a data list, and compressed (`##DZ`, asammdf's `compression=1`).
#[test]
fn sorted_dl_split_and_linear_files_read_as_their_csv_twin() {
    let twin = twin();
    for name in ["braking.mf4", "braking-dl.mf4", "braking-dz.mf4"] {
        let mdf = load(name).unwrap();
        let (a, b) = (&mdf.log, &twin.log);
        assert!(close(&a.time_s, &b.time_s, 1e-12), "{name}: time");
        assert!(
            close(&a.vehicle_speed_m_s, &b.vehicle_speed_m_s, 1e-12),
            "{name}: vx from km/h"
        );
        for w in 0..4 {
            assert!(
                close(&a.wheel_speed_rad_s[w], &b.wheel_speed_rad_s[w], 1e-12),
                "{name}: wheel {w} from rpm"
            );
            assert!(
                close(&a.wheel_torque_nm[w], &b.wheel_torque_nm[w], 1e-12),
                "{name}: torque {w}"
            );
        }
        assert_eq!(identification(&mdf).len(), identification(&twin).len());
        let (got, want) = (identification(&mdf), identification(&twin));
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_eq!(g.map(|x| x.0), w.map(|x| x.0), "{name}: road at sample {k}");
            assert!(
                g.zip(*w).is_none_or(|(g, w)| (g.1 - w.1).abs() < 1e-9),
                "{name}: μmax at {k}"
            );
        }
    }
    // Raw int32 counts × 0.01 rpm: within the 0.005 rpm rounding of the counts.
    let linear = load("braking-linear.mf4").unwrap();
    let rpm = std::f64::consts::TAU / 60.0;
    for w in 0..4 {
        assert!(close(
            &linear.log.wheel_speed_rad_s[w],
            &twin.log.wheel_speed_rad_s[w],
            0.0051 * rpm
        ));
    }
    let last = |l: &LoadedLog| identification(l).last().copied().flatten().map(|x| x.0);
    assert_eq!(last(&linear), last(&twin));
}

#[test]
fn the_signal_table_names_the_guessed_channels() {
    let mdf = load("braking.mf4").unwrap();
    let origin = |signal: &str| {
        mdf.signals
            .iter()
            .find(|s| s.signal == signal)
            .map(|s| s.origin.clone())
            .unwrap()
    };
    assert_eq!(
        origin("omega_fl"),
        Origin::Measured {
            channel: "WhlSpdFL".into(),
            unit: "rpm".into(),
            guessed: true
        }
    );
    assert_eq!(
        origin("vx").to_string(),
        "measured: VehSpd [km/h] (guessed)"
    );
    assert!(
        mdf.truth.mu_max[0].is_some(),
        "mu_max_true is read as truth"
    );
}

#[test]
fn unsorted_records_are_sorted_and_the_slower_group_resampled() {
    let twin = twin();
    let mdf = load("unsorted.mf4").unwrap();
    assert!(close(&mdf.log.time_s, &twin.log.time_s, 1e-12));
    assert!(close(
        &mdf.log.wheel_speed_rad_s[1],
        &twin.log.wheel_speed_rad_s[1],
        1e-12
    ));
    // Torques were written at 100 Hz: even samples exact, odd ones halfway between.
    let (got, want) = (&mdf.log.wheel_torque_nm[3], &twin.log.wheel_torque_nm[3]);
    for k in (0..got.len() - 1).step_by(2) {
        assert!((got[k] - want[k]).abs() < 1e-9);
        if k + 2 < want.len() {
            assert!(
                (got[k + 1] - (want[k] + want[k + 2]) / 2.0).abs() < 1e-9,
                "sample {}",
                k + 1
            );
        }
    }
}

#[test]
fn a_slower_channel_group_is_interpolated_onto_the_fastest() {
    let twin = twin();
    let mdf = load("braking-multirate.mf4").unwrap();
    let (got, want) = (
        &mdf.log.longitudinal_accel_m_s2,
        &twin.log.longitudinal_accel_m_s2,
    );
    assert!((got[10] - want[10]).abs() < 1e-12);
    assert!((got[11] - (want[10] + want[12]) / 2.0).abs() < 1e-12);
}

#[test]
fn a_file_without_a_time_master_is_named() {
    let err = load("braking-no-master.mf4").unwrap_err();
    assert_eq!(
        err,
        LogError::NoTimeMaster {
            file: "braking-no-master.mf4".into()
        }
    );
}

#[test]
fn truncated_and_corrupt_files_are_errors() {
    let bytes = fixture("braking.mf4");
    for cut in [8, 64, 200, 1000, bytes.len() / 2, bytes.len() - 8] {
        let result = load_log(bytes[..cut].to_vec(), "cut.mf4", &Config::default());
        assert!(result.is_err(), "truncated at {cut} bytes: read anyway");
    }
    let mut corrupt = bytes.clone();
    for b in &mut corrupt[64..160] {
        *b ^= 0xA5; // the header block's links
    }
    assert!(matches!(
        load_log(corrupt, "bad.mf4", &Config::default()),
        Err(LogError::Mdf { .. })
    ));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(common::fuzz_cases()))]
    /// Random damage anywhere in a real file, sorted or unsorted (which goes through the
    /// column-oriented rewrite): an error or a log, never a panic.
    #[test]
    fn damaged_files_never_panic(
        unsorted in proptest::bool::ANY,
        at in 0usize..65_000,
        len in 1usize..64,
        fill in proptest::num::u8::ANY,
    ) {
        let mut bytes = fixture(if unsorted { "unsorted.mf4" } else { "braking.mf4" });
        let end = (at + len).min(bytes.len());
        let start = at.min(end);
        bytes[start..end].iter_mut().for_each(|b| *b = fill);
        if let Ok(loaded) = load_log(bytes, "damaged.mf4", &Config::default()) {
            common::assert_trustworthy(&loaded);
        }
    }

    /// One byte of a real file flipped anywhere: an error, or a log whose results can be
    /// trusted (flipped samples are screened out, not identified from). The files: plain,
    /// split over a data list, compressed, and unfinalised.
    #[test]
    fn a_flipped_byte_never_gives_untrustworthy_results(
        at in 0usize..65_000,
        mask in 1u8..=255,
        kind in 0usize..4,
    ) {
        let mut bytes = match kind {
            0 => fixture("braking.mf4"),
            1 => fixture("braking-dl.mf4"),
            2 => fixture("braking-dz.mf4"),
            _ => unfinalised(fixture("braking.mf4")),
        };
        let at = at % bytes.len();
        bytes[at] ^= mask;
        if let Ok(loaded) = load_log(bytes, "flipped.mf4", &Config::default()) {
            common::assert_trustworthy(&loaded);
        }
    }

    #[test]
    fn random_bytes_after_the_identifier_never_panic(tail in proptest::collection::vec(proptest::num::u8::ANY, 0..4096)) {
        let mut bytes = b"MDF     4.10    ".to_vec();
        bytes.extend(tail);
        let _ = load_log(bytes, "random.mf4", &Config::default());
    }
}

/// `bytes` (a sorted file with one data block) as a logger leaves it before closing it:
/// `UnFinMF `, the flags for record counts and the last data block's length, both unset.
fn unfinalised(mut bytes: Vec<u8>) -> Vec<u8> {
    let u64_at = |b: &[u8], at: usize| u64::from_le_bytes(b[at..at + 8].try_into().unwrap());
    bytes[..8].copy_from_slice(b"UnFinMF ");
    bytes[60..62].copy_from_slice(&0x05u16.to_le_bytes());
    let group = u64_at(&bytes, 64 + 24) as usize; // the header's first data group
    let (channel_group, data) = (
        u64_at(&bytes, group + 32) as usize,
        u64_at(&bytes, group + 40) as usize,
    );
    let links = u64_at(&bytes, channel_group + 16) as usize;
    let cycles = channel_group + 24 + 8 * links + 8;
    bytes[cycles..cycles + 8].fill(0);
    assert_eq!(&bytes[data..data + 4], b"##DT", "one data block");
    // A logger's data block is the last one, still growing: a copy at the end, with the
    // length of an empty block.
    let block = bytes[data..data + u64_at(&bytes, data + 8) as usize].to_vec();
    bytes.resize(bytes.len().div_ceil(8) * 8, 0);
    let at = bytes.len() as u64;
    bytes.extend(block);
    bytes[group + 40..group + 48].copy_from_slice(&at.to_le_bytes());
    let at = at as usize;
    bytes[at + 8..at + 16].copy_from_slice(&24u64.to_le_bytes());
    bytes
}

/// An unfinalised file (a logger's, not yet closed) is finalised from its data: it reads
/// as the closed file does, and a record cut off by the end of logging is left out.
#[test]
fn an_unfinalised_file_reads_as_the_finalised_one() {
    let closed = load("braking.mf4").unwrap();
    let bytes = unfinalised(fixture("braking.mf4"));
    let open = load_log(bytes.clone(), "unfinalised.mf4", &Config::default()).unwrap();
    assert_eq!(open.log.time_s, closed.log.time_s);
    // The log's summary says so (`roadid inspect`, the page's list under the log).
    let said = open.summary.warnings();
    assert!(said.iter().any(|w| w.contains("unfinalised")), "{said:?}");
    assert!(closed.summary.warnings().is_empty());
    assert_eq!(open.log.wheel_speed_rad_s, closed.log.wheel_speed_rad_s);
    let cut = load_log(
        bytes[..bytes.len() - 3].to_vec(),
        "cut.mf4",
        &Config::default(),
    )
    .unwrap();
    assert_eq!(
        cut.log.time_s[..],
        closed.log.time_s[..closed.log.len() - 1]
    );
}

/// The master channel is the time base by its channel type, whatever its name: renamed
/// to one no guess knows, it is still read as time.
#[test]
fn the_master_channel_is_time_whatever_its_name() {
    let mut bytes = fixture("braking.mf4");
    let name = b"##TX\0\0\0\0\x20\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0time\0";
    let at = (bytes.windows(name.len()).position(|w| w == name)).expect("the master's name");
    bytes[at + 24..at + 28].copy_from_slice(b"Ztq1");
    let renamed = load_log(bytes, "renamed.mf4", &Config::default()).unwrap();
    let time = &renamed.signals[0];
    assert!(time.origin.to_string().contains("Ztq1"), "{}", time.origin);
    assert_eq!(renamed.log.time_s, load("braking.mf4").unwrap().log.time_s);
}

/// Issue 24: a data list that names one data block 50 000 times (0.47 MB) is refused
/// before anything is read, instead of taking gigabytes.
#[test]
fn a_data_list_naming_one_block_many_times_is_refused() {
    let mut bytes = fixture("braking.mf4");
    let u64_at = |b: &[u8], at: usize| u64::from_le_bytes(b[at..at + 8].try_into().unwrap());
    let data_group = u64_at(&bytes, 64 + 24) as usize; // the header's first data group
    let data = u64_at(&bytes, data_group + 24 + 16); // its data link: a ##DT block
    assert_eq!(&bytes[data as usize..data as usize + 4], b"##DT");
    let data_len = u64_at(&bytes, data as usize + 8);
    while bytes.len() % 8 != 0 {
        bytes.push(0);
    }
    let list_at = bytes.len() as u64;
    let n = 50_000u64;
    let links: Vec<u64> = std::iter::once(0).chain((0..n).map(|_| data)).collect();
    let length = 24 + 8 * links.len() as u64 + 16;
    bytes.extend(b"##DL\0\0\0\0");
    bytes.extend(length.to_le_bytes());
    bytes.extend((links.len() as u64).to_le_bytes());
    links.iter().for_each(|l| bytes.extend(l.to_le_bytes()));
    bytes.extend([1, 0, 0, 0]); // equal-length blocks
    bytes.extend((n as u32).to_le_bytes());
    bytes.extend((data_len - 24).to_le_bytes());
    bytes[data_group + 40..data_group + 48].copy_from_slice(&list_at.to_le_bytes());
    match load_log(bytes, "dl.mf4", &Config::default()) {
        Err(LogError::Mdf { message, .. }) => {
            assert!(message.contains("names the data block at"), "{message}")
        }
        other => panic!("{:?}", other.map(|l| l.log.len())),
    }
}

/// Appends an MDF4 block (`id`, `links`, `data`) 8-byte aligned; returns its address.
fn append_block(bytes: &mut Vec<u8>, id: &[u8; 4], links: &[u64], data: &[u8]) -> u64 {
    while bytes.len() % 8 != 0 {
        bytes.push(0);
    }
    let at = bytes.len() as u64;
    let length = 24 + 8 * links.len() + data.len();
    bytes.extend(b"##");
    bytes.extend(&id[2..]);
    bytes.extend([0; 4]);
    bytes.extend((length as u64).to_le_bytes());
    bytes.extend((links.len() as u64).to_le_bytes());
    links.iter().for_each(|l| bytes.extend(l.to_le_bytes()));
    bytes.extend(data);
    at
}

/// `braking.mf4` with its first channel group's second channel given an algebraic
/// conversion of `formula`.
fn with_formula(formula: &str) -> Vec<u8> {
    let mut bytes = fixture("braking.mf4");
    let u64_at = |b: &[u8], at: u64| {
        let at = at as usize;
        u64::from_le_bytes(b[at..at + 8].try_into().unwrap())
    };
    let data_group = u64_at(&bytes, 64 + 24);
    let channel_group = u64_at(&bytes, data_group + 24 + 8);
    let first = u64_at(&bytes, channel_group + 24 + 8);
    let second = u64_at(&bytes, first + 24);
    let mut text = formula.as_bytes().to_vec();
    text.push(0);
    let tx = append_block(&mut bytes, b"##TX", &[], &text);
    // cc_type 3 (algebraic), precision, flags, one reference (the formula), no values,
    // and the physical range.
    let mut cc = vec![3u8, 0, 0, 0, 1, 0, 0, 0];
    cc.extend(0f64.to_le_bytes());
    cc.extend(0f64.to_le_bytes());
    let cc = append_block(&mut bytes, b"##CC", &[0, 0, 0, 0, tx], &cc);
    let link = (second + 24 + 8 * 4) as usize; // a channel's conversion link
    bytes[link..link + 8].copy_from_slice(&cc.to_le_bytes());
    bytes
}

/// Issue 24: an algebraic conversion is applied as written, and one that does not
/// parse is an error naming the channel, never raw values read as physical ones.
#[test]
fn a_conversion_formula_is_applied_or_refused_by_name() {
    let parsed = roadid_io::parse_log(with_formula("X * 2 + 1"), "f.mf4", &[]).unwrap();
    let raw = roadid_io::parse_log(fixture("braking.mf4"), "plain.mf4", &[]).unwrap();
    let (converted, original) = (&parsed.table.channels[1], &raw.table.channels[1]);
    assert_eq!(converted.name, original.name);
    let (got, want) = (converted.numbers().unwrap(), original.numbers().unwrap());
    for (g, w) in got.iter().zip(want) {
        assert_eq!(*g, w * 2.0 + 1.0);
    }
    match roadid_io::parse_log(with_formula("X * / 2"), "bad.mf4", &[]) {
        Err(LogError::MdfFormula {
            channel, formula, ..
        }) => {
            assert_eq!(channel, original.name);
            assert_eq!(formula, "X * / 2");
        }
        other => panic!("{:?}", other.map(|p| p.table.channels.len())),
    }
}

/// A small MDF 3.20 file written here block by block from the format's description: one
/// channel group of three records, a time master (float64, ns with a linear conversion
/// of 1e-9) and a 12-bit count at bit 68 with the conversion `conversion` (type,
/// parameters).
fn mdf3_file(conversion: (u16, &[f64])) -> Vec<u8> {
    let mut b = vec![0u8; 64];
    b[..8].copy_from_slice(b"MDF     ");
    b[8..16].copy_from_slice(b"3.20    ");
    b[28..30].copy_from_slice(&320u16.to_le_bytes());
    let put_u16 = |b: &mut Vec<u8>, v: u16| b.extend(v.to_le_bytes());
    let put_u32 = |b: &mut Vec<u8>, v: usize| b.extend((v as u32).to_le_bytes());
    // HD at 64: first DG at 300.
    b.extend(b"HD");
    put_u16(&mut b, 208);
    put_u32(&mut b, 300);
    b.resize(300, 0);
    // DG at 300: no next, CG at 400, data at 1000, one group, no record ids.
    b.extend(b"DG");
    put_u16(&mut b, 28);
    for v in [0, 400, 0, 1000] {
        put_u32(&mut b, v);
    }
    put_u16(&mut b, 1);
    put_u16(&mut b, 0);
    b.resize(400, 0);
    // CG at 400: first CN at 450, 2 channels, 10-byte records, 3 of them.
    b.extend(b"CG");
    put_u16(&mut b, 26);
    for v in [0, 450, 0] {
        put_u32(&mut b, v);
    }
    put_u16(&mut b, 1);
    put_u16(&mut b, 2);
    put_u16(&mut b, 10);
    put_u32(&mut b, 3);
    let channel = |b: &mut Vec<u8>,
                   at: usize,
                   next: usize,
                   cc: usize,
                   master: bool,
                   name: &str,
                   bit: u16,
                   bits: u16,
                   kind: u16| {
        b.resize(at, 0);
        b.extend(b"CN");
        b.extend(228u16.to_le_bytes());
        for v in [next, cc, 0, 0, 0] {
            b.extend((v as u32).to_le_bytes());
        }
        b.extend(u16::from(master).to_le_bytes());
        let mut short = [0u8; 32];
        short[..name.len()].copy_from_slice(name.as_bytes());
        b.extend(short);
        b.extend([0u8; 128]);
        b.extend(bit.to_le_bytes());
        b.extend(bits.to_le_bytes());
        b.extend(kind.to_le_bytes());
        b.resize(at + 228, 0);
    };
    let cc = |b: &mut Vec<u8>, at: usize, unit: &str, kind: u16, params: &[f64]| {
        b.resize(at, 0);
        b.extend(b"CC");
        b.extend(((46 + 8 * params.len()) as u16).to_le_bytes());
        b.extend([0u8; 18]);
        let mut u = [0u8; 20];
        u[..unit.len()].copy_from_slice(unit.as_bytes());
        b.extend(u);
        b.extend(kind.to_le_bytes());
        b.extend((params.len() as u16).to_le_bytes());
        for p in params {
            b.extend(p.to_le_bytes());
        }
    };
    channel(&mut b, 450, 680, 0, true, "t", 0, 64, 3);
    channel(&mut b, 680, 0, 920, false, "count", 68, 12, 0);
    cc(&mut b, 920, "rpm", conversion.0, conversion.1);
    b.resize(1000, 0);
    // Records: t as float64, then the 12-bit count at bit 68 (byte 8, bit 4).
    for (t, count) in [(0.0f64, 0u16), (0.01, 100), (0.02, 4095)] {
        b.extend(t.to_le_bytes());
        b.extend(((count << 4) | 0x5).to_le_bytes());
    }
    b
}

/// MDF 3: values by hand from the file written above; a conversion it does not read is
/// an error naming the channel, never raw counts taken as physical.
#[test]
fn an_mdf3_file_is_read_and_an_unread_conversion_is_named() {
    let file = mdf3_file((0, &[1.0, 0.5]));
    let list = roadid_io::list_channels(file, "small.mdf", &[]).unwrap();
    let count = list
        .iter()
        .find(|c| c.name == "count")
        .unwrap_or_else(|| panic!("{list:?}"));
    // p1 + p2 · raw: 1 + 0.5·0 = 1 and 1 + 0.5·4095 = 2048.5.
    assert_eq!(
        (count.samples, count.range, count.unit.as_str()),
        (3, Some((1.0, 2048.5)), "rpm")
    );
    let t = list.iter().find(|c| c.master).unwrap();
    assert_eq!((t.name.as_str(), t.range), ("t", Some((0.0, 0.02))));
    let polynomial = mdf3_file((6, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0]));
    let err = roadid_io::list_channels(polynomial, "poly.mdf", &[])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("\"count\"") && err.contains("conversion type 6"),
        "{err}"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(common::fuzz_cases()))]

    /// The MDF 3 reader on damaged files: an error or a table, never a panic.
    #[test]
    fn a_damaged_mdf3_file_never_panics(at in 0usize..1100, mask in 1u8..=255, cut in 0usize..1100) {
        let mut bytes = mdf3_file((0, &[1.0, 0.5]));
        let at = at % bytes.len();
        bytes[at] ^= mask;
        bytes.truncate(bytes.len() - cut.min(bytes.len() - 1));
        let _ = roadid_io::list_channels(bytes.clone(), "damaged.mdf", &[]);
        if let Ok(loaded) = load_log(bytes, "damaged.mdf", &Config::default()) {
            common::assert_trustworthy(&loaded);
        }
    }
}
