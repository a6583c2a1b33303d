//! The simulator's raw CAN log (`tests/fixtures/can/`, written by roadid's MF4 bus writer
//! and read back by asammdf in `scripts/make-can-fixtures.py`), decoded by roadid with
//! its DBC, against asammdf's decoding of the same pair: every signal's unit, timestamps
//! and values, to 1e-9 of their magnitude (both decode the same integers with the same
//! factors; the tolerance is for the two libraries' float arithmetic).

use std::path::PathBuf;

use roadid_io::{mdf::read_groups, Database};
use serde_json::Value;

fn fixture(name: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/can")
        .join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

#[test]
fn the_simulated_can_log_decodes_as_asammdf_decodes_it() {
    let dbc = Database::parse(&fixture("joint-braking.dbc"), "joint-braking.dbc").unwrap();
    let groups = read_groups(fixture("joint-braking.mf4"), "joint-braking.mf4", &[dbc]).unwrap();
    let theirs: Value = serde_json::from_slice(&fixture("asammdf.json")).unwrap();
    let theirs = theirs.as_object().unwrap();
    let mut compared = 0;
    for group in groups.iter().filter(|g| g.bus.is_none()) {
        let time = &group.master.as_ref().unwrap().1;
        for channel in &group.channels {
            let want = &theirs[&channel.name];
            let numbers = |key: &str| -> Vec<f64> {
                want[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect()
            };
            let (want_time, want_values) = (numbers("time"), numbers("values"));
            let values = channel.numbers().unwrap();
            assert_eq!(values.len(), want_values.len(), "{}: samples", channel.name);
            assert!(
                time.iter().zip(&want_time).all(|(a, b)| same(*a, *b)),
                "{}",
                channel.name
            );
            let bad = values
                .iter()
                .zip(&want_values)
                .position(|(a, b)| !same(*a, *b));
            assert_eq!(bad, None, "{}: first differing sample", channel.name);
            assert_eq!(
                channel.unit,
                want["unit"].as_str().unwrap(),
                "{}",
                channel.name
            );
            compared += 1;
        }
    }
    assert_eq!(compared, theirs.len(), "every signal asammdf decoded");
    assert_eq!(compared, 10);
}

/// The same frames as a candump log and as a Vector `.asc` log (written here from the
/// MF4's frames, times to the microsecond as both tools write them) decode with the DBC
/// to the MF4's messages: the same samples, times within 1 µs.
#[test]
fn candump_and_asc_traces_decode_as_the_mf4_does() {
    let dbc = Database::parse(&fixture("joint-braking.dbc"), "joint-braking.dbc").unwrap();
    let mf4 = read_groups(
        fixture("joint-braking.mf4"),
        "joint-braking.mf4",
        std::slice::from_ref(&dbc),
    )
    .unwrap();
    let frames = mf4[0].frames.as_ref().unwrap();
    let hex = |i: usize| -> Vec<String> {
        frames
            .payload(i)
            .iter()
            .map(|b| format!("{b:02X}"))
            .collect()
    };
    let mut candump = String::new();
    let mut asc = String::from("date Sun Dec 20 12:00:00 pm 2026\nbase hex  timestamps absolute\n");
    for i in 0..frames.len() {
        let (t, id) = (frames.time_s[i], frames.id[i].id);
        candump.push_str(&format!("({t:.6}) can0 {id:03X}#{}\n", hex(i).concat()));
        let n = frames.payload(i).len();
        asc.push_str(&format!(
            "{t:.6} 1  {id:X}  Rx   d {n} {}\n",
            hex(i).join(" ")
        ));
    }
    for (name, text) in [("run.log", candump), ("run.asc", asc)] {
        let format = roadid_io::can_trace::is_trace(text.as_bytes()).expect(name);
        let groups = roadid_io::can_trace::read_groups(
            text.as_bytes(),
            format,
            name,
            std::slice::from_ref(&dbc),
        )
        .unwrap();
        assert_eq!(
            groups.len(),
            mf4.len(),
            "{name}: a bus group and three messages"
        );
        for (a, b) in groups.iter().zip(&mf4).skip(1) {
            let (ta, tb) = (&a.master.as_ref().unwrap().1, &b.master.as_ref().unwrap().1);
            assert!(
                ta.iter().zip(tb).all(|(x, y)| (x - y).abs() < 1e-6),
                "{name}: times"
            );
            assert_eq!(a.channels, b.channels, "{name}: values");
        }
    }
}
