//! The identification as CSV rows, one per sample and wheel, appended to a byte buffer.
//!
//! Contract:
//! - [`CsvRows::header`] writes the selected columns' names; [`CsvRows::sample`] writes
//!   sample `i`'s rows, wheel by wheel (`fl`, `fr`, `rl`, `rr`), in the selected columns.
//! - A value that is not available at a sample is an empty field. Numbers are written at
//!   the options' [`Precision`], except `time`, which is always written in full (its
//!   shortest round-trip text): rounding it would merge samples of a long log.
//! - [`Rows::Every`]`(n)` keeps samples 0, n, 2n, …. [`Rows::Changes`] keeps, per wheel,
//!   the first sample, every sample whose identification as written differs from the
//!   wheel's last written row (road, μmax, s_op and flags, at the options' precision),
//!   and the last sample, so that each row holds until the next.
//! - Nothing is allocated per field: numbers go straight into the buffer
//!   ([`crate::number`]).

use roadid_core::{Wheel, WheelEstimate};
use roadid_io::csv_field;

use crate::columns::Column;
use crate::error::ResultsError;
use crate::number::{push_number, Precision};

/// Which samples get rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rows {
    All,
    /// Every nth sample (n ≥ 1).
    Every(usize),
    /// Where the identification changes (and the first and last samples).
    Changes,
}

impl Rows {
    /// `--every n`, checked.
    pub fn every(n: usize) -> Result<Rows, ResultsError> {
        if n == 0 {
            return Err(ResultsError::ZeroEvery { every: n });
        }
        Ok(if n == 1 { Rows::All } else { Rows::Every(n) })
    }
}

/// What the CSV output holds.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvOptions {
    pub columns: Vec<Column>,
    pub precision: Precision,
    pub rows: Rows,
}

impl Default for CsvOptions {
    fn default() -> Self {
        CsvOptions {
            columns: Column::ALL.to_vec(),
            precision: Precision::DEFAULT,
            rows: Rows::All,
        }
    }
}

/// Writes an identification's rows as its samples arrive.
pub struct CsvRows {
    options: CsvOptions,
    /// Each road's name as a CSV field.
    roads: Vec<Vec<u8>>,
    samples: usize,
    /// Per wheel, its last written row's identification as text ([`Rows::Changes`]).
    last: [Option<Vec<u8>>; 4],
    key: Vec<u8>,
    time: Vec<u8>,
}

impl CsvRows {
    /// Rows for a log of `samples` samples identified against roads named `roads`.
    pub fn new(options: CsvOptions, roads: &[String], samples: usize) -> CsvRows {
        CsvRows {
            options,
            roads: roads
                .iter()
                .map(|r| csv_field(r).as_bytes().to_vec())
                .collect(),
            samples,
            last: Default::default(),
            key: Vec::with_capacity(64),
            time: Vec::with_capacity(32),
        }
    }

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

    /// Sample `i`'s rows (those [`Rows`] keeps), at `time` \[s\].
    pub fn sample(
        &mut self,
        out: &mut Vec<u8>,
        i: usize,
        time: f64,
        estimates: &[WheelEstimate; 4],
    ) {
        let keep_all = match self.options.rows {
            Rows::All => true,
            Rows::Every(n) => i % n == 0,
            Rows::Changes => false,
        };
        if keep_all || self.options.rows == Rows::Changes {
            self.time.clear();
            push_number(&mut self.time, time, Precision::Full);
        }
        for (k, (wheel, e)) in Wheel::ALL.iter().zip(estimates).enumerate() {
            if keep_all || (self.options.rows == Rows::Changes && self.changed(k, i, e)) {
                self.row(out, *wheel, e);
            }
        }
    }

    /// Whether wheel `k`'s identification at sample `i` differs from its last row (and
    /// remembers it if so); the first and last samples always count as changes.
    fn changed(&mut self, k: usize, i: usize, e: &WheelEstimate) -> bool {
        self.key.clear();
        let p = self.options.precision;
        if let Some(id) = e.identification {
            self.key
                .extend_from_slice(self.roads.get(id.road).map_or(&b""[..], Vec::as_slice));
            self.key.push(b',');
            push_number(&mut self.key, id.mu_max, p);
            self.key.push(b',');
            push_number(&mut self.key, id.optimal_slip, p);
        }
        self.key.push(b',');
        self.key.extend_from_slice(&e.flags.bits().to_le_bytes());
        let same = self.last[k].as_deref() == Some(self.key.as_slice());
        if same && i + 1 != self.samples {
            return false;
        }
        let last = self.last[k].get_or_insert_with(Vec::new);
        last.clear();
        last.extend_from_slice(&self.key);
        true
    }

    fn row(&self, out: &mut Vec<u8>, wheel: Wheel, e: &WheelEstimate) {
        let p = self.options.precision;
        let id = e.identification;
        let number = |out: &mut Vec<u8>, v: Option<f64>| {
            if let Some(v) = v.filter(|v| v.is_finite()) {
                push_number(out, v, p);
            }
        };
        for (k, column) in self.options.columns.iter().enumerate() {
            if k > 0 {
                out.push(b',');
            }
            match column {
                Column::Time => out.extend_from_slice(&self.time),
                Column::Wheel => out.extend_from_slice(wheel.code().as_bytes()),
                Column::Slip => number(out, e.slip),
                Column::Mu => number(out, e.mu),
                Column::Fx => number(out, e.fx_n),
                Column::Fz => number(out, e.fz_n),
                Column::Road => {
                    let name = id.and_then(|d| self.roads.get(d.road));
                    out.extend_from_slice(name.map_or(&b""[..], Vec::as_slice));
                }
                Column::MuMax => number(out, id.map(|d| d.mu_max)),
                Column::SOp => number(out, id.map(|d| d.optimal_slip)),
                Column::Confidence => number(out, id.map(|d| d.confidence)),
                Column::MuMaxTable => number(out, id.map(|d| d.mu_max_table)),
                Column::Scale => number(out, id.map(|d| d.scale)),
                Column::ScaleStd => number(out, id.map(|d| d.scale_std())),
                Column::TargetSlip => number(out, Some(e.target_slip)),
                Column::Flags => {
                    for (n, name) in e.flags.names().enumerate() {
                        if n > 0 {
                            out.push(b'|');
                        }
                        out.extend_from_slice(name.as_bytes());
                    }
                }
            }
        }
        out.push(b'\n');
    }
}
