//! A log as the estimator reads it: one sample for the whole vehicle, and a whole log
//! in columns.
//!
//! Contract: pure data. [`Log::len`] is the shortest column's length, so a ragged log
//! cannot index out of bounds; [`Log::wheel_samples`] is what one wheel's estimator reads
//! of each sample, with the vehicle-level verdict of [`crate::checks`].

use crate::estimator::{VehicleVerdict, WheelSample};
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
            vehicle: verdict,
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
                        vehicle: verdict,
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
