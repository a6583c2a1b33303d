//! CSV rows of a simulated identification: the chosen rows and columns are the full
//! output's, selected as the options say, checked against the full output itself.

use roadid_results::{parse_columns, CsvRows, OutputOptions, Precision, Rows};

mod common;
use common::Run;

fn run() -> Run {
    common::identified("paper-joint-braking", 3, 500.0)
}

fn write(run: &Run, options: OutputOptions) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rows = CsvRows::new(options, &run.roads, run.estimates.len());
    rows.header(&mut out);
    for (i, e) in run.estimates.iter().enumerate() {
        rows.sample(&mut out, i, run.time[i], e);
    }
    String::from_utf8(out)
        .expect("ASCII")
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn every_nth_sample_is_the_full_outputs_rows_at_multiples_of_n() {
    let run = run();
    let all = write(&run, OutputOptions::default());
    let every = write(
        &run,
        OutputOptions {
            rows: Rows::every(7).expect("7 ≥ 1"),
            ..OutputOptions::default()
        },
    );
    assert_eq!(every[0], all[0], "the header");
    let want: Vec<&Vec<String>> = all[1..].chunks(4).step_by(7).flatten().collect();
    assert_eq!(every[1..].iter().collect::<Vec<_>>(), want);
    assert!(Rows::every(0).is_err());
}

#[test]
fn changes_are_the_rows_whose_identification_differs_from_the_wheels_last() {
    let run = run();
    let options = OutputOptions {
        precision: Precision::Significant(3),
        ..OutputOptions::default()
    };
    let all = write(&run, options.clone());
    let header = &all[0];
    let at = |name: &str| header.iter().position(|h| h == name).expect("a column");
    let key = [at("road"), at("mu_max"), at("s_op"), at("flags")];
    let wheel = at("wheel");
    // The full output's rows, kept where a wheel's key fields differ from its last kept
    // row, or at the first or last sample.
    let samples = run.estimates.len();
    let mut last: std::collections::HashMap<String, Vec<String>> = Default::default();
    let mut want = Vec::new();
    for (n, row) in all[1..].iter().enumerate() {
        let fields: Vec<String> = key.iter().map(|&k| row[k].clone()).collect();
        let sample = n / 4;
        let changed = last.get(&row[wheel]) != Some(&fields);
        if changed || sample == 0 || sample + 1 == samples {
            last.insert(row[wheel].clone(), fields);
            want.push(row.clone());
        }
    }
    let changes = write(
        &run,
        OutputOptions {
            rows: Rows::Changes,
            ..options
        },
    );
    assert_eq!(changes[1..], want[..]);
    // A step function: far fewer rows than samples (μmax's fitted scale still moves at
    // three digits while the wheel brakes).
    assert!(
        want.len() < all.len() / 4,
        "{} of {}",
        want.len(),
        all.len()
    );
    assert!(want.len() > 3 * 4, "{}", want.len());
}

#[test]
fn chosen_columns_are_the_full_outputs_in_their_order() {
    let run = run();
    let all = write(&run, OutputOptions::default());
    let columns = parse_columns("road,time,flags,mu_max").expect("known columns");
    let some = write(
        &run,
        OutputOptions {
            columns,
            ..OutputOptions::default()
        },
    );
    let at = |name: &str| all[0].iter().position(|h| h == name).expect("a column");
    let picks = [at("road"), at("time"), at("flags"), at("mu_max")];
    for (a, s) in all.iter().zip(&some) {
        let want: Vec<&String> = picks.iter().map(|&k| &a[k]).collect();
        assert_eq!(s.iter().collect::<Vec<_>>(), want);
    }
}

#[test]
fn time_is_written_in_full_whatever_the_precision() {
    let run = run();
    let rows = write(
        &run,
        OutputOptions {
            precision: Precision::Significant(2),
            ..OutputOptions::default()
        },
    );
    for (row, t) in rows[1..].chunks(4).zip(&run.time) {
        assert_eq!(row[0][0].parse::<f64>().expect("a time"), *t);
    }
}

/// The browser's one-thread CSV is the CLI's threaded one, byte for byte: default options
/// and a selection of columns, rows and precision, on a log longer than a block.
#[test]
fn the_one_thread_csv_is_the_threaded_one_byte_for_byte() {
    let run = common::identified("paper-joint-braking", 3, 1000.0);
    let config = roadid_core::Config::default();
    let chosen = OutputOptions {
        columns: roadid_results::parse_columns(
            "time,wheel,road,mu_max,flags,road_true,mu_max_true",
        )
        .unwrap(),
        precision: roadid_results::Precision::Significant(3),
        rows: roadid_results::Rows::Changes,
        truth: Some(std::sync::Arc::new(run.sim.truth())),
    };
    assert!(run.sim.log.len() > 4096, "more than one block");
    let truth = OutputOptions::default().with_truth(std::sync::Arc::new(run.sim.truth()));
    for options in [OutputOptions::default(), chosen, truth] {
        let mut threaded = Vec::new();
        roadid_results::write::write_csv(
            &run.sim.log,
            &config,
            options.clone(),
            &mut threaded,
            &mut |_, _| {},
        )
        .unwrap();
        let one = roadid_results::csv::identification_csv(&run.sim.log, &config, options).unwrap();
        assert_eq!(one.len(), threaded.len());
        assert!(one == threaded);
    }
}
