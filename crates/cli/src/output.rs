//! How `roadid identify` and `roadid batch` write a log's results: CSV or Parquet (their
//! columns, precision and rows chosen by [`CsvArgs`]) or MF4, by the output's extension.
//!
//! The estimator runs on its own thread and hands the writer blocks of samples through a
//! bounded channel, so identification and formatting overlap on two cores while memory
//! stays at a few blocks whatever the log's length.

use std::io::Write;
use std::path::Path;
use std::sync::mpsc;

use anyhow::{anyhow, bail};
use roadid_core::{identify_log, Config, FlagCounts, Log, WheelEstimate};
use roadid_results::parquet::ParquetRows;
use roadid_results::{parse_columns, Column, CsvRows, OutputOptions, Precision, Rows};

/// What the CSV output holds.
#[derive(clap::Args, Clone, Default)]
pub struct CsvArgs {
    /// CSV: significant digits of each number, 1 to 17, or `full` for text that reads
    /// back exactly [default: 6]; Parquet: 32-bit numbers up to 7, 64-bit above. Time is
    /// always written in full.
    #[arg(long, value_name = "N|full")]
    precision: Option<String>,
    /// CSV and Parquet: the columns to write, in this order (e.g.
    /// `time,wheel,road,mu_max,flags`).
    #[arg(long, value_name = "A,B,...")]
    columns: Option<String>,
    /// CSV and Parquet: keep every Nth sample only.
    #[arg(long, value_name = "N", conflicts_with = "changes")]
    every: Option<usize>,
    /// CSV and Parquet: only the rows where a wheel's identification (road, mu_max, s_op or flags, as
    /// written) changes, with each wheel's first and last sample.
    #[arg(long)]
    changes: bool,
}

impl CsvArgs {
    /// The options these arguments ask for, checked.
    pub fn options(&self) -> anyhow::Result<OutputOptions> {
        let precision = match &self.precision {
            None => Precision::DEFAULT,
            Some(text) => Precision::parse(text).ok_or_else(|| {
                anyhow!("--precision {text}: give 1 to 17 significant digits, or `full`")
            })?,
        };
        let columns = match &self.columns {
            None => Column::ALL.to_vec(),
            Some(list) => parse_columns(list).map_err(|e| anyhow!("--columns: {e}"))?,
        };
        let rows = match (self.every, self.changes) {
            (_, true) => Rows::Changes,
            (Some(n), false) => Rows::every(n)?,
            (None, false) => Rows::All,
        };
        Ok(OutputOptions {
            columns,
            precision,
            rows,
        })
    }

    /// An error where any CSV option is given for an MF4 output, which holds every sample
    /// at full precision.
    pub fn refuse_for_mf4(&self, out: &Path) -> anyhow::Result<()> {
        let given = [
            self.precision.as_ref().map(|_| "--precision"),
            self.columns.as_ref().map(|_| "--columns"),
            self.every.map(|_| "--every"),
            self.changes.then_some("--changes"),
        ];
        let given: Vec<&str> = given.into_iter().flatten().collect();
        if !given.is_empty() {
            bail!(
                "{}: {} shape CSV and Parquet output; an MF4 result holds every sample in full",
                out.display(),
                given.join(", ")
            );
        }
        Ok(())
    }
}

/// A result file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ResultFormat {
    Csv,
    Mf4,
    Parquet,
}

impl ResultFormat {
    /// The format an output file's extension names: `.mf4`, `.parquet`, or CSV.
    pub fn of(out: &Path) -> ResultFormat {
        let ext = out
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("mf4") => ResultFormat::Mf4,
            Some("parquet") => ResultFormat::Parquet,
            _ => ResultFormat::Csv,
        }
    }

    pub fn extension(self) -> &'static str {
        match self {
            ResultFormat::Csv => "csv",
            ResultFormat::Mf4 => "mf4",
            ResultFormat::Parquet => "parquet",
        }
    }
}

/// Samples per block handed from the estimator to the writer.
const BLOCK: usize = 4096;
/// Bytes the writer gathers before it writes them out.
const FLUSH: usize = 1 << 20;

/// `log`'s identification as CSV into `w`, each sample's estimates also shown to
/// `observe`; each wheel's flag counts.
pub fn write_csv(
    log: &Log,
    config: &Config,
    options: OutputOptions,
    w: &mut dyn Write,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> anyhow::Result<[FlagCounts; 4]> {
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    let mut rows = CsvRows::new(options, &roads, log.len());
    let mut out = Vec::with_capacity(2 * FLUSH);
    rows.header(&mut out);
    let counts = identify_in_blocks(log, config, &mut |i, e| {
        observe(i, e);
        rows.sample(&mut out, i, log.time_s[i], e);
        if out.len() >= FLUSH {
            w.write_all(&out)?;
            out.clear();
        }
        Ok(())
    })?;
    w.write_all(&out)?;
    Ok(counts)
}

/// `log`'s identification as Parquet into `w`, each sample's estimates also shown to
/// `observe`; each wheel's flag counts.
pub fn write_parquet<W: Write + Send>(
    log: &Log,
    config: &Config,
    options: &OutputOptions,
    w: W,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> anyhow::Result<[FlagCounts; 4]> {
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    let mut rows = ParquetRows::new(options, &roads, log.len(), w)?;
    let counts = identify_in_blocks(log, config, &mut |i, e| {
        observe(i, e);
        Ok(rows.sample(i, log.time_s[i], e)?)
    })?;
    rows.finish()?;
    Ok(counts)
}

/// Runs the estimator over `log` on its own thread, handing each sample's estimates to
/// `take` on this one in blocks; each wheel's flag counts. The first error `take`
/// returns stops the writing and is returned.
fn identify_in_blocks(
    log: &Log,
    config: &Config,
    take: &mut dyn FnMut(usize, &[WheelEstimate; 4]) -> anyhow::Result<()>,
) -> anyhow::Result<[FlagCounts; 4]> {
    config.validate()?;
    let (send, receive) = mpsc::sync_channel::<Vec<[WheelEstimate; 4]>>(4);
    std::thread::scope(|scope| {
        let estimator = scope.spawn(move || {
            let mut block = Vec::with_capacity(BLOCK);
            let estimator = identify_log(log, config, |_, e| {
                block.push(*e);
                if block.len() == BLOCK {
                    // A closed channel means the writer failed; its error is reported.
                    let _ = send.send(std::mem::replace(&mut block, Vec::with_capacity(BLOCK)));
                }
            });
            let _ = send.send(block);
            estimator
        });
        let mut i = 0;
        let written = receive.iter().try_for_each(|block| {
            block.iter().try_for_each(|e| {
                take(i, e)?;
                i += 1;
                anyhow::Ok(())
            })
        });
        drop(receive);
        let estimator = estimator
            .join()
            .map_err(|_| anyhow!("the estimator stopped unexpectedly"))??;
        written?;
        Ok(estimator.flag_counts())
    })
}
