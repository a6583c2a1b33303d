//! The four-wheel streaming estimator and the batch API over a whole log.
//!
//! Contract:
//! - [`Estimator::new`] validates the configuration: the only fallible step.
//! - [`Estimator::push`] feeds one log sample to the four wheel estimators.
//! - The batch API over a whole log is [`crate::batch`].

use crate::checks::{VehicleChecks, VehicleVerdict};
use crate::config::Config;
use crate::error::ConfigError;
use crate::estimator::{WheelEstimate, WheelEstimator, WheelSample};
use crate::flags::FlagCounts;
use crate::wheel::Wheel;

/// One log sample for the whole vehicle; wheels in [`Wheel::ALL`] order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSample {
    pub time_s: f64,
    pub vehicle_speed_m_s: f64,
    pub longitudinal_accel_m_s2: f64,
    pub wheel_speed_rad_s: [f64; 4],
    pub wheel_torque_nm: [f64; 4],
}

impl VehicleSample {
    /// True when every value of the sample is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.time_s,
            self.vehicle_speed_m_s,
            self.longitudinal_accel_m_s2,
        ]
        .iter()
        .chain(&self.wheel_speed_rad_s)
        .chain(&self.wheel_torque_nm)
        .all(|v| v.is_finite())
    }

    /// What wheel `index`'s estimator reads of this sample, with the vehicle-level
    /// verdict ([`crate::checks`]).
    pub fn wheel(&self, index: usize, verdict: VehicleVerdict) -> WheelSample {
        WheelSample {
            time_s: self.time_s,
            vehicle_speed_m_s: self.vehicle_speed_m_s,
            longitudinal_accel_m_s2: self.longitudinal_accel_m_s2,
            wheel_speed_rad_s: self.wheel_speed_rad_s[index],
            torque_nm: self.wheel_torque_nm[index],
            vehicle_flags: verdict.flags,
            torque_gain: verdict.torque_gain,
        }
    }
}

/// A log in columns, as the estimator reads it. All columns have [`Log::len`] values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Log {
    pub time_s: Vec<f64>,
    pub vehicle_speed_m_s: Vec<f64>,
    pub longitudinal_accel_m_s2: Vec<f64>,
    pub wheel_speed_rad_s: [Vec<f64>; 4],
    pub wheel_torque_nm: [Vec<f64>; 4],
}

impl Log {
    /// The number of samples: the shortest column's length, so a ragged log cannot index out of bounds.
    pub fn len(&self) -> usize {
        let wheels = self
            .wheel_speed_rad_s
            .iter()
            .chain(&self.wheel_torque_nm)
            .map(Vec::len);
        [
            self.time_s.len(),
            self.vehicle_speed_m_s.len(),
            self.longitudinal_accel_m_s2.len(),
        ]
        .into_iter()
        .chain(wheels)
        .min()
        .unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// What wheel `wheel`'s estimator reads of each sample, in order, with each sample's
    /// vehicle verdict from `verdicts` ([`crate::checks::vehicle_verdicts`];
    /// [`VehicleVerdict::NONE`] past its end): the batch loops' inner iterator, with no
    /// bounds check per sample.
    pub fn wheel_samples<'a>(
        &'a self,
        wheel: Wheel,
        verdicts: &'a [VehicleVerdict],
    ) -> impl Iterator<Item = WheelSample> + 'a {
        let w = wheel as usize;
        let verdicts = verdicts
            .iter()
            .copied()
            .chain(std::iter::repeat(VehicleVerdict::NONE));
        self.time_s
            .iter()
            .copied()
            .zip(self.vehicle_speed_m_s.iter().copied())
            .zip(self.longitudinal_accel_m_s2.iter().copied())
            .zip(self.wheel_speed_rad_s[w].iter().copied())
            .zip(self.wheel_torque_nm[w].iter().copied())
            .zip(verdicts)
            .map(
                |(
                    (
                        (((time_s, vehicle_speed_m_s), longitudinal_accel_m_s2), wheel_speed_rad_s),
                        torque_nm,
                    ),
                    verdict,
                )| {
                    WheelSample {
                        time_s,
                        vehicle_speed_m_s,
                        longitudinal_accel_m_s2,
                        wheel_speed_rad_s,
                        torque_nm,
                        vehicle_flags: verdict.flags,
                        torque_gain: verdict.torque_gain,
                    }
                },
            )
    }

    /// Sample `i`, or `None` past the end.
    pub fn sample(&self, i: usize) -> Option<VehicleSample> {
        if i >= self.len() {
            return None;
        }
        Some(VehicleSample {
            time_s: self.time_s[i],
            vehicle_speed_m_s: self.vehicle_speed_m_s[i],
            longitudinal_accel_m_s2: self.longitudinal_accel_m_s2[i],
            wheel_speed_rad_s: std::array::from_fn(|w| self.wheel_speed_rad_s[w][i]),
            wheel_torque_nm: std::array::from_fn(|w| self.wheel_torque_nm[w][i]),
        })
    }

    pub fn push(&mut self, s: &VehicleSample) {
        self.time_s.push(s.time_s);
        self.vehicle_speed_m_s.push(s.vehicle_speed_m_s);
        self.longitudinal_accel_m_s2.push(s.longitudinal_accel_m_s2);
        for w in 0..4 {
            self.wheel_speed_rad_s[w].push(s.wheel_speed_rad_s[w]);
            self.wheel_torque_nm[w].push(s.wheel_torque_nm[w]);
        }
    }
}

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
}
