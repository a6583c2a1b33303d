//! The identification as columns of numbers in memory, one entry per sample and wheel in
//! the CSV output's row order (sample by sample, `fl`, `fr`, `rl`, `rr`): what the Python
//! package hands to numpy.
//!
//! Contract: every [`crate::Column`] has its array, all of one length; a value not
//! available at a sample is NaN; `wheel` holds 0 to 3 (`fl`, `fr`, `rl`, `rr`); `road`
//! the road's index in the table, -1 where none is identified; `flags` the bits of
//! `roadid_core::SampleFlags`. The numbers are the estimator's `f64`s, unrounded.

use roadid_core::{identify_log, Config, ConfigError, Estimator, Log, WheelEstimate};

use crate::columns::Column;

/// The identification's columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ResultArrays {
    pub time: Vec<f64>,
    pub wheel: Vec<u8>,
    pub road: Vec<i32>,
    pub flags: Vec<u16>,
    /// Every number column but `time`, in [`Column::ALL`] order ([`numeric_columns`]).
    numbers: Vec<(Column, Vec<f64>)>,
}

/// The columns that are an estimate's numbers ([`Column::number`]), in
/// [`Column::ALL`] order.
pub fn numeric_columns() -> impl Iterator<Item = Column> {
    Column::ALL.into_iter().filter(|c| c.is_number())
}

impl ResultArrays {
    /// `log` identified with `config`: its columns, and the estimator (its flag counts).
    pub fn identify(log: &Log, config: &Config) -> Result<(ResultArrays, Estimator), ConfigError> {
        let mut arrays = ResultArrays {
            numbers: numeric_columns().map(|c| (c, Vec::new())).collect(),
            ..ResultArrays::default()
        };
        let estimator = identify_log(log, config, |i, estimates| {
            for (k, e) in estimates.iter().enumerate() {
                arrays.push(log.time_s[i], k as u8, e);
            }
        })?;
        Ok((arrays, estimator))
    }

    fn push(&mut self, time: f64, wheel: u8, e: &WheelEstimate) {
        self.time.push(time);
        self.wheel.push(wheel);
        let road = e
            .identification
            .map(|d| i32::try_from(d.road).unwrap_or(-1));
        self.road.push(road.unwrap_or(-1));
        self.flags.push(e.flags.bits());
        for (column, values) in &mut self.numbers {
            values.push(column.number(e).unwrap_or(f64::NAN));
        }
    }

    /// The `f64` columns by name, `time` first, then in [`crate::Column::ALL`] order.
    pub fn numbers(&self) -> impl Iterator<Item = (&'static str, &[f64])> {
        let time = std::iter::once(("time", self.time.as_slice()));
        time.chain(self.numbers.iter().map(|(c, v)| (c.name(), v.as_slice())))
    }

    /// The column `column`'s values, if it is a number column.
    pub fn column(&self, column: Column) -> Option<&[f64]> {
        if column == Column::Time {
            return Some(&self.time);
        }
        self.numbers
            .iter()
            .find(|(c, _)| *c == column)
            .map(|(_, v)| v.as_slice())
    }
}
