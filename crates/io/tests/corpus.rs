//! Real MDF files from other writers (`../shared/mdf-corpus/`), read by
//! [`roadid_io::list_channels`] and compared with what asammdf 8.8 read from each
//! (`manifest.json`): per channel group and channel, the name, the sample count, and the
//! least and greatest value.
//!
//! The test states, per file, what roadid does with it today: reads it as asammdf does,
//! or refuses it with a specific error. A reader that gets better fails the test until
//! the table below says so, and one that gets worse fails it too. Of a raw bus-logging
//! group (CAN frames, `bus: true`) only the master (the frames' timestamps) is compared:
//! its frames need a DBC to become signals. asammdf lists a variable-length signal data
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
    ("css-api-examples__LOG_2F6913DB_00000001.MF4", Differs),
    (
        "css-api-examples__LOG_TP_0D2C6546_00000002-5EF3CA81.MF4",
        Matches,
    ),
    ("css-api-examples__asammdf-basics_00000001.MF4", Differs),
    ("css-api-examples__datastore_00000005-60FEB5A8.MF4", Matches),
    ("css-api-examples__decoded_00000005-60FEB5A8.mf4", Matches),
    ("css-api-examples__matlab_00000014.MF4", Differs),
    ("gfr-telemetry__demo.mf4", Differs),
    ("mdflib-rs__my_output.mf4", Differs),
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
        let bus = group["bus"] == Value::Bool(true);
        let channels = group["channels"].as_array().into_iter().flatten();
        for channel in channels.filter(|c| !bus || c["master"] == Value::Bool(true)) {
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
    let dir = corpus();
    // scripts/test.sh says so where the corpus is not beside the checkout.
    if std::env::var_os("ROADID_SKIP_CORPUS").is_some() && !dir.exists() {
        eprintln!(
            "{}: no MDF corpus here; ROADID_SKIP_CORPUS is set",
            dir.display()
        );
        return;
    }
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
        let outcome = list_channels(bytes, name);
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
