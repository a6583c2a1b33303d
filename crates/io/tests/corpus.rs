//! Real MDF files from other writers (`../shared/mdf-corpus/`), read by
//! [`roadid_io::list_channels`] and compared with what asammdf 8.8 read from each
//! (`manifest.json`): per channel group and channel, the name, the sample count, and the
//! least and greatest value.
//!
//! The test states, per file, what roadid does with it today: reads it as asammdf does,
//! or refuses it with a specific error. A reader that gets better fails the test until
//! the table below says so, and one that gets worse fails it too. A raw bus-logging
//! group (CAN frames, `bus: true`) is compared field by field (`CAN_DataFrame.ID`, …);
//! [`the_raw_can_log_decodes_as_asammdf_decoded_it`] checks its decoding. asammdf lists a variable-length signal data
//! group as a group without channels; roadid's groups are those that hold channels, so
//! those are skipped in numbering asammdf's.
//!
//! Run with `--nocapture` for the coverage table (docs/log-input.md has it).

use std::path::PathBuf;

use roadid_io::{list_channels, ChannelSummary};
use serde_json::Value;

/// What roadid does with a file of the corpus.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    /// Every channel compared is read, with asammdf's samples and range.
    Matches,
    /// Read, but not as asammdf reads it (a gap, said in docs/log-input.md).
    Differs,
    /// Refused with an error that contains this text.
    Refused(&'static str),
}

use Expect::{Differs, Matches, Refused};

/// The corpus and roadid's reading of it, file by file.
const EXPECTED: &[(&str, Expect)] = &[
    ("asammdf__ASAP2_Demo_V171.mf4", Matches),
    ("asammdf__test_batch.mf4", Matches),
    ("asammdf__test_meas_3.20.mdf", Matches),
    ("asammdf__test_meas_4.00.mf4", Matches),
    (
        "css-api-examples__LOG_00000000_00000048_00000001.MF4",
        Matches,
    ),
    ("css-api-examples__LOG_2F6913DB_00000001.MF4", Matches),
    (
        "css-api-examples__LOG_TP_0D2C6546_00000002-5EF3CA81.MF4",
        Matches,
    ),
    ("css-api-examples__asammdf-basics_00000001.MF4", Matches),
    ("css-api-examples__datastore_00000005-60FEB5A8.MF4", Matches),
    ("css-api-examples__decoded_00000005-60FEB5A8.mf4", Matches),
    ("css-api-examples__matlab_00000014.MF4", Matches),
    ("gfr-telemetry__demo.mf4", Differs),
    ("mdflib-rs__my_output.mf4", Matches),
    ("mdfr__test_basic.mf4", Matches),
    ("peak-ods-exd__all_datatypes_test.mf4", Matches),
    ("peak-ods-exd__asammdf_dimensional_demo.mf4", Matches),
    ("reneherrero-mdf4-rs__11-bit-obd2.MF4", Matches),
    // asammdf cannot read it either: a damaged file.
    (
        "reneherrero-mdf4-rs__sample_with_hl.mf4",
        Refused("a channel group claims"),
    ),
];

fn corpus() -> PathBuf {
    std::env::var_os("ROADID_MDF_CORPUS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/mdf-corpus"),
        PathBuf::from,
    )
}

/// The corpus, or `None` (said on stderr) where it is not beside the checkout and
/// `ROADID_SKIP_CORPUS` is set, as `scripts/test.sh` sets it and says so.
fn corpus_here() -> Option<PathBuf> {
    let dir = corpus();
    if std::env::var_os("ROADID_SKIP_CORPUS").is_some() && !dir.exists() {
        eprintln!(
            "{}: no MDF corpus here; ROADID_SKIP_CORPUS is set",
            dir.display()
        );
        return None;
    }
    Some(dir)
}

/// Whether `ours` equals asammdf's `theirs`: exactly, or to 1e-9 of its magnitude.
fn same_value(ours: f64, theirs: f64) -> bool {
    (ours - theirs).abs() <= 1e-9 * theirs.abs().max(1.0)
}

/// The channels of asammdf's non-bus groups that roadid does not read as asammdf does,
/// each with what differs; and how many were compared.
fn mismatches(manifest: &Value, ours: &[ChannelSummary]) -> (Vec<String>, usize) {
    let mut wrong = Vec::new();
    let mut compared = 0;
    let groups = manifest["groups"].as_array().cloned().unwrap_or_default();
    let holding = groups
        .iter()
        .filter(|g| g["channels"].as_array().is_some_and(|c| !c.is_empty()));
    for (index, group) in holding.enumerate() {
        let channels = group["channels"].as_array().into_iter().flatten();
        for channel in channels {
            compared += 1;
            let name = channel["name"].as_str().unwrap_or_default();
            let Some(mine) = ours.iter().find(|c| c.group == index && c.name == name) else {
                wrong.push(format!("group {index} {name:?}: not read"));
                continue;
            };
            let samples = channel["samples"].as_u64().unwrap_or(0) as usize;
            if mine.samples != samples {
                wrong.push(format!(
                    "group {index} {name:?}: {} samples, asammdf {samples}",
                    mine.samples
                ));
            }
            let range = channel["min"].as_f64().zip(channel["max"].as_f64());
            match (range, mine.range) {
                (Some((lo, hi)), Some((a, b))) if same_value(a, lo) && same_value(b, hi) => {}
                (None, _) => {}
                (theirs, mine) => wrong.push(format!(
                    "group {index} {name:?}: range {mine:?}, asammdf {theirs:?}"
                )),
            }
        }
    }
    (wrong, compared)
}

#[test]
fn the_corpus_is_read_as_asammdf_reads_it_or_refused_with_a_reason() {
    let Some(dir) = corpus_here() else {
        return;
    };
    let manifest: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("manifest.json"))
            .unwrap_or_else(|e| panic!("{}: {e} (set ROADID_MDF_CORPUS)", dir.display())),
    )
    .expect("manifest.json");
    let files = manifest.as_object().expect("an object of files");
    assert_eq!(
        files.len(),
        EXPECTED.len(),
        "every file of the corpus is in EXPECTED"
    );
    let mut failures = Vec::new();
    println!("| file | asammdf | roadid |\n|---|---|---|");
    for &(name, expect) in EXPECTED {
        let theirs = files
            .get(name)
            .unwrap_or_else(|| panic!("{name} not in the manifest"));
        let bytes = std::fs::read(dir.join("files").join(name)).expect("the file");
        let outcome = list_channels(bytes, name, &[]);
        let seen = match &outcome {
            Ok(ours) => {
                let (wrong, compared) = mismatches(theirs, ours);
                let seen = if wrong.is_empty() {
                    format!("reads all {compared} channels as asammdf")
                } else {
                    format!(
                        "{} of {compared} channels differ: {}",
                        wrong.len(),
                        wrong.join("; ")
                    )
                };
                let as_said = match expect {
                    Matches => wrong.is_empty(),
                    Differs => !wrong.is_empty(),
                    Refused(_) => false,
                };
                if !as_said {
                    failures.push(format!("{name}: expected {expect:?}, {seen}"));
                }
                seen
            }
            Err(e) => {
                let refused = matches!(expect, Refused(why) if e.to_string().contains(why));
                if !refused {
                    failures.push(format!("{name}: expected {expect:?}, refused: {e}"));
                }
                format!("refused: {e}")
            }
        };
        let asammdf = theirs["version"].as_str().unwrap_or("fails");
        println!("| `{name}` | {asammdf} | {} |", seen.replace(name, "…"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The corpus's raw CANedge log decoded with its DBC against asammdf's decoding of the
/// same log (`decoded_…mf4`, written by asammdf 's `extract_bus_logging`): every message
/// group, its timestamps and every signal's values, to 1e-9 of their magnitude.
#[test]
fn the_raw_can_log_decodes_as_asammdf_decoded_it() {
    let Some(dir) = corpus_here() else {
        return;
    };
    let read = |name: &str| std::fs::read(dir.join(name)).expect("a corpus file");
    let dbc = roadid_io::Database::parse(&read("dbc/canmod-gps.dbc"), "canmod-gps.dbc")
        .expect("the DBC parses");
    let raw = "css-api-examples__datastore_00000005-60FEB5A8.MF4";
    let ours = roadid_io::mdf::read_groups(read(&format!("files/{raw}")), raw, &[dbc]).unwrap();
    let decoded = "css-api-examples__decoded_00000005-60FEB5A8.mf4";
    let theirs =
        roadid_io::mdf::read_groups(read(&format!("files/{decoded}")), decoded, &[]).unwrap();
    let names = |g: &roadid_io::mdf::Group| -> Vec<String> {
        g.channels.iter().map(|c| c.name.clone()).collect()
    };
    let mut signals = 0;
    for group in &theirs {
        let mine = ours
            .iter()
            .find(|g| g.bus.is_none() && names(g) == names(group))
            .unwrap_or_else(|| panic!("no decoded group has {:?}", names(group)));
        let (time, want) = (
            &mine.master.as_ref().unwrap().1,
            &group.master.as_ref().unwrap().1,
        );
        assert_eq!(time.len(), want.len(), "{:?}: sample count", names(group));
        assert!(
            time.iter().zip(want).all(|(a, b)| same_value(*a, *b)),
            "{:?}: times",
            names(group)
        );
        for (a, b) in mine.channels.iter().zip(&group.channels) {
            let (a, b) = (a.numbers().unwrap(), b.numbers().unwrap());
            let bad = a.iter().zip(b).position(|(x, y)| !same_value(*x, *y));
            assert_eq!(
                bad, None,
                "{:?}: first differing sample",
                group.channels[0].name
            );
            signals += 1;
        }
        assert_eq!(
            mine.channels.iter().map(|c| &c.unit).collect::<Vec<_>>(),
            group.channels.iter().map(|c| &c.unit).collect::<Vec<_>>()
        );
    }
    // asammdf decoded 9 messages, 39 signals.
    assert_eq!((theirs.len(), signals), (9, 39));
}

/// The two bus errors a user meets first: raw frames and no DBC (say to add one), and a
/// DBC that defines none of the log's frames (list both sides' identifiers).
#[test]
fn raw_frames_without_a_matching_dbc_are_refused_with_what_to_do() {
    let Some(dir) = corpus_here() else {
        return;
    };
    let raw = "css-api-examples__datastore_00000005-60FEB5A8.MF4";
    let bytes = std::fs::read(dir.join("files").join(raw)).unwrap();
    let config = roadid_core::Config::default();
    match roadid_io::load_log(bytes.clone(), raw, &config) {
        Err(e @ roadid_io::LogError::NeedsDbc { .. }) => {
            let message = e.to_string();
            assert!(message.contains("CAN_DataFrame in group 0"), "{message}");
            assert!(message.contains("--dbc FILE"), "{message}");
        }
        other => panic!("raw frames without a DBC: {:?}", other.map(|l| l.log.len())),
    }
    let j1939 = std::fs::read(dir.join("dbc/CSS-Electronics-SAE-J1939-DEMO.dbc")).unwrap();
    let j1939 = roadid_io::Database::parse(&j1939, "j1939.dbc").unwrap();
    let message = roadid_io::parse_log(bytes, raw, &[j1939])
        .unwrap_err()
        .to_string();
    // The log's GNSS ids 1 to 9 and an extended one; the DBC's two J1939 messages.
    assert!(message.contains("the log has 0x001, 0x002"), "{message}");
    assert!(message.contains("0x17F00010x"), "{message}");
    assert!(
        message.contains("the DBC defines 0x0CF004FEx, 0x18FEF1FEx"),
        "{message}"
    );
}

/// The unsorted, unfinalised CANedge log with bytes flipped, and the raw log decoded with
/// its DBC after the same damage: read, or refused with an error, never a panic.
#[test]
fn damaged_bus_logs_are_read_or_refused() {
    let Some(dir) = corpus_here() else {
        return;
    };
    let dbc = std::fs::read(dir.join("dbc/canmod-gps.dbc")).unwrap();
    let dbc = roadid_io::Database::parse(&dbc, "canmod-gps.dbc").unwrap();
    let files = [
        "css-api-examples__LOG_00000000_00000048_00000001.MF4",
        "css-api-examples__datastore_00000005-60FEB5A8.MF4",
    ];
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for name in files {
        let bytes = std::fs::read(dir.join("files").join(name)).unwrap();
        for _ in 0..150 {
            let mut damaged = bytes.clone();
            for _ in 0..4 {
                let at = next() as usize % damaged.len();
                damaged[at] = next() as u8;
            }
            let _ = list_channels(damaged.clone(), name, std::slice::from_ref(&dbc));
            let _ = roadid_io::parse_log(damaged, name, std::slice::from_ref(&dbc));
        }
    }
}
