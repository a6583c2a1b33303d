//! The four-wheel streaming estimator and the batch API over a whole log.
//!
//! Contract:
//! - [`Estimator::new`] validates the configuration: the only fallible step.
//! - [`Estimator::push`] feeds one log sample to the four wheel estimators.
//! - The batch API over a whole log is [`crate::batch`].

use crate::checks::VehicleChecks;
use crate::config::Config;
use crate::error::ConfigError;
use crate::estimator::{WheelEstimate, WheelEstimator, WheelTotals};
use crate::flags::FlagCounts;
pub use crate::log::{Log, VehicleSample};
use crate::wheel::Wheel;

/// The four wheels' streaming estimators.
#[derive(Debug, Clone)]
pub struct Estimator {
    checks: VehicleChecks,
    wheels: [WheelEstimator; 4],
}

impl Estimator {
    pub fn new(config: &Config) -> Result<Self, ConfigError> {
        config.validate()?;
        Ok(Self {
            checks: VehicleChecks::new(config),
            wheels: Wheel::ALL.map(|w| WheelEstimator::new(w, config)),
        })
    }

    pub fn push(&mut self, sample: &VehicleSample) -> [WheelEstimate; 4] {
        let verdict = self.checks.push(sample);
        std::array::from_fn(|w| self.wheels[w].push(&sample.wheel(w, verdict)))
    }

    pub(crate) fn from_parts(checks: VehicleChecks, wheels: [WheelEstimator; 4]) -> Self {
        Self { checks, wheels }
    }

    pub fn wheel(&self, wheel: Wheel) -> &WheelEstimator {
        &self.wheels[wheel as usize]
    }

    /// Skipped samples per wheel.
    pub fn skipped(&self) -> [u64; 4] {
        self.wheels.each_ref().map(WheelEstimator::skipped)
    }

    /// Each wheel's flag counts.
    pub fn flag_counts(&self) -> [FlagCounts; 4] {
        self.wheels.each_ref().map(WheelEstimator::flag_counts)
    }

    /// What each wheel's run so far adds up to.
    pub fn totals(&self) -> [WheelTotals; 4] {
        self.wheels.each_ref().map(WheelEstimator::totals)
    }
}
