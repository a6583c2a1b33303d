//! How a log's channels become the estimator's signals: the `input` section of the
//! configuration. Pure data and its validation; `roadid-io` does the reading.
//!
//! Contract:
//! - [`SIGNALS`] are roadid's signal names, the keys of `channels` and `units`:
//!   the required `time vx ax omega_* torque_*`, and the inputs torque and speed can be
//!   derived from: `engine_torque gear brake_pressure_* master_pressure`.
//! - `channels` maps a signal to the log's channel name; a signal not listed is guessed
//!   from the log's names. `units` overrides the unit the log gives a signal's channel.
//! - The driveline and brake gains are what Section 2's derived wheel torque needs:
//!   traction `T = T_engine·i_g(gear)·i_0·η / 2` on each driven wheel, braking
//!   `T = −gain_axle·p`.
//! - `limits` are the plausible ranges of the samples ([`InputLimits`]).
//! - [`InputConfig::validate`] refuses unknown signal names and ratios, gains,
//!   efficiencies and limits outside their physical range, naming the key.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::bounds::{Rule, GRAVITY_M_S2, MAX_SENTINELS};
use crate::error::ConfigError;

/// roadid's signal names, in the order the log reader reports them.
pub const SIGNALS: [&str; 19] = [
    "time",
    "vx",
    "ax",
    "omega_fl",
    "omega_fr",
    "omega_rl",
    "omega_rr",
    "torque_fl",
    "torque_fr",
    "torque_rl",
    "torque_rr",
    "engine_torque",
    "gear",
    "brake_pressure_fl",
    "brake_pressure_fr",
    "brake_pressure_rl",
    "brake_pressure_rr",
    "master_pressure",
    "throttle",
];

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DrivenAxle {
    Front,
    Rear,
}

/// Gear ratios and efficiency from engine to driven wheels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Driveline {
    pub driven_axle: DrivenAxle,
    /// i_g for gear 1, 2, …: the log's `gear` channel counts from 1.
    pub gear_ratios: Vec<f64>,
    /// i_0.
    pub final_drive_ratio: f64,
    /// η_g·η_0·η_d: gearbox, final drive and drive shafts together.
    pub efficiency: f64,
}

impl Default for Driveline {
    /// The paper's B-class car: front-driven, 4-speed automatic (as the simulator's).
    fn default() -> Self {
        Self {
            driven_axle: DrivenAxle::Front,
            gear_ratios: vec![2.875, 1.568, 1.000, 0.697],
            final_drive_ratio: 4.1,
            efficiency: 0.95 * 0.97 * 0.98,
        }
    }
}

/// Brake torque per unit wheel-cylinder (or master-cylinder) pressure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BrakeGains {
    pub front_nm_per_bar: f64,
    pub rear_nm_per_bar: f64,
}

impl Default for BrakeGains {
    fn default() -> Self {
        Self {
            front_nm_per_bar: 20.0,
            rear_nm_per_bar: 10.0,
        }
    }
}

/// The plausible ranges of a log's samples ([`crate::limits::SignalLimits`] derives
/// them): what lies outside is treated as missing, counted and flagged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InputLimits {
    /// Vehicle speed and every wheel's rim speed ω·R above this are implausible.
    pub top_speed_m_s: f64,
    /// ... and below minus this (a wrong sign, or reversing faster than creeping).
    pub reverse_speed_m_s: f64,
    /// |a_x| above this is implausible.
    pub max_accel_m_s2: f64,
    /// |wheel torque| above this times what one wheel carrying the whole car transmits on
    /// the table's grippiest road (μmax·M·g·R) is implausible.
    pub torque_margin: f64,
    /// |μ| above this times the table's largest μmax is not physical.
    pub mu_margin: f64,
    /// Values that loggers write for "invalid": read as missing. Compared at `f32`
    /// precision.
    pub sentinels: Vec<f64>,
}

impl Default for InputLimits {
    fn default() -> Self {
        Self {
            top_speed_m_s: 100.0,
            reverse_speed_m_s: 1.0,
            max_accel_m_s2: 2.0 * GRAVITY_M_S2,
            torque_margin: 2.0,
            mu_margin: 1.5,
            sentinels: vec![f64::from(f32::MAX), -f64::from(f32::MAX)],
        }
    }
}

impl InputLimits {
    pub fn validate(&self) -> Result<(), ConfigError> {
        let field = |name, value| ConfigError::check("input", name, value);
        field("limits.top_speed_m_s", self.top_speed_m_s)?;
        field("limits.reverse_speed_m_s", self.reverse_speed_m_s)?;
        field("limits.max_accel_m_s2", self.max_accel_m_s2)?;
        field("limits.torque_margin", self.torque_margin)?;
        field("limits.mu_margin", self.mu_margin)?;
        if self.sentinels.len() > MAX_SENTINELS {
            return Err(ConfigError::TooManySentinels {
                count: self.sentinels.len(),
                limit: MAX_SENTINELS,
            });
        }
        match self.sentinels.iter().find(|s| !s.is_finite()) {
            Some(&value) => Err(ConfigError::Parameter {
                section: "input",
                field: "limits.sentinels",
                value,
                rule: Rule::Finite,
            }),
            None => Ok(()),
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InputConfig {
    /// Signal → the log's channel name. Signals not listed are guessed.
    pub channels: BTreeMap<String, String>,
    /// Signal → unit, overriding the unit in the log.
    pub units: BTreeMap<String, String>,
    pub driveline: Driveline,
    pub brakes: BrakeGains,
    pub limits: InputLimits,
}

impl InputConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        for key in self.channels.keys().chain(self.units.keys()) {
            if !SIGNALS.contains(&key.as_str()) {
                return Err(ConfigError::UnknownSignal {
                    name: key.clone(),
                    known: SIGNALS.join(" "),
                });
            }
        }
        let d = &self.driveline;
        let field = |name, value| ConfigError::check("input", name, value);
        for &ratio in &d.gear_ratios {
            field("driveline.gear_ratios", ratio)?;
        }
        field("driveline.final_drive_ratio", d.final_drive_ratio)?;
        field("driveline.efficiency", d.efficiency)?;
        field("brakes.front_nm_per_bar", self.brakes.front_nm_per_bar)?;
        field("brakes.rear_nm_per_bar", self.brakes.rear_nm_per_bar)?;
        self.limits.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn the_default_is_valid_and_nonsense_is_named() {
        assert_eq!(InputConfig::default().validate(), Ok(()));
        let mut c = InputConfig::default();
        c.channels.insert("omega_fx".into(), "WhlSpdFL".into());
        let err = c.validate().unwrap_err().to_string();
        assert!(err.contains("omega_fx"), "{err}");
        let mut c = InputConfig::default();
        c.driveline.efficiency = 1.2;
        let err = c.validate().unwrap_err().to_string();
        assert!(err.contains("driveline.efficiency"), "{err}");
        let mut c = InputConfig::default();
        c.driveline.gear_ratios[2] = -1.0;
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("gear_ratios"));
    }
}
