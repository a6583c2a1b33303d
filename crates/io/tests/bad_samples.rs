#![cfg(not(target_arch = "wasm32"))]
//! Issue 24's classes of bad input, each from a small generated file: a specific error, or
//! a log whose bad samples are made missing and reported, never a silent wrong result.

use roadid_core::Config;
use roadid_io::{load_log, read_csv, LoadedLog, LogError, MAX_COLUMNS};

mod common;
use common::assert_trustworthy;

const HEADER: &str =
    "time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr";

fn load(text: &str) -> Result<LoadedLog, LogError> {
    load_log(text.as_bytes().to_vec(), "log.csv", &Config::default())
}

/// `n` rows at 1 kHz of a plausible braking log; `cell(k, column)` may replace a cell.
fn log_text(n: usize, cell: impl Fn(usize, usize) -> Option<String>) -> String {
    let mut text = format!("{HEADER}\n");
    for k in 0..n {
        let t = k as f64 * 1e-3;
        let vx = 20.0 - 5.0 * t;
        let omega = 0.95 * vx / 0.298 + (k % 7) as f64 * 0.01;
        let plain = [
            format!("{t}"),
            format!("{vx}"),
            format!("{}", -5.0 - (k % 3) as f64 * 0.01),
            format!("{omega}"),
            format!("{omega}"),
            format!("{omega}"),
            format!("{omega}"),
            format!("{}", -300.0 - (k % 5) as f64),
            format!("{}", -300.0 - (k % 5) as f64),
            format!("{}", -150.0 - (k % 3) as f64),
            format!("{}", -150.0 - (k % 3) as f64),
        ];
        let row: Vec<String> = plain
            .into_iter()
            .enumerate()
            .map(|(c, v)| cell(k, c).unwrap_or(v))
            .collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

#[test]
fn a_float32_max_torque_is_missing_and_reported_with_its_line() {
    let text = log_text(300, |k, c| {
        (k == 100 && c == 7).then(|| "3.4028235e38".into())
    });
    let loaded = load(&text).unwrap();
    assert!(loaded.log.wheel_torque_nm[0][100].is_nan());
    assert_eq!(
        loaded.log.wheel_torque_nm[0][101], -301.0,
        "the next one stays"
    );
    let check = &loaded.summary.checks[4];
    assert_eq!(
        (check.signal, check.sentinels, check.out_of_range),
        ("torque_fl", 1, 0)
    );
    assert_eq!(
        check.first.unwrap().line,
        Some(102),
        "header is line 1, sample 0 line 2"
    );
    let warnings = loaded.summary.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("sentinel") && warnings[0].contains("line 102"),
        "{warnings:?}"
    );
    assert_eq!(loaded.summary.non_finite_samples, 1);
}

#[test]
fn spikes_in_torque_wheel_speed_and_ax_are_out_of_range() {
    for (column, signal) in [(7, "torque_fl"), (3, "omega_fl"), (2, "ax"), (1, "vx")] {
        let text = log_text(300, |k, c| (k == 50 && c == column).then(|| "1e20".into()));
        let loaded = load(&text).unwrap();
        let check = loaded
            .summary
            .checks
            .iter()
            .find(|c| c.signal == signal)
            .unwrap();
        assert_eq!(check.out_of_range, 1, "{signal}");
        assert_eq!(check.first.unwrap().value, 1e20, "{signal}");
    }
}

#[test]
fn a_dead_torque_channel_is_reported_and_not_used() {
    let text = log_text(300, |_, c| (c == 7).then(|| "0".into()));
    let loaded = load(&text).unwrap();
    assert!(loaded.log.wheel_torque_nm[0].iter().all(|v| v.is_nan()));
    let warnings = loaded.summary.warnings();
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("torque_fl: 0 N·m at every sample")),
        "{warnings:?}"
    );
}

#[test]
fn wrong_signed_wheel_speeds_are_out_of_range() {
    let text = log_text(200, |k, c| {
        (3..7)
            .contains(&c)
            .then(|| format!("{}", -60.0 - k as f64 * 0.01))
    });
    let loaded = load(&text).unwrap();
    for check in &loaded.summary.checks[..4] {
        assert_eq!(check.out_of_range, 200, "{}", check.signal);
    }
}

#[test]
fn a_time_in_seconds_labelled_microseconds_is_refused() {
    let text = log_text(300, |_, _| None).replacen("time,", "time [us],", 1);
    match load(&text) {
        Err(LogError::ImplausibleRate {
            median_dt_s, unit, ..
        }) => {
            assert!((median_dt_s - 1e-9).abs() < 1e-12, "{median_dt_s}");
            assert_eq!(unit, "us");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unclosed_quote_is_an_error_with_its_line() {
    let mut text = log_text(20, |_, _| None);
    text.push_str("0.020,15,-5,50,50,50,50,-300,-300,-150,\"-150\n0.021,15,-5,50,50,50,50,-300,-300,-150,-150\n");
    match read_csv(text.as_bytes(), "q.csv") {
        Err(LogError::UnclosedQuote { line, column, .. }) => {
            assert_eq!((line, column), (22, 11));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn cr_only_line_endings_give_the_right_lines() {
    let text = log_text(5, |k, c| (k == 3 && c == 1).then(|| "x".into())).replace('\n', "\r");
    match read_csv(text.as_bytes(), "cr.csv") {
        Err(LogError::NotANumber { line, column, .. }) => assert_eq!((line, column), (5, 2)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn utf16_is_read_as_text() {
    let text = log_text(10, |_, _| None);
    for little in [true, false] {
        let mut bytes = if little {
            vec![0xFF, 0xFE]
        } else {
            vec![0xFE, 0xFF]
        };
        for unit in text.encode_utf16() {
            bytes.extend(if little {
                unit.to_le_bytes()
            } else {
                unit.to_be_bytes()
            });
        }
        let table = read_csv(&bytes, "u16.csv").unwrap().table;
        assert_eq!(table.channels.len(), 11);
        assert_eq!(table.channel("vx").unwrap().numbers().unwrap()[0], 20.0);
    }
}

#[test]
fn nul_bytes_are_not_a_csv_log() {
    let bytes = vec![0u8; 1 << 20];
    assert!(matches!(
        read_csv(&bytes, "z.csv"),
        Err(LogError::NotText { offset: 0, .. })
    ));
}

#[test]
fn a_huge_header_is_refused_before_it_is_split() {
    let header = "a,".repeat(600_000);
    assert!(matches!(
        read_csv(format!("{header}\n1\n").as_bytes(), "h.csv"),
        Err(LogError::HeaderTooLong { .. })
    ));
    let many: Vec<String> = (0..=MAX_COLUMNS).map(|i| format!("c{i}")).collect();
    let text = format!("{}\n{}\n", many.join(","), vec!["1"; many.len()].join(","));
    assert!(matches!(
        read_csv(text.as_bytes(), "m.csv"),
        Err(LogError::TooManyColumns { columns, .. }) if columns == MAX_COLUMNS + 1
    ));
}

#[test]
fn a_duplicate_among_many_columns_is_found() {
    // MAX_COLUMNS distinct names with the last one repeating the first, in any case: the
    // check is by hash, linear in the columns.
    let mut names: Vec<String> = (0..MAX_COLUMNS - 1).map(|i| format!("c{i}")).collect();
    names.push("C0".into());
    let text = format!(
        "{}\n{}\n",
        names.join(","),
        vec!["1"; names.len()].join(",")
    );
    match read_csv(text.as_bytes(), "d.csv") {
        Err(LogError::DuplicateChannel { column, first, .. }) => {
            assert_eq!((column, first), (MAX_COLUMNS, 1));
        }
        other => panic!("{other:?}"),
    }
}

fn fuzz_cases() -> u32 {
    std::env::var("ROADID_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64)
}

const NASTY: [&str; 12] = [
    "3.4028235e38",
    "-3.4028235e38",
    "1e20",
    "-1e20",
    "1e308",
    "7e303",
    "nan",
    "inf",
    "-inf",
    "",
    "65535",
    "-0",
];

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(fuzz_cases()))]

    /// Nasty cells anywhere in a CSV log (time excepted: a bad time is an error): the log
    /// loads, and what it gives can be trusted.
    #[test]
    fn nasty_cells_never_give_untrustworthy_results(
        hits in proptest::collection::vec((0usize..400, 1usize..11, 0usize..NASTY.len()), 1..30)
    ) {
        let text = log_text(400, |k, c| {
            hits.iter().find(|h| h.0 == k && h.1 == c).map(|h| NASTY[h.2].to_string())
        });
        let loaded = load(&text).unwrap();
        assert_trustworthy(&loaded);
    }
}
