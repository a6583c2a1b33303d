//! Parquet rows of a simulated identification, read back with the `parquet` crate's own
//! reader: the same rows as the CSV output of the same options, numbers within the CSV's
//! rounding (half a unit of its sixth digit) and the `f32`'s.
#![cfg(feature = "parquet")]

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use roadid_core::WheelEstimate;
use roadid_results::parquet::ParquetRows;
use roadid_results::{CsvRows, OutputOptions, Precision, Rows};

mod common;

fn run() -> (Vec<f64>, Vec<[WheelEstimate; 4]>, Vec<String>) {
    let run = common::identified("split-mu-braking", 4, 500.0);
    (run.time, run.estimates, run.roads)
}

fn parquet(options: &OutputOptions) -> Vec<u8> {
    let (time, estimates, roads) = run();
    let mut rows =
        ParquetRows::new(options, &roads, estimates.len(), Vec::new()).expect("a writer");
    for (i, e) in estimates.iter().enumerate() {
        rows.sample(i, time[i], e).expect("written");
    }
    rows.finish().expect("a footer")
}

fn csv(options: OutputOptions) -> Vec<Vec<String>> {
    let (time, estimates, roads) = run();
    let mut out = Vec::new();
    let mut rows = CsvRows::new(options, &roads, estimates.len());
    for (i, e) in estimates.iter().enumerate() {
        rows.sample(&mut out, i, time[i], e);
    }
    let text = String::from_utf8(out).expect("ASCII");
    text.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// The simulator's truth as the marks' would be: the truth columns of both writers.
fn with_truth(options: OutputOptions) -> OutputOptions {
    let sim = common::identified("split-mu-braking", 4, 500.0).sim;
    options.with_truth(std::sync::Arc::new(sim.truth()))
}

#[test]
fn parquet_rows_are_the_csv_rows() {
    let all = OutputOptions::default();
    for options in [
        all.clone(),
        OutputOptions {
            rows: Rows::Changes,
            ..all.clone()
        },
        with_truth(all),
    ] {
        let rows = options.rows;
        let file =
            SerializedFileReader::new(bytes::Bytes::from(parquet(&options))).expect("a file");
        let want = csv(options.clone());
        let got: Vec<_> = file
            .get_row_iter(None)
            .expect("rows")
            .map(|r| r.expect("a row"))
            .collect();
        assert_eq!(got.len(), want.len(), "{rows:?}");
        for (row, text) in got.iter().zip(&want) {
            for ((name, field), text) in row.get_column_iter().zip(text) {
                match field {
                    Field::Null => assert_eq!(text, "", "{name}"),
                    Field::Double(v) => assert_eq!(*v, text.parse::<f64>().unwrap(), "{name}"),
                    // Six significant digits in the CSV, the nearest f32 in the file.
                    Field::Float(v) => {
                        let x: f64 = text.parse().unwrap();
                        let tolerance = x.abs() * (5e-6 + f64::from(f32::EPSILON));
                        assert!(
                            (f64::from(*v) - x).abs() <= tolerance,
                            "{name}: {v} for {x}"
                        );
                    }
                    Field::Byte(code) => {
                        assert_eq!(["fl", "fr", "rl", "rr"][*code as usize], text, "{name}")
                    }
                    Field::Str(road) => assert_eq!(road, text, "{name}"),
                    Field::UShort(bits) => {
                        let flags = roadid_core::SampleFlags::from_bits_truncate(*bits);
                        assert_eq!(flags.names().collect::<Vec<_>>().join("|"), *text, "{name}");
                    }
                    other => panic!("{name}: unexpected {other:?}"),
                }
            }
        }
    }
}

#[test]
fn full_precision_stores_doubles_and_columns_can_be_chosen() {
    let options = OutputOptions {
        columns: roadid_results::parse_columns("road,mu_max,time").unwrap(),
        precision: Precision::Full,
        rows: Rows::every(5).unwrap(),
        truth: None,
    };
    let file = SerializedFileReader::new(bytes::Bytes::from(parquet(&options))).expect("a file");
    let schema = file.metadata().file_metadata().schema_descr();
    let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
    assert_eq!(names, ["road", "mu_max", "time"]);
    let want = csv(OutputOptions {
        precision: Precision::Full,
        ..options
    });
    let got: Vec<_> = file
        .get_row_iter(None)
        .expect("rows")
        .map(|r| r.expect("a row"))
        .collect();
    assert_eq!(got.len(), want.len());
    for (row, text) in got.iter().zip(&want) {
        match row.get_column_iter().nth(1).map(|(_, f)| f) {
            Some(Field::Double(v)) => assert_eq!(*v, text[1].parse::<f64>().unwrap()),
            Some(Field::Null) => assert_eq!(text[1], ""),
            other => panic!("mu_max as {other:?}"),
        }
    }
}

/// The one-thread writer (the browser's) writes the bytes the CLI's two-thread one does,
/// with and without truth, on a log longer than a block and a row group's share.
#[test]
fn the_one_thread_parquet_is_the_threaded_one_byte_for_byte() {
    let run = common::identified("paper-joint-braking", 3, 1000.0);
    let config = roadid_core::Config::default();
    let truth = std::sync::Arc::new(run.sim.truth());
    for options in [
        OutputOptions::default(),
        OutputOptions::default().with_truth(truth),
    ] {
        let mut threaded = Vec::new();
        roadid_results::write::write_parquet(
            &run.sim.log,
            &config,
            &options,
            &mut threaded,
            &mut |_, _| {},
        )
        .expect("written");
        let one = roadid_results::write::identification_parquet(&run.sim.log, &config, &options)
            .expect("written");
        assert!(
            one.len() > 100_000 && one == threaded,
            "{} against {} bytes",
            one.len(),
            threaded.len()
        );
    }
}
