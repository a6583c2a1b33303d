//! A log sample's plausible ranges, derived once from the configuration.
//!
//! Contract:
//! - [`SignalLimits::new`] derives them from the vehicle, the road table and
//!   `input.limits` ([`crate::input::InputLimits`]):
//!   - vehicle speed and every wheel's rim speed ω·R within [−reverse, top speed];
//!   - |a_x| ≤ `max_accel_m_s2` (2 g by default);
//!   - |wheel torque| ≤ `torque_margin` · (the table's largest μmax) · M·g · R: what a
//!     wheel carrying the whole car could transmit on the grippiest road, with a margin;
//!   - a value equal to a configured sentinel (float32's largest, the usual "invalid"
//!     marker, compared at `f32` precision) is missing, not a number.
//! - A sample that fails a check is treated like a non-finite one: the estimator skips
//!   it, counts it and flags it ([`crate::SampleFlags`]); the log reader counts it per
//!   signal and reports the first. Nothing here allocates per sample.
//! - |μ| beyond `mu_margin` · (the table's largest μmax) is not physical: the estimator
//!   flags it and keeps it out of the recognition window.

use crate::bounds::Bounds;
use crate::config::Config;
use crate::load::GRAVITY_M_S2;
use crate::road::Road;

/// Whether `value` is a sentinel of `sentinels`, compared at `f32` precision (a float32
/// marker read into an `f64`, or typed in a CSV with seven digits, is the same marker).
pub fn is_sentinel(value: f64, sentinels: &[f64]) -> bool {
    sentinels
        .iter()
        .any(|&s| value == s || (value as f32 == s as f32 && (s as f32).is_finite()))
}

/// Which of a sample's signals a check concerns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SignalKind {
    VehicleSpeed,
    Acceleration,
    WheelSpeed,
    WheelTorque,
}

impl SignalKind {
    pub const ALL: [SignalKind; 4] = [
        SignalKind::VehicleSpeed,
        SignalKind::Acceleration,
        SignalKind::WheelSpeed,
        SignalKind::WheelTorque,
    ];
}

/// A sample's plausible ranges, derived from a validated configuration. Every range is
/// closed (its ends are plausible).
#[derive(Debug, Clone, PartialEq)]
pub struct SignalLimits {
    pub vehicle_speed_m_s: Bounds,
    pub accel_m_s2: Bounds,
    pub wheel_speed_rad_s: Bounds,
    pub wheel_torque_nm: Bounds,
    /// |μ| above this is not physical.
    pub max_abs_mu: f64,
    pub sentinels: Vec<f64>,
    /// Per [`SignalKind`], whether some sentinel lies inside its bounds (rarely): only
    /// then does a plausible-looking value need the sentinel test.
    sentinel_inside: [bool; 4],
}

/// The largest μmax of a road table (1 where there is none above 0).
fn largest_mu_max(roads: &[Road]) -> f64 {
    let mu = roads.iter().map(|r| r.peak().mu_max).fold(0.0, f64::max);
    if mu > 0.0 {
        mu
    } else {
        1.0
    }
}

impl SignalLimits {
    pub fn new(config: &Config) -> Self {
        let l = &config.input.limits;
        let v = &config.vehicle;
        let mu = largest_mu_max(&config.roads);
        let torque = l.torque_margin * mu * v.mass_kg * GRAVITY_M_S2 * v.wheel_radius_m;
        let radius = v.wheel_radius_m;
        let mut limits = Self {
            vehicle_speed_m_s: Bounds::closed(-l.reverse_speed_m_s, l.top_speed_m_s, "m/s"),
            accel_m_s2: Bounds::closed(-l.max_accel_m_s2, l.max_accel_m_s2, "m/s²"),
            wheel_speed_rad_s: Bounds::closed(
                -l.reverse_speed_m_s / radius,
                l.top_speed_m_s / radius,
                "rad/s",
            ),
            wheel_torque_nm: Bounds::closed(-torque, torque, "N·m"),
            max_abs_mu: l.mu_margin * mu,
            sentinels: l.sentinels.clone(),
            sentinel_inside: [false; 4],
        };
        limits.sentinel_inside = SignalKind::ALL.map(|kind| {
            let bounds = limits.bounds(kind);
            limits.sentinels.iter().any(|&s| bounds.contains(s))
        });
        limits
    }

    /// The range of a signal of `kind`.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn bounds(&self, kind: SignalKind) -> Bounds {
        match kind {
            SignalKind::VehicleSpeed => self.vehicle_speed_m_s,
            SignalKind::Acceleration => self.accel_m_s2,
            SignalKind::WheelSpeed => self.wheel_speed_rad_s,
            SignalKind::WheelTorque => self.wheel_torque_nm,
        }
    }

    /// Whether the values of one sample's signals, in [`SignalKind::ALL`] order, are all
    /// plausible: the estimator's per-sample test, eight comparisons (a NaN fails them)
    /// and the sentinel test only where a sentinel lies inside a range.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn plausible(&self, values: [f64; 4]) -> bool {
        let inside = SignalKind::ALL
            .into_iter()
            .zip(values)
            .fold(true, |ok, (kind, v)| {
                let b = self.bounds(kind);
                ok & (v >= b.low) & (v <= b.high)
            });
        inside
            && !(self.sentinel_inside.iter().any(|&s| s)
                && values.iter().any(|&v| is_sentinel(v, &self.sentinels)))
    }

    /// How a value of a signal of `kind` reads: usable, missing or out of range.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn check(&self, kind: SignalKind, value: f64) -> Reading {
        let sentinel = || is_sentinel(value, &self.sentinels);
        if self.bounds(kind).contains(value) {
            if self.sentinel_inside[kind as usize] && sentinel() {
                Reading::Missing
            } else {
                Reading::Plausible
            }
        } else if !value.is_finite() || sentinel() {
            Reading::Missing
        } else {
            Reading::OutOfRange
        }
    }
}

/// What a check makes of one value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    Plausible,
    /// Not finite, or a sentinel.
    Missing,
    OutOfRange,
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn signal_limits_by_hand() {
        let config = Config::default();
        let limits = SignalLimits::new(&config);
        // Dry asphalt's peak (the table's largest μmax, from its closed form), the
        // default car's 1230 kg and 0.298 m, and the margin 2.
        let road = Road::new("dry asphalt", 1.280, 23.99, 0.52);
        let s = (road.c1 * road.c2 / road.c3).ln() / road.c2;
        let mu = road.mu(s);
        let torque = 2.0 * mu * 1230.0 * 9.80665 * 0.298;
        assert!((limits.wheel_torque_nm.high - torque).abs() < 1e-6 * torque);
        assert!((limits.max_abs_mu - 1.5 * mu).abs() < 1e-12);
        assert_eq!(limits.wheel_speed_rad_s.high, 100.0 / 0.298);
        assert_eq!(limits.accel_m_s2.high, 2.0 * 9.80665);
        use SignalKind::*;
        assert_eq!(limits.check(WheelTorque, 3.4028235e38), Reading::Missing);
        assert_eq!(
            limits.check(WheelTorque, f64::from(f32::MAX)),
            Reading::Missing
        );
        assert_eq!(limits.check(WheelTorque, 1e20), Reading::OutOfRange);
        assert_eq!(
            limits.check(WheelTorque, -torque * 0.99),
            Reading::Plausible
        );
        assert_eq!(limits.check(WheelSpeed, -80.0), Reading::OutOfRange);
        assert_eq!(limits.check(WheelSpeed, -0.5), Reading::Plausible);
        assert_eq!(limits.check(Acceleration, -25.0), Reading::OutOfRange);
        assert_eq!(limits.check(VehicleSpeed, f64::NAN), Reading::Missing);
    }
}
