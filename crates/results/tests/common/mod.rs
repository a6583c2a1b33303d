// Each test binary uses a part of this module.
#![allow(dead_code)]

//! A simulated scenario identified with the default configuration, for the result
//! writers' tests.

use roadid_core::{identify_log, Config, WheelEstimate};

/// One identified run: the simulator's log and truth, and every sample's estimates.
pub struct Run {
    pub sim: roadid_sim::SimLog,
    pub time: Vec<f64>,
    pub estimates: Vec<[WheelEstimate; 4]>,
    pub roads: Vec<String>,
}

/// `scenario` simulated with `seed` at `rate_hz`, then identified.
pub fn identified(scenario: &str, seed: u64, rate_hz: f64) -> Run {
    let config = Config::default();
    let preset = roadid_sim::scenario(scenario).expect("a scenario");
    let sim = roadid_sim::simulate(&preset, roadid_sim::SimOptions { seed, rate_hz });
    let mut estimates = Vec::new();
    identify_log(&sim.log, &config, |_, e| estimates.push(*e)).expect("a valid configuration");
    Run {
        time: sim.log.time_s.clone(),
        estimates,
        roads: config.roads.iter().map(|r| r.name.clone()).collect(),
        sim,
    }
}
