//! Sensor faults and buses beyond white noise: what real logs carry.
//!
//! Contract:
//! - [`SensorModel::IDEAL`] changes nothing: a scenario with it gives the same log, bit
//!   for bit, as before this model existed.
//! - `torque_gain`: the logged wheel torque is the true one times this (brake pad
//!   friction varies ±15 %; a wrong engine-torque map is worse).
//! - `accel_bias_m_s2`: added to the logged a_x (a mounting tilt, an offset).
//! - `can_rate_hz`: each signal is sent on the bus at this rate as the mean over the
//!   interval since its last frame (as ECUs filter before they send), and the log holds
//!   the last frame's value until the next one.
//! - `speed_rate_hz` and `speed_lag_s`: the vehicle speed comes from a GNSS receiver,
//!   updated at this rate with the speed of `speed_lag_s` before, held between updates.
//! - `dropout_probability`: at each logged sample, with this probability one of the
//!   eleven signals (chosen at random) is missing (NaN).

/// The sensor faults and buses of a scenario; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorModel {
    pub torque_gain: f64,
    pub accel_bias_m_s2: f64,
    pub can_rate_hz: Option<f64>,
    pub speed_rate_hz: Option<f64>,
    pub speed_lag_s: f64,
    pub dropout_probability: f64,
}

impl SensorModel {
    pub const IDEAL: SensorModel = SensorModel {
        torque_gain: 1.0,
        accel_bias_m_s2: 0.0,
        can_rate_hz: None,
        speed_rate_hz: None,
        speed_lag_s: 0.0,
        dropout_probability: 0.0,
    };

    /// A production car's bus: 100 Hz CAN, a 10 Hz GNSS speed 0.1 s late, a_x 0.05 m/s²
    /// off, and the brake torque 15 % high.
    pub const PRODUCTION: SensorModel = SensorModel {
        torque_gain: 1.15,
        accel_bias_m_s2: 0.05,
        can_rate_hz: Some(100.0),
        speed_rate_hz: Some(10.0),
        speed_lag_s: 0.1,
        dropout_probability: 0.0,
    };
}

impl Default for SensorModel {
    fn default() -> Self {
        Self::IDEAL
    }
}

/// A signal sent at a bus rate as its interval mean, held between frames.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BusSignal {
    sum: f64,
    count: u32,
    held: Option<f64>,
}

impl BusSignal {
    /// Adds a measurement; on a frame, sends the interval's mean. The value the log holds.
    pub(crate) fn measure(&mut self, value: f64, frame: bool) -> f64 {
        self.sum += value;
        self.count += 1;
        if frame || self.held.is_none() {
            self.held = Some(self.sum / f64::from(self.count));
            self.sum = 0.0;
            self.count = 0;
        }
        self.held.unwrap_or(value)
    }

    /// The value of the last frame.
    pub(crate) fn held(&self) -> Option<f64> {
        self.held
    }
}

/// A GNSS speed: the speed of `lag_s` before, updated at `rate_hz`, held between.
#[derive(Debug, Clone, Default)]
pub(crate) struct LaggedSpeed {
    /// (time, speed) of the last `lag_s`, oldest first.
    history: std::collections::VecDeque<(f64, f64)>,
    held: Option<f64>,
    next_update_s: f64,
}

impl LaggedSpeed {
    pub(crate) fn measure(&mut self, time_s: f64, speed: f64, rate_hz: f64, lag_s: f64) -> f64 {
        self.history.push_back((time_s, speed));
        while self.history.len() > 1 && self.history[1].0 <= time_s - lag_s {
            self.history.pop_front();
        }
        if self.held.is_none() || time_s >= self.next_update_s {
            self.held = self.history.front().map(|&(_, v)| v);
            self.next_update_s = time_s + 1.0 / rate_hz;
        }
        self.held.unwrap_or(speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bus_signal_is_its_interval_mean_held() {
        let mut s = BusSignal::default();
        assert_eq!(s.measure(1.0, false), 1.0);
        assert_eq!(s.measure(2.0, false), 1.0);
        assert_eq!(s.measure(4.0, true), 3.0);
        assert_eq!(s.measure(10.0, false), 3.0);
    }

    #[test]
    fn a_gnss_speed_is_late_and_held() {
        let mut g = LaggedSpeed::default();
        // 1 kHz samples of v = t, 10 Hz updates, 0.1 s late.
        let out: Vec<f64> = (0..1000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                g.measure(t, t, 10.0, 0.1)
            })
            .collect();
        // At 0.55 s the last update was at 0.5 s, with the speed of 0.4 s.
        assert!((out[550] - 0.4).abs() < 1.5e-3, "{}", out[550]);
        assert_eq!(out[550], out[590]);
    }
}
