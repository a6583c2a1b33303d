//! The options that shape `roadid identify`'s and `roadid batch`'s CSV and Parquet
//! results ([`CsvArgs`]), and the truth marks they carry ([`with_marks`]); the writing is
//! `roadid_results::write`'s.

use std::path::Path;
use std::sync::Arc;

use anyhow::{anyhow, bail};
use roadid_results::{parse_columns, Column, OutputOptions, Precision, Rows};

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

/// `options` with the log's truth when it came from marks (`marks` names their file): a
/// result then carries `road_true` and `mu_max_true`. The truth is moved out of `loaded`
/// (the writing needs only its log), not copied. A truth column asked for by `--columns`
/// without marks is an error.
pub fn with_marks(
    options: OutputOptions,
    loaded: &mut roadid_io::LoadedLog,
    marks: Option<&Path>,
) -> anyhow::Result<OutputOptions> {
    let options = match marks {
        Some(_) => options.with_truth(Arc::new(std::mem::take(&mut loaded.truth))),
        None => options,
    };
    options.check_truth()?;
    Ok(options)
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
            truth: None,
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
