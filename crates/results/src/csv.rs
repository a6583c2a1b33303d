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
//!   ([`crate::number`]). A wheel's number equal to its previous row's in the same column
//!   (a held identification's μmax, s_op, scale) is copied as text, not formatted again
//!   ([`RepeatedText`]).

use roadid_core::{Config, ConfigError, Log, Wheel, WheelEstimate};
use roadid_io::csv_field;

use crate::columns::Column;
use crate::number::{push_number, push_number_in_room, Precision, ROOM};
use crate::rows::{OutputOptions, RowFilter};

/// Writes an identification's rows as its samples arrive.
pub struct CsvRows {
    pub(crate) format: CsvFormat,
    pub(crate) filter: RowFilter,
    repeated: RepeatedText,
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
            repeated: RepeatedText::default(),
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
        self.format
            .sample(out, (i, time), estimates, keep, &mut self.repeated);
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

    /// Sample `i`'s rows for the wheels `keep` names, at `time` \[s\]; `repeated` holds
    /// the numbers' text of each wheel's previous row written with it.
    pub fn sample(
        &self,
        out: &mut Vec<u8>,
        (i, time): (usize, f64),
        estimates: &[WheelEstimate; 4],
        keep: [bool; 4],
        repeated: &mut RepeatedText,
    ) {
        // The time's text, written once and copied for the sample's other rows.
        let mut time_text: Option<std::ops::Range<usize>> = None;
        for ((wheel, e), keep) in Wheel::ALL.iter().zip(estimates).zip(keep) {
            if keep {
                let previous = repeated.of(*wheel, self.options.columns.len());
                self.row(out, (*wheel, i), e, (time, &mut time_text), previous);
            }
        }
    }

    /// The row of `(wheel, sample)`; `previous` the wheel's last numbers' text by column.
    fn row(
        &self,
        out: &mut Vec<u8>,
        (wheel, i): (Wheel, usize),
        e: &WheelEstimate,
        (time, time_text): (f64, &mut Option<std::ops::Range<usize>>),
        previous: &mut [NumberText],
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
                        previous[k].push(out, v, p);
                    }
                }
            }
        }
        out.push(b'\n');
    }
}

/// Each wheel's last number text by column, for the rows a writer writes in order.
#[derive(Default)]
pub struct RepeatedText {
    wheels: [Vec<NumberText>; 4],
}

impl RepeatedText {
    /// `wheel`'s texts, one per column of `columns`.
    fn of(&mut self, wheel: Wheel, columns: usize) -> &mut [NumberText] {
        let texts = &mut self.wheels[wheel.index()];
        texts.resize(columns, NumberText::default());
        texts
    }
}

/// A number and its text as last written in one column of one wheel's rows.
#[derive(Clone, Copy)]
pub struct NumberText {
    bits: u64,
    len: usize,
    room: [u8; ROOM],
}

impl Default for NumberText {
    fn default() -> NumberText {
        NumberText {
            bits: 0,
            len: 0,
            room: [0; ROOM],
        }
    }
}

impl NumberText {
    /// Appends `x` at `precision`: the kept text where `x` is the number last written
    /// (same bits), else newly formatted, and kept. Both copies move the whole room, a
    /// fixed size, and cut to the text's length after.
    fn push(&mut self, out: &mut Vec<u8>, x: f64, precision: Precision) {
        let start = out.len();
        if self.len == 0 || self.bits != x.to_bits() {
            self.len = push_number_in_room(out, x, precision);
            self.bits = x.to_bits();
            self.room.copy_from_slice(&out[start..start + ROOM]);
        } else {
            out.extend_from_slice(&self.room);
        }
        out.truncate(start + self.len);
    }
}
