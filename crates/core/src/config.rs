//! The configuration: vehicle, estimator and road table, with their validation.
//!
//! Contract:
//! - Field names are the `roadid config` JSON keys; they are a public contract
//!   (other tools read them). Unknown keys are an error when deserialising.
//! - [`Config::validate`] is the one gate: everything the estimator is built from
//!   has passed it, so the maths downstream assumes finite, positive parameters.
//! - SI units throughout; the unit is in each field's name.
//! - [`Config::default`] is roadid's best measured configuration;
//!   [`Config::paper`] is exactly the paper's method (no gate, no continuous μmax).

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::bounds::{Rule, MAX_ROADS};
use crate::error::ConfigError;
use crate::input::InputConfig;
use crate::road::{paper_road_table, Road};

/// Vehicle parameters used by the estimator (Eqs. 3, 10–11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    pub mass_kg: f64,
    pub wheelbase_m: f64,
    /// l_f: centre of gravity to front axle.
    pub cg_to_front_axle_m: f64,
    /// l_r: centre of gravity to rear axle.
    pub cg_to_rear_axle_m: f64,
    pub cg_height_m: f64,
    /// Dynamic rolling radius R.
    pub wheel_radius_m: f64,
    /// J_ω of one wheel, including what rotates with it.
    pub wheel_inertia_kg_m2: f64,
    /// f_r: rolling-resistance torque is T_f = f_r · F_z · R.
    pub rolling_resistance_coeff: f64,
    /// C_d·A: the aerodynamic drag is ½·ρ·C_d·A·v², with ρ = 1.2 kg/m³. Only the
    /// force-balance check reads it.
    #[serde(default = "default_drag_area")]
    pub drag_area_m2: f64,
}

/// A B-class hatchback's C_d·A: 0.32 × 2.05 m².
fn default_drag_area() -> f64 {
    0.656
}

impl Default for VehicleParams {
    /// A B-class hatchback, like the paper's CarSim vehicle.
    fn default() -> Self {
        Self {
            mass_kg: 1230.0,
            wheelbase_m: 2.6,
            cg_to_front_axle_m: 1.04,
            cg_to_rear_axle_m: 1.56,
            cg_height_m: 0.54,
            wheel_radius_m: 0.298,
            wheel_inertia_kg_m2: 0.9,
            rolling_resistance_coeff: 0.012,
            drag_area_m2: default_drag_area(),
        }
    }
}

/// Estimator parameters. The first three are the paper's; the rest are roadid's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimatorParams {
    /// λ in (0, 1] of the RLS force estimate, per sample; used where
    /// `forgetting_time_s` is 0 (configurations from before it read as they did).
    pub forgetting_factor: f64,
    /// τ: the RLS forgets with `λ = exp(−Δt/τ)` for each interval Δt, so a
    /// configuration means the same at 100 Hz and at 1 kHz. 0 uses `forgetting_factor`.
    #[serde(default)]
    pub forgetting_time_s: f64,
    /// T: the recognition window [t − T, t], in seconds.
    pub window_s: f64,
    /// Below this slip the last identification is held (paper: 0.01).
    pub min_slip: f64,
    /// Below this vehicle speed there is no slip ratio and no identification.
    pub min_speed_m_s: f64,
    /// RLS initial force estimate F̂x(0).
    pub initial_force_n: f64,
    /// RLS initial gain Γ(0).
    pub initial_gain: f64,
    /// Upper bound on Γ, so that it cannot wind up.
    pub max_gain: f64,
    /// Ambiguity gate: keep the last identification while the window's
    /// confidence is below this (0 turns the gate off, as in the paper).
    pub min_confidence: f64,
    /// Report `mu_max` as k·μmax of the recognised road, with k fitted over the
    /// window, instead of the table's μmax.
    pub continuous_mu_max: bool,
    /// The continuous μmax is used only when the window's largest slip reaches this
    /// share of the recognised road's s_op; below, the fit extrapolates the curve's
    /// shape to its peak and the table's μmax is reported.
    pub continuous_min_excitation: f64,
    /// Identify only from a full window: samples without a break for at least T.
    /// Keeps the first few samples after start-up (RLS not yet converged) from deciding.
    pub require_full_window: bool,
    /// Flag `force_balance` where the four tyre forces differ from M·a_x + drag by more
    /// than this share of it (plus 2 % of the weight); 0 turns the check off.
    pub force_balance_tolerance: f64,
    /// Identify only where the window's μmax band ([`crate::window::MuMaxBand`]) is at
    /// most this wide; wider is `low_excitation`. 0 turns the rule off.
    pub max_band_width: f64,
    /// Act on the plausibility flags (`crate::flags`): keep what they find out of the
    /// window and the identification, drop a held identification the force balance or
    /// a larger |μ| contradicts, scale the torques by the balance's gain. Off, the flags
    /// are only reported (the paper's method).
    pub plausibility_rules: bool,
    /// Take each interval's torque between its two samples' as the log's own timing
    /// says ([`crate::torque_timing`]), not at the interval's start as Eq. (4) does.
    /// Configurations from before it read as they did.
    #[serde(default)]
    pub adapt_torque_timing: bool,
}

/// The default minimum speed: below 3 m/s a wheel-speed sensor's noise (0.05 rad/s on a
/// 0.3 m wheel) is 0.5 % of slip on its own, and its quantisation as much again, so the
/// slips of a parking-lot creep are mostly noise (`docs/method.md`).
pub const DEFAULT_MIN_SPEED_M_S: f64 = 3.0;

/// The default τ: λ = 0.9 at 1 kHz, as a time: −1 ms / ln 0.9. On clean logs λ 0.9 and
/// 0.95 score alike; on ABS stops through a bus, on tyres unlike the table's, the
/// shorter memory lags the force less and flattens its peaks less (`docs/method.md`,
/// "The RLS's memory").
pub const DEFAULT_FORGETTING_TIME_S: f64 = 0.009491;

impl Default for EstimatorParams {
    /// roadid's best measured configuration (`docs/method.md`, "Defaults"): the paper's
    /// method plus a higher slip threshold, the ambiguity gate and the continuous μmax.
    fn default() -> Self {
        Self {
            min_slip: 0.03,
            min_confidence: 0.3,
            continuous_mu_max: true,
            require_full_window: true,
            force_balance_tolerance: 0.1,
            max_band_width: 0.2,
            plausibility_rules: true,
            adapt_torque_timing: true,
            min_speed_m_s: DEFAULT_MIN_SPEED_M_S,
            forgetting_time_s: DEFAULT_FORGETTING_TIME_S,
            ..Self::paper()
        }
    }
}

impl EstimatorParams {
    /// The paper's method and nothing more: its slip threshold 0.01, no gate, the
    /// table's μmax. λ and T, which the paper does not give, are roadid's measured ones.
    pub fn paper() -> Self {
        Self {
            forgetting_factor: 0.95,
            forgetting_time_s: 0.0,
            window_s: 0.2,
            min_slip: 0.01,
            min_speed_m_s: 1.0,
            initial_force_n: 0.0,
            initial_gain: 1.0e3,
            max_gain: 1.0e6,
            min_confidence: 0.0,
            continuous_mu_max: false,
            continuous_min_excitation: 0.5,
            require_full_window: false,
            force_balance_tolerance: 0.0,
            max_band_width: 0.0,
            plausibility_rules: false,
            adapt_torque_timing: false,
        }
    }
}

/// Everything the estimator needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    pub vehicle: VehicleParams,
    #[serde(default)]
    pub estimator: EstimatorParams,
    #[serde(default = "paper_road_table")]
    pub roads: Vec<Road>,
    /// How the log's channels map to the estimator's signals (used by the log reader).
    #[serde(default)]
    pub input: InputConfig,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            vehicle: VehicleParams::default(),
            estimator: EstimatorParams::default(),
            roads: paper_road_table(),
            input: InputConfig::default(),
        }
    }
}

impl Config {
    /// Exactly the paper's method, on the default vehicle.
    pub fn paper() -> Self {
        Self {
            estimator: EstimatorParams::paper(),
            ..Self::default()
        }
    }

    pub fn validate(&self) -> Result<(), ConfigError> {
        self.vehicle.validate()?;
        self.estimator.validate()?;
        self.input.validate()?;
        validate_roads(&self.roads)
    }
}

impl VehicleParams {
    pub fn validate(&self) -> Result<(), ConfigError> {
        let v = |field, value| ConfigError::check("vehicle", field, value);
        v("mass_kg", self.mass_kg)?;
        v("wheelbase_m", self.wheelbase_m)?;
        v("cg_to_front_axle_m", self.cg_to_front_axle_m)?;
        v("cg_to_rear_axle_m", self.cg_to_rear_axle_m)?;
        v("cg_height_m", self.cg_height_m)?;
        v("wheel_radius_m", self.wheel_radius_m)?;
        v("wheel_inertia_kg_m2", self.wheel_inertia_kg_m2)?;
        v("rolling_resistance_coeff", self.rolling_resistance_coeff)?;
        v("drag_area_m2", self.drag_area_m2)?;
        let sum = self.cg_to_front_axle_m + self.cg_to_rear_axle_m;
        if (sum - self.wheelbase_m).abs() > 1e-3 {
            return Err(ConfigError::Wheelbase {
                sum,
                wheelbase: self.wheelbase_m,
            });
        }
        Ok(())
    }
}

impl EstimatorParams {
    pub fn validate(&self) -> Result<(), ConfigError> {
        let e = |field, value| ConfigError::check("estimator", field, value);
        e("forgetting_factor", self.forgetting_factor)?;
        e("forgetting_time_s", self.forgetting_time_s)?;
        e("window_s", self.window_s)?;
        e("min_slip", self.min_slip)?;
        e("min_speed_m_s", self.min_speed_m_s)?;
        e("initial_force_n", self.initial_force_n)?;
        e("initial_gain", self.initial_gain)?;
        e("max_gain", self.max_gain)?;
        if self.max_gain < self.initial_gain {
            return Err(ConfigError::Parameter {
                section: "estimator",
                field: "max_gain",
                value: self.max_gain,
                rule: Rule::AtLeast {
                    field: "initial_gain",
                    value: self.initial_gain,
                },
            });
        }
        e("min_confidence", self.min_confidence)?;
        e("continuous_min_excitation", self.continuous_min_excitation)?;
        e("force_balance_tolerance", self.force_balance_tolerance)?;
        e("max_band_width", self.max_band_width)
    }
}

/// The table's roads, each valid, with distinct names (found by hash: linear in the
/// table), and at most [`MAX_ROADS`] of them (checked first).
fn validate_roads(roads: &[Road]) -> Result<(), ConfigError> {
    if roads.is_empty() {
        return Err(ConfigError::NoRoads);
    }
    if roads.len() > MAX_ROADS {
        return Err(ConfigError::TooManyRoads {
            count: roads.len(),
            limit: MAX_ROADS,
        });
    }
    let mut first_of: HashMap<&str, usize> = HashMap::with_capacity(roads.len());
    for (index, road) in roads.iter().enumerate() {
        road.validate(index)?;
        if let Some(&first) = first_of.get(road.name.as_str()) {
            return Err(ConfigError::DuplicateRoad {
                name: road.name.clone(),
                first,
                second: index,
            });
        }
        first_of.insert(&road.name, index);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn defaults_and_paper_are_valid() {
        Config::default().validate().unwrap();
        Config::paper().validate().unwrap();
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn each_nonsense_parameter_is_named() {
        type Mutation = Box<dyn Fn(&mut Config)>;
        let cases: Vec<(Mutation, &str)> = vec![
            (
                Box::new(|c| c.estimator.forgetting_factor = 0.0),
                "forgetting_factor",
            ),
            (
                Box::new(|c| c.estimator.forgetting_factor = 1.01),
                "forgetting_factor",
            ),
            (Box::new(|c| c.estimator.window_s = 0.0), "window_s"),
            (Box::new(|c| c.estimator.min_slip = -0.1), "min_slip"),
            (Box::new(|c| c.estimator.max_gain = 1.0), "max_gain"),
            (Box::new(|c| c.vehicle.mass_kg = f64::NAN), "mass_kg"),
            (
                Box::new(|c| c.vehicle.wheel_radius_m = -0.3),
                "wheel_radius_m",
            ),
            (Box::new(|c| c.vehicle.cg_height_m = 0.0), "cg_height_m"),
        ];
        for (mutate, field) in cases {
            let mut config = Config::default();
            mutate(&mut config);
            match config.validate() {
                Err(ConfigError::Parameter { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: expected a parameter error, got {other:?}"),
            }
        }
    }

    /// Issue 24: numbers that would put inf and NaN in the results are refused, with the
    /// field, the value and the physical range in the message.
    #[wasm_bindgen_test(unsupported = test)]
    fn absurd_numbers_are_refused_with_their_range() {
        let mut config = Config::default();
        config.vehicle.mass_kg = 1e308;
        assert_eq!(
            config.validate().unwrap_err().to_string(),
            "vehicle.mass_kg = 1e308: must be in [50, 100000] kg"
        );
        let mut config = Config::default();
        config.vehicle.cg_height_m = 1e9;
        assert_eq!(
            config.validate().unwrap_err().to_string(),
            "vehicle.cg_height_m = 1e9: must be in [0.05, 5] m"
        );
        let mut config = Config::default();
        config.roads[2].c1 = 1e308;
        assert_eq!(
            config.validate().unwrap_err().to_string(),
            "roads[2] (wet cobblestone): c1 = 1e308: must be in (0, 5]"
        );
        let mut config = Config::default();
        config.input.limits.sentinels.push(f64::NAN);
        assert!(config
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("input.limits.sentinels = NaN"));
    }

    /// Every number the configuration holds has its bounds listed: each is set, in turn,
    /// just outside them and must be refused by name.
    #[wasm_bindgen_test(unsupported = test)]
    fn every_bounded_number_is_checked() {
        use crate::bounds::PARAMETERS;
        for b in PARAMETERS {
            let mut config = Config::default();
            let outside = b.bounds.high * 2.0 + 1.0;
            let set = |c: &mut Config| -> Option<()> {
                let v = outside;
                match (b.section, b.field) {
                    ("road", "c1") => c.roads[0].c1 = v,
                    ("road", "c2") => c.roads[0].c2 = v,
                    ("road", "c3") => c.roads[0].c3 = v,
                    ("input", "driveline.gear_ratios") => c.input.driveline.gear_ratios[0] = v,
                    _ => {
                        let mut json = serde_json::to_value(&*c).ok()?;
                        let mut at = json.get_mut(b.section)?;
                        for key in b.field.split('.') {
                            at = at.get_mut(key)?;
                        }
                        *at = serde_json::json!(v);
                        *c = serde_json::from_value(json).ok()?;
                    }
                }
                Some(())
            };
            assert!(
                set(&mut config).is_some(),
                "{}.{} not in the config",
                b.section,
                b.field
            );
            let err = config.validate().unwrap_err().to_string();
            let last = b.field.rsplit('.').next().unwrap_or(b.field);
            assert!(err.contains(last), "{}.{}: {err}", b.section, b.field);
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_table_of_too_many_roads_is_refused_before_it_is_checked() {
        let mut config = Config {
            roads: (0..100_000)
                .map(|i| Road::new(format!("road {i}"), 1.0, 20.0, 0.5))
                .collect(),
            ..Config::default()
        };
        assert_eq!(
            config.validate(),
            Err(ConfigError::TooManyRoads {
                count: 100_000,
                limit: MAX_ROADS
            })
        );
        // At the limit, with the last name repeating the first: found by hash.
        config.roads.truncate(MAX_ROADS);
        config.roads[MAX_ROADS - 1].name = "road 0".into();
        assert!(matches!(
            config.validate(),
            Err(ConfigError::DuplicateRoad { first: 0, second, .. }) if second == MAX_ROADS - 1
        ));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn wheelbase_must_match_cg_distances() {
        let mut config = Config::default();
        config.vehicle.wheelbase_m = 2.7;
        assert!(matches!(
            config.validate(),
            Err(ConfigError::Wheelbase { .. })
        ));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn road_table_errors() {
        let mut config = Config::default();
        config.roads.clear();
        assert_eq!(config.validate(), Err(ConfigError::NoRoads));
        let mut config = Config::default();
        config.roads[4].name = "ice".into();
        assert!(matches!(
            config.validate(),
            Err(ConfigError::DuplicateRoad {
                first: 0,
                second: 4,
                ..
            })
        ));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn json_round_trip_and_unknown_keys() {
        let config = Config::default();
        let json = serde_json::to_string(&config).unwrap();
        assert_eq!(serde_json::from_str::<Config>(&json).unwrap(), config);
        let bad = json.replace("\"window_s\"", "\"window_seconds\"");
        let err = serde_json::from_str::<Config>(&bad)
            .unwrap_err()
            .to_string();
        assert!(err.contains("window_seconds"), "{err}");
    }
}
