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
    pub slip: Vec<f64>,
    pub mu: Vec<f64>,
    pub fx: Vec<f64>,
    pub fz: Vec<f64>,
    pub road: Vec<i32>,
    pub mu_max: Vec<f64>,
    pub s_op: Vec<f64>,
    pub confidence: Vec<f64>,
    pub mu_max_table: Vec<f64>,
    pub scale: Vec<f64>,
    pub scale_std: Vec<f64>,
    pub target_slip: Vec<f64>,
    pub flags: Vec<u16>,
}

impl ResultArrays {
    /// `log` identified with `config`: its columns, and the estimator (its flag counts).
    pub fn identify(log: &Log, config: &Config) -> Result<(ResultArrays, Estimator), ConfigError> {
        let mut arrays = ResultArrays::default();
        let estimator = identify_log(log, config, |i, estimates| {
            for (k, e) in estimates.iter().enumerate() {
                arrays.push(log.time_s[i], k as u8, e);
            }
        })?;
        Ok((arrays, estimator))
    }

    fn push(&mut self, time: f64, wheel: u8, e: &WheelEstimate) {
        let nan = |column: Column| column.number(e).unwrap_or(f64::NAN);
        self.time.push(time);
        self.wheel.push(wheel);
        self.slip.push(nan(Column::Slip));
        self.mu.push(nan(Column::Mu));
        self.fx.push(nan(Column::Fx));
        self.fz.push(nan(Column::Fz));
        let road = e
            .identification
            .map(|d| i32::try_from(d.road).unwrap_or(-1));
        self.road.push(road.unwrap_or(-1));
        self.mu_max.push(nan(Column::MuMax));
        self.s_op.push(nan(Column::SOp));
        self.confidence.push(nan(Column::Confidence));
        self.mu_max_table.push(nan(Column::MuMaxTable));
        self.scale.push(nan(Column::Scale));
        self.scale_std.push(nan(Column::ScaleStd));
        self.target_slip.push(e.target_slip);
        self.flags.push(e.flags.bits());
    }

    /// The `f64` columns by name, in [`crate::Column::ALL`] order.
    pub fn numbers(&self) -> [(&'static str, &[f64]); 12] {
        [
            ("time", &self.time),
            ("slip", &self.slip),
            ("mu", &self.mu),
            ("fx", &self.fx),
            ("fz", &self.fz),
            ("mu_max", &self.mu_max),
            ("s_op", &self.s_op),
            ("confidence", &self.confidence),
            ("mu_max_table", &self.mu_max_table),
            ("scale", &self.scale),
            ("scale_std", &self.scale_std),
            ("target_slip", &self.target_slip),
        ]
    }
}
