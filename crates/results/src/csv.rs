//! The identification as CSV rows, one per sample and wheel, appended to a byte buffer.
//!
//! Contract:
//! - [`CsvRows::header`] writes the selected columns' names; [`CsvRows::sample`] writes
//!   sample `i`'s rows, wheel by wheel (`fl`, `fr`, `rl`, `rr`), in the selected columns.
//! - A value that is not available at a sample is an empty field. Numbers are written at
//!   the options' [`Precision`], except `time`, which is always written in full (its
//!   shortest round-trip text): rounding it would merge samples of a long log.
//! - The rows are those [`crate::rows::RowFilter`] keeps.
//! - Nothing is allocated per field: numbers go straight into the buffer
//!   ([`crate::number`]).

use roadid_core::{Config, ConfigError, Log, Wheel, WheelEstimate};
use roadid_io::csv_field;

use crate::columns::Column;
use crate::number::{push_number, Precision};
use crate::rows::{OutputOptions, RowFilter};

/// Writes an identification's rows as its samples arrive.
pub struct CsvRows {
    pub(crate) format: CsvFormat,
    pub(crate) filter: RowFilter,
}

/// How the kept rows are written: immutable, so that blocks of samples can be formatted
/// on several threads.
pub struct CsvFormat {
    options: OutputOptions,
    /// Each road's name as a CSV field.
    roads: Vec<Vec<u8>>,
}

/// `log`'s identification under `config` as CSV, on this thread: the bytes
/// [`crate::write::write_csv`] writes with the same options (it formats blocks on several
/// threads), for the browser, which has one.
pub fn identification_csv(
    log: &Log,
    config: &Config,
    options: OutputOptions,
) -> Result<Vec<u8>, ConfigError> {
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    let mut rows = CsvRows::new(options, &roads, log.len());
    let mut out = Vec::new();
    rows.header(&mut out);
    roadid_core::identify_log(log, config, |i, estimates| {
        rows.sample(&mut out, i, log.time_s[i], estimates);
    })?;
    Ok(out)
}

impl CsvRows {
    /// Rows for a log of `samples` samples identified against roads named `roads`.
    pub fn new(options: OutputOptions, roads: &[String], samples: usize) -> CsvRows {
        CsvRows {
            filter: RowFilter::new(&options, roads, samples),
            format: CsvFormat {
                options,
                roads: roads
                    .iter()
                    .map(|r| csv_field(r).as_bytes().to_vec())
                    .collect(),
            },
        }
    }

    /// The header line.
    pub fn header(&self, out: &mut Vec<u8>) {
        self.format.header(out);
    }

    /// Sample `i`'s rows (those [`crate::Rows`] keeps), at `time` \[s\].
    pub fn sample(
        &mut self,
        out: &mut Vec<u8>,
        i: usize,
        time: f64,
        estimates: &[WheelEstimate; 4],
    ) {
        let keep = self.filter.keep(i, estimates);
        self.format.sample(out, i, time, estimates, keep);
    }
}

impl CsvFormat {
    /// The header line.
    pub fn header(&self, out: &mut Vec<u8>) {
        for (k, column) in self.options.columns.iter().enumerate() {
            if k > 0 {
                out.push(b',');
            }
            out.extend_from_slice(column.name().as_bytes());
        }
        out.push(b'\n');
    }

    /// Sample `i`'s rows for the wheels `keep` names, at `time` \[s\].
    pub fn sample(
        &self,
        out: &mut Vec<u8>,
        i: usize,
        time: f64,
        estimates: &[WheelEstimate; 4],
        keep: [bool; 4],
    ) {
        // The time's text, written once and copied for the sample's other rows.
        let mut time_text: Option<std::ops::Range<usize>> = None;
        for ((wheel, e), keep) in Wheel::ALL.iter().zip(estimates).zip(keep) {
            if keep {
                self.row(out, (*wheel, i), e, time, &mut time_text);
            }
        }
    }

    /// The row of `(wheel, sample)`.
    fn row(
        &self,
        out: &mut Vec<u8>,
        (wheel, i): (Wheel, usize),
        e: &WheelEstimate,
        time: f64,
        time_text: &mut Option<std::ops::Range<usize>>,
    ) {
        let p = self.options.precision;
        let id = e.identification;
        for (k, column) in self.options.columns.iter().enumerate() {
            if k > 0 {
                out.push(b',');
            }
            match column {
                Column::Time => match time_text.clone() {
                    Some(range) => out.extend_from_within(range),
                    None => {
                        let start = out.len();
                        push_number(out, time, Precision::Full);
                        *time_text = Some(start..out.len());
                    }
                },
                Column::Wheel => out.extend_from_slice(wheel.code().as_bytes()),
                Column::Road => {
                    let name = id.and_then(|d| self.roads.get(d.road));
                    out.extend_from_slice(name.map_or(&b""[..], Vec::as_slice));
                }
                Column::Flags => {
                    for (n, name) in e.flags.names().enumerate() {
                        if n > 0 {
                            out.push(b'|');
                        }
                        out.extend_from_slice(name.as_bytes());
                    }
                }
                Column::RoadTrue => {
                    let road = self.options.road_true(wheel.index(), i);
                    out.extend_from_slice(csv_field(road.unwrap_or("")).as_bytes());
                }
                Column::MuMaxTrue => {
                    if let Some(v) = self.options.mu_max_true(wheel.index(), i) {
                        push_number(out, v, p);
                    }
                }
                numeric => {
                    if let Some(v) = numeric.number(e) {
                        push_number(out, v, p);
                    }
                }
            }
        }
        out.push(b'\n');
    }
}
