//! How `roadid identify` and `roadid batch` write a log's results: CSV (its columns,
//! precision and rows chosen by [`CsvArgs`]) or MF4, by the output's extension.
//!
//! The estimator runs on its own thread and hands the writer blocks of samples through a
//! bounded channel, so identification and formatting overlap on two cores while memory
//! stays at a few blocks whatever the log's length.

use std::io::{self, Write};
use std::path::Path;
use std::sync::mpsc;

use anyhow::{anyhow, bail};
use roadid_core::{identify_log, Config, FlagCounts, Log, WheelEstimate};
use roadid_results::{parse_columns, Column, CsvOptions, CsvRows, Precision, Rows};

/// What the CSV output holds.
#[derive(clap::Args, Clone, Default)]
pub struct CsvArgs {
    /// CSV: significant digits of each number, 1 to 17, or `full` for text that reads
    /// back exactly [default: 6]. Time is always written in full.
    #[arg(long, value_name = "N|full")]
    precision: Option<String>,
    /// CSV: the columns to write, in this order (e.g. `time,wheel,road,mu_max,flags`).
    #[arg(long, value_name = "A,B,...")]
    columns: Option<String>,
    /// CSV: keep every Nth sample only.
    #[arg(long, value_name = "N", conflicts_with = "changes")]
    every: Option<usize>,
    /// CSV: only the rows where a wheel's identification (road, mu_max, s_op or flags, as
    /// written) changes, with each wheel's first and last sample.
    #[arg(long)]
    changes: bool,
}

impl CsvArgs {
    /// The options these arguments ask for, checked.
    pub fn options(&self) -> anyhow::Result<CsvOptions> {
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
        Ok(CsvOptions {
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
                "{}: {} shape CSV output; an MF4 result holds every sample in full",
                out.display(),
                given.join(", ")
            );
        }
        Ok(())
    }
}

/// Whether `out` names an MF4 file (by its extension).
pub fn is_mf4(out: &Path) -> bool {
    out.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mf4"))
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
    options: CsvOptions,
    w: &mut dyn Write,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> anyhow::Result<[FlagCounts; 4]> {
    config.validate()?;
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    let mut rows = CsvRows::new(options, &roads, log.len());
    let mut out = Vec::with_capacity(2 * FLUSH);
    rows.header(&mut out);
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
            for e in &block {
                observe(i, e);
                rows.sample(&mut out, i, log.time_s[i], e);
                i += 1;
            }
            if out.len() >= FLUSH {
                w.write_all(&out)?;
                out.clear();
            }
            io::Result::Ok(())
        });
        drop(receive);
        let estimator = estimator
            .join()
            .map_err(|_| anyhow!("the estimator stopped unexpectedly"))??;
        written.and_then(|()| w.write_all(&out))?;
        Ok(estimator.flag_counts())
    })
}
