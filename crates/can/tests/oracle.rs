//! roadid's DBC reader against can-dbc 10, which parses the whole DBC grammar: on the MDF
//! corpus's two DBCs and cantools' 90 test DBCs (`tests/fixtures/dbc/`), each file gives
//! the same messages (id, name, size), signals (every field the decoder uses), value
//! tables, extended multiplexing, float types and J1939 attribute, or both refuse it.
#![cfg(not(target_arch = "wasm32"))]

use std::path::{Path, PathBuf};

use can_dbc::{
    AttributeValue, ByteOrder, MessageId, MultiplexIndicator, SignalExtendedValueType,
    ValueDescription, ValueType,
};
use roadid_can::dbc::{self, Dbc, ExtendedMux, Message, Mux, Signal, ValueTable};
use roadid_can::FrameId;

fn frame_id(id: MessageId) -> FrameId {
    match id {
        MessageId::Standard(id) => FrameId {
            id: u32::from(id),
            extended: false,
        },
        MessageId::Extended(id) => FrameId { id, extended: true },
    }
}

fn signal(s: &can_dbc::Signal) -> Signal {
    Signal {
        name: s.name.clone(),
        mux: match s.multiplexer_indicator {
            MultiplexIndicator::Plain => Mux::Plain,
            MultiplexIndicator::Multiplexor => Mux::Multiplexor,
            MultiplexIndicator::MultiplexedSignal(v) => Mux::Multiplexed(v),
            MultiplexIndicator::MultiplexorAndMultiplexedSignal(v) => Mux::Both(v),
        },
        start: s.start_bit,
        size: s.size,
        big_endian: s.byte_order == ByteOrder::BigEndian,
        signed: s.value_type == ValueType::Signed,
        factor: s.factor,
        offset: s.offset,
        unit: s.unit.clone(),
    }
}

/// can-dbc's reading, as roadid's types.
fn from_can_dbc(d: &can_dbc::Dbc) -> Dbc {
    Dbc {
        messages: (d.messages.iter())
            .map(|m| Message {
                id: frame_id(m.id),
                name: m.name.clone(),
                size: m.size,
                signals: m.signals.iter().map(signal).collect(),
            })
            .collect(),
        value_tables: (d.value_descriptions.iter())
            .filter_map(|v| match v {
                ValueDescription::Signal {
                    message_id,
                    name,
                    value_descriptions,
                } => Some(ValueTable {
                    message: frame_id(*message_id),
                    signal: name.clone(),
                    entries: (value_descriptions.iter())
                        .map(|d| (d.id, d.description.clone()))
                        .collect(),
                }),
                ValueDescription::EnvironmentVariable { .. } => None,
            })
            .collect(),
        extended_mux: (d.extended_multiplex.iter())
            .map(|e| ExtendedMux {
                message: frame_id(e.message_id),
                signal: e.signal_name.clone(),
                switch: e.multiplexor_signal_name.clone(),
                ranges: e
                    .mappings
                    .iter()
                    .map(|m| (m.min_value, m.max_value))
                    .collect(),
            })
            .collect(),
        float_signals: (d.signal_extended_value_type_list.iter())
            .filter_map(|t| {
                let kind = match t.signal_extended_value_type {
                    SignalExtendedValueType::IEEEfloat32Bit => 1,
                    SignalExtendedValueType::IEEEdouble64bit => 2,
                    SignalExtendedValueType::SignedOrUnsignedInteger => return None,
                };
                Some((frame_id(t.message_id), t.signal_name.clone(), kind))
            })
            .collect(),
        j1939: d.attribute_values_database.iter().any(|a| {
            a.name == "ProtocolType"
                && matches!(&a.value, AttributeValue::String(p) if p == "J1939")
        }),
    }
}

fn cantools_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/dbc/cantools")
}

fn dbc_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files: Vec<PathBuf> = std::fs::read_dir(cantools_dir())
        .expect("tests/fixtures/dbc/cantools")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("dbc")))
        .collect();
    let corpus = root.join("../shared/mdf-corpus/dbc");
    if let Ok(listing) = std::fs::read_dir(corpus) {
        files.extend(listing.filter_map(|e| e.ok().map(|e| e.path())));
    }
    files.sort();
    files
}

/// The files with ids of 29 bits written without the extended flag.
const TRUNCATED_BY_CAN_DBC: [&str; 2] = ["issue_199.dbc", "issue_199_extended.dbc"];

/// `dbc` after checking that each message's id is its `BO_` line's number (extended when
/// over 11 bits or flagged).
fn with_file_ids(dbc: Dbc, text: &str) -> Dbc {
    let numbers: Vec<u64> = text
        .lines()
        .filter_map(|l| l.strip_prefix("BO_ "))
        .filter_map(|l| l.split_whitespace().next()?.parse().ok())
        .collect();
    let ids: Vec<FrameId> = dbc.messages.iter().map(|m| m.id).collect();
    let want: Vec<FrameId> = numbers
        .iter()
        .map(|&n| FrameId {
            id: (n & 0x1FFF_FFFF) as u32,
            extended: n > 0x7FF,
        })
        .collect();
    assert_eq!(ids, want);
    dbc
}

fn without_ids(mut dbc: Dbc) -> Dbc {
    let none = FrameId {
        id: 0,
        extended: false,
    };
    for m in &mut dbc.messages {
        m.id = none;
    }
    for v in &mut dbc.value_tables {
        v.message = none;
    }
    for e in &mut dbc.extended_mux {
        e.message = none;
    }
    for f in &mut dbc.float_signals {
        f.0 = none;
    }
    dbc
}

#[test]
fn roadid_reads_every_dbc_as_can_dbc_does() {
    let files = dbc_files();
    // cantools' 89 test files are in the repository; the MDF corpus's, where it is beside
    // the checkout, come on top.
    let ours = files
        .iter()
        .filter(|p| p.starts_with(cantools_dir()))
        .count();
    assert!(ours >= 89, "{ours} of cantools' DBC files");
    let (mut same, mut messages, mut differ) = (0, 0, Vec::new());
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let text = String::from_utf8(bytes.clone())
            .unwrap_or_else(|_| bytes.iter().map(|&b| char::from(b)).collect());
        let theirs = can_dbc::Dbc::try_from(text.as_str()).map(|d| from_can_dbc(&d));
        let ours = dbc::parse(&text);
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        // can-dbc truncates an id over 16 bits without the extended flag to 16 bits (a
        // FIXME in its source); roadid reads it as the extended id it is. These files are
        // compared without their ids, and roadid's ids checked against the file's numbers.
        let (ours, theirs) = if TRUNCATED_BY_CAN_DBC.contains(&name.as_str()) {
            let ours = ours.map(|d| with_file_ids(d, &text));
            (ours.map(without_ids), theirs.map(without_ids))
        } else {
            (ours, theirs)
        };
        match (ours, theirs) {
            (Ok(a), Ok(b)) if a == b => {
                same += 1;
                messages += a.messages.len();
            }
            (Err(_), Err(_)) => same += 1,
            (a, b) => differ.push(format!("{name}: roadid {a:?}\n  can-dbc {b:?}")),
        }
    }
    println!(
        "{same} of {} DBC files read as can-dbc reads them ({messages} messages)",
        files.len()
    );
    assert!(differ.is_empty(), "{}", differ.join("\n"));
}
