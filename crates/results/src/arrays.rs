//! The identification as columns of numbers in memory, one entry per sample and wheel in
//! the CSV output's row order (sample by sample, `fl`, `fr`, `rl`, `rr`): what the Python
//! package hands to numpy.
//!
//! Contract: every [`crate::Column`] has its array, all of one length; a value not
//! available at a sample is NaN; `wheel` holds 0 to 3 (`fl`, `fr`, `rl`, `rr`); `road`
//! the road's index in the table, -1 where none is identified; `flags` the bits of
//! `roadid_core::SampleFlags`. The numbers are the estimator's `f64`s, unrounded.
//! - [`TruthArrays`] are the marked truth's two columns in the same row order, as the
//!   CSV's `road_true` and `mu_max_true` give them ([`OutputOptions::road_true`]).

use roadid_core::{identify_log, Config, ConfigError, Estimator, Log, WheelEstimate};

use crate::columns::Column;
use crate::rows::OutputOptions;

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

/// The truth's columns: `road_true` as an index into `road_names` (-1 where no mark gives
/// a road), `mu_max_true` (NaN where no mark gives one).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TruthArrays {
    pub road_names: Vec<String>,
    pub road_true: Vec<i32>,
    pub mu_max_true: Vec<f64>,
}

impl TruthArrays {
    /// The truth `options` carry, for a log of `samples` samples.
    pub fn of(options: &OutputOptions, samples: usize) -> TruthArrays {
        let mut arrays = TruthArrays::default();
        for i in 0..samples {
            for wheel in 0..4 {
                let road = options.road_true(wheel, i).map(|name| arrays.code(name));
                arrays.road_true.push(road.unwrap_or(-1));
                let mu = options.mu_max_true(wheel, i);
                arrays.mu_max_true.push(mu.unwrap_or(f64::NAN));
            }
        }
        arrays
    }

    /// `name`'s index in the names, added at its first sample.
    fn code(&mut self, name: &str) -> i32 {
        let known = self.road_names.iter().position(|n| n == name);
        let index = known.unwrap_or_else(|| {
            self.road_names.push(name.to_string());
            self.road_names.len() - 1
        });
        i32::try_from(index).unwrap_or(-1)
    }
}
