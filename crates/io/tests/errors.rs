#![cfg(not(target_arch = "wasm32"))]
//! Every bad input of issue 5 gets a specific error naming where it is, and nothing is
//! lost: the estimator's signals are all there or the error says which is not.

use roadid_core::Config;
use roadid_io::{check_size, load_log, LoadedLog, LogError};

const HEADER: &str =
    "time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr";

fn load(text: &str) -> Result<LoadedLog, LogError> {
    load_log(text.as_bytes().to_vec(), "log.csv", &Config::default())
}

fn row(t: &str) -> String {
    format!("{t},20,-1,66,66,66,66,-100,-100,-50,-50\n")
}

fn file() -> String {
    "log.csv".to_string()
}

#[test]
fn an_empty_file() {
    assert_eq!(load(""), Err(LogError::Empty { file: file() }));
    assert_eq!(load("\n \n"), Err(LogError::Empty { file: file() }));
}

#[test]
fn a_header_only() {
    assert_eq!(
        load(&format!("{HEADER}\n")),
        Err(LogError::HeaderOnly { file: file() })
    );
}

#[test]
fn a_missing_channel_says_which_and_what_it_could_come_from() {
    let text = format!("{}\n{}", HEADER.replace("omega_rl", "wheel_3"), row("0"));
    match load(&text) {
        Err(LogError::MissingChannel {
            channel,
            hint,
            available,
            ..
        }) => {
            assert_eq!(channel, "omega_rl");
            assert!(
                hint.contains("rpm") && hint.contains("input.channels"),
                "{hint}"
            );
            assert!(available.contains("wheel_3"), "{available}");
        }
        other => panic!("{other:?}"),
    }
    let no_torque = "time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr\n0,20,-1,66,66,66,66\n";
    match load(no_torque) {
        Err(LogError::MissingChannel { channel, hint, .. }) => {
            assert_eq!(channel, "torque_fl");
            assert!(
                hint.contains("engine_torque") && hint.contains("brake_pressure"),
                "{hint}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_non_numeric_cell() {
    let text = format!(
        "{HEADER}\n{}{}",
        row("0"),
        row("0.001").replace(",-1,", ",x,")
    );
    assert_eq!(
        load(&text),
        Err(LogError::NotANumber {
            file: file(),
            line: 3,
            column: 3,
            channel: "ax".into(),
            text: "x".into()
        })
    );
}

#[test]
fn nan_and_inf_are_read_counted_and_located() {
    let text = format!(
        "{HEADER}\n{}{}{}{}",
        row("0"),
        row("0.001").replace(",-1,", ",NaN,"),
        row("0.002"),
        row("0.003").replace(",66,66,66,66,", ",66,inf,66,66,")
    );
    let loaded = load(&text).unwrap();
    assert_eq!(loaded.summary.non_finite_samples, 2);
    assert_eq!(loaded.summary.first_non_finite_sample, Some(1));
    assert_eq!(loaded.summary.first_non_finite_line, Some(3));
}

#[test]
fn time_going_backwards_or_repeating() {
    let back = format!("{HEADER}\n{}{}{}", row("0"), row("0.002"), row("0.001"));
    assert!(matches!(
        load(&back),
        Err(LogError::TimeNotIncreasing { line: 4, column: 1, previous, value, .. }) if previous == 0.002 && value == 0.001
    ));
    let repeat = format!("{HEADER}\n{}{}", row("0"), row("0"));
    assert!(matches!(
        load(&repeat),
        Err(LogError::TimeNotIncreasing { line: 3, .. })
    ));
}

#[test]
fn irregular_sampling_is_accepted_and_reported() {
    let text = format!(
        "{HEADER}\n{}{}{}{}{}",
        row("0"),
        row("0.001"),
        row("0.002"),
        row("0.010"),
        row("0.011")
    );
    let loaded = load(&text).unwrap();
    assert_eq!(loaded.summary.samples, 5);
    assert_eq!(loaded.summary.median_dt_s, 0.001);
    assert_eq!(loaded.summary.irregular_intervals, 1);
}

#[test]
fn a_ragged_row() {
    let text = format!("{HEADER}\n{}0.001,20,-1\n", row("0"));
    assert_eq!(
        load(&text),
        Err(LogError::Ragged {
            file: file(),
            line: 3,
            expected: 11,
            found: 3
        })
    );
}

#[test]
fn a_3_gb_file_is_refused_by_its_size() {
    let err = check_size(3_000_000_000, "huge.csv").unwrap_err();
    assert_eq!(
        err,
        LogError::TooLarge {
            file: "huge.csv".into(),
            size: 3_000_000_000,
            limit: roadid_io::MAX_LOG_BYTES
        }
    );
    assert!(err.to_string().contains("limit"), "{err}");
}

#[test]
fn a_bom_and_latin_1_text_are_read() {
    let mut bytes = b"\xef\xbb\xbf".to_vec();
    bytes.extend(format!("{HEADER},Stra\u{df}e\n").as_bytes());
    bytes.extend(row("0").trim_end().as_bytes());
    bytes.extend(b",nass\n");
    let loaded = load_log(bytes, "bom.csv", &Config::default()).unwrap();
    assert!(
        loaded.summary.channels[0] == "time",
        "the BOM is not part of the name"
    );
    let mut latin1 = format!("{HEADER},Stra").into_bytes();
    latin1.extend(b"\xdfe\n"); // ß in Latin-1
    latin1.extend(row("0").trim_end().as_bytes());
    latin1.extend(b",n\xe4ss\n");
    let loaded = load_log(latin1, "latin1.csv", &Config::default()).unwrap();
    assert_eq!(
        loaded.summary.channels.last().map(String::as_str),
        Some("Stra\u{df}e")
    );
}

#[test]
fn an_unknown_unit_names_signal_channel_and_choices() {
    let text = format!("{}\n{}", HEADER.replace("vx", "vx [furlong/s]"), row("0"));
    match load(&text) {
        Err(LogError::UnknownUnit {
            signal,
            channel,
            unit,
            accepted,
            ..
        }) => {
            assert_eq!(
                (signal.as_str(), channel.as_str(), unit.as_str()),
                ("vx", "vx", "furlong/s")
            );
            assert!(accepted.contains("km/h"), "{accepted}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_configured_channel_the_log_lacks_is_named() {
    let mut config = Config::default();
    config.input.channels.insert("vx".into(), "VehSpd".into());
    let text = format!("{HEADER}\n{}", row("0"));
    match load_log(text.into_bytes(), "log.csv", &config) {
        Err(LogError::MissingChannel { channel, hint, .. }) => {
            assert_eq!(channel, "vx");
            assert!(hint.contains("VehSpd"), "{hint}");
        }
        other => panic!("{other:?}"),
    }
}

/// Bytes that are not MDF in a file named like one (`.mf4`, `.mdf`, `.dat`): an error that
/// says so, with what the file starts with, not a CSV parser's complaint; the same bytes
/// named `.csv` are read as CSV (and fail as CSV).
#[test]
fn random_bytes_named_like_mdf_are_said_to_be_no_mdf() {
    let bytes = b"\x7fELF random bytes, 1,2\n3\n".to_vec();
    for name in ["drive.mf4", "DRIVE.MDF", "inca.dat"] {
        let e = roadid_io::parse_log(bytes.clone(), name, &[]).unwrap_err();
        assert!(matches!(e, LogError::NotMdf { .. }), "{name}: {e}");
        let text = e.to_string();
        assert!(
            text.starts_with(&format!("{name}: named like an MDF file"))
                && text.contains("\"\\u{7f}ELF ran\""),
            "{text}"
        );
    }
    let csv = roadid_io::parse_log(bytes, "drive.csv", &[]).unwrap_err();
    assert!(!matches!(csv, LogError::NotMdf { .. }), "{csv}");
}
