//! roadid's estimator core: the paper's identification of μmax and s_op by road type
//! recognition, as pure functions and small state machines.
//!
//! Data flow, per wheel and per sample (see `ARCHITECTURE.md`):
//! [`slip`] (Eqs. 1–2) → [`rls`] force (Eqs. 4–9) → [`load`] normal load (Eqs. 10–11,
//! corrected) → μ = Fx/Fz (Eq. 12) → [`window`] errors (Eq. 14) → recognised road
//! (Eq. 15) → μmax and s_op from [`road`]'s closed form.
//!
//! Conventions, stated once for the whole workspace:
//! - SI units; the unit is in the name (`wheel_speed_rad_s`, `torque_nm`).
//! - Wheel torque: traction positive, braking negative. Longitudinal acceleration:
//!   positive forwards. Slip ≥ 0 in both modes, as in Eqs. (1)–(2).
//! - Nothing here panics on any sample; the configuration is validated once, when an
//!   [`Estimator`] is built.
//! - No I/O, no clocks, no web: the same code runs natively and in wasm.

pub mod batch;
pub mod bounds;
pub mod checks;
pub mod config;
pub mod curves;
pub mod error;
pub mod estimator;
pub mod flags;
pub mod fusion;
pub mod input;
#[cfg(not(target_arch = "wasm32"))]
pub mod lanes;
pub mod limits;
pub mod load;
pub mod log;
pub(crate) mod numeric;
pub mod rls;
pub mod road;
pub mod sliding;
pub mod slip;
pub mod torque_timing;
pub mod vehicle;
pub mod wheel;
pub mod window;

pub use batch::{identify_log, identify_wheel, identify_wheels};
pub use config::{Config, EstimatorParams, VehicleParams};
pub use error::ConfigError;
pub use estimator::{Identification, WheelEstimate, WheelEstimator, WheelSample, WheelTotals};
pub use flags::{FlagCounts, SampleFlags};
pub use limits::SignalLimits;
pub use road::{paper_road_table, Road, RoadPeak};
pub use vehicle::{Estimator, Log, VehicleSample};
pub use wheel::Wheel;

#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
