//! roadid's vehicle simulator: logs with known truth, in roadid's log format.
//!
//! It stands in for the paper's CarSim experiments (Section 4). A [`Scenario`] fixes the
//! vehicle, the road segments, the driver and the controllers; [`simulate`] integrates it
//! and samples the sensors into a [`SimLog`]: the measured [`roadid_core::Log`] plus
//! per-wheel truth (slip, Fx, Fz, μmax, s_op, surface) and driveline signals.
//!
//! Modules: [`tyre`] (truth μ-s and the track), [`params`] (vehicle), [`control`]
//! (ABS and PID), [`model`] (equations and integration), [`run`] (sensors, recording),
//! [`sensors`] (faults and buses), [`mod@scenario`] (presets).

pub mod can;
pub mod control;
pub mod model;
pub mod output;
pub mod params;
pub mod run;
pub mod scenario;
pub mod sensors;
pub mod tyre;

pub use run::{simulate, Scenario, SensorNoise, SimLog, SimOptions};
pub use scenario::{all_scenarios, realistic_scenarios, scenario, scenarios};
pub use sensors::SensorModel;
