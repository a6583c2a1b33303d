//! How the estimator's options score on the simulator's scenarios: the measurement
//! behind the defaults in `roadid config default` (see `docs/method.md`, "Defaults").
//!
//! `cargo run --release -p roadid-report --example measure_defaults [SEEDS]`
//!
//! For each configuration and scenario, over SEEDS seeds (default 3) and all four
//! wheels, it prints, over the samples that carry an identification:
//! - `err`: the median |μmax − true μmax|;
//! - `ok`: the share with |μmax − true μmax| ≤ 0.05;
//! - `sw`: road switches per wheel;
//! - `id`: the share of all samples that carry an identification.
//!
//! The means over scenarios of `err` and `ok` leave out the scenarios without an
//! identification.

use roadid_core::{Config, Road, Wheel};
use roadid_report::analyse;
use roadid_sim::tyre::{Surface, Track, TyreModel};
use roadid_sim::{scenario, scenarios, simulate, Scenario, SimOptions};

struct Score {
    errors: Vec<f64>,
    samples: usize,
    switches: usize,
    wheels: usize,
}

impl Score {
    /// (median error, share within 0.05, switches per wheel, identified share).
    fn figures(&mut self) -> [f64; 4] {
        self.errors.sort_by(f64::total_cmp);
        let n = self.errors.len().max(1) as f64;
        let median = self
            .errors
            .get(self.errors.len() / 2)
            .copied()
            .unwrap_or(f64::NAN);
        let within = self.errors.iter().filter(|e| **e <= 0.05).count() as f64;
        [
            median,
            if self.errors.is_empty() {
                f64::NAN
            } else {
                within / n
            },
            self.switches as f64 / self.wheels.max(1) as f64,
            self.errors.len() as f64 / self.samples.max(1) as f64,
        ]
    }
}

fn line([err, ok, switches, id]: [f64; 4]) -> String {
    format!(
        "err {err:6.3}  ok {:4.0}%  sw {switches:5.1}  id {:4.0}%",
        100.0 * ok,
        100.0 * id
    )
}

fn variants() -> Vec<(String, Config)> {
    let base = Config::paper();
    let with = |name: &str, f: &dyn Fn(&mut Config)| {
        let mut c = base.clone();
        f(&mut c);
        (name.to_string(), c)
    };
    let mut v = vec![("paper".to_string(), base.clone())];
    for lambda in [0.9, 0.98, 0.99, 0.995] {
        v.push(with(&format!("lambda {lambda}"), &|c| {
            c.estimator.forgetting_factor = lambda
        }));
    }
    for window in [0.1, 0.5, 1.0] {
        v.push(with(&format!("window {window} s"), &|c| {
            c.estimator.window_s = window
        }));
    }
    for min_slip in [0.005, 0.02, 0.03] {
        v.push(with(&format!("min_slip {min_slip}"), &|c| {
            c.estimator.min_slip = min_slip
        }));
    }
    for gate in [0.1, 0.3, 0.5] {
        v.push(with(&format!("gate {gate}"), &|c| {
            c.estimator.min_confidence = gate
        }));
    }
    v.push(with("continuous", &|c| {
        c.estimator.continuous_mu_max = true
    }));
    // Combinations around the best single changes; the default is one of them.
    for (lambda, min_slip, gate, excitation) in [
        (0.95, 0.03, 0.3, 0.0),
        (0.95, 0.03, 0.3, 0.5),
        (0.95, 0.03, 0.3, 0.8),
        (0.95, 0.04, 0.3, 0.0),
        (0.95, 0.04, 0.3, 0.5),
        (0.9, 0.03, 0.3, 0.5),
    ] {
        let name = format!(
            "lambda {lambda}, min_slip {min_slip}, gate {gate}, continuous from {excitation} s_op"
        );
        v.push(with(&name, &|c| {
            c.estimator.forgetting_factor = lambda;
            c.estimator.min_slip = min_slip;
            c.estimator.min_confidence = gate;
            c.estimator.continuous_mu_max = true;
            c.estimator.continuous_min_excitation = excitation;
        }));
    }
    let mut partial = Config::default();
    partial.estimator.require_full_window = false;
    v.push((
        "default, but identifying from a part-filled window".to_string(),
        partial,
    ));
    v.push(("default".to_string(), Config::default()));
    v
}

/// ABS braking from 100 km/h on roads between the table's curves, and the paper's
/// traction run on a Magic Formula road of the paper's μmax (a shape no table curve has).
fn between_table_roads() -> Vec<Scenario> {
    let (Some(base), Some(traction)) = (scenario("snow-braking"), scenario("paper-traction"))
    else {
        return vec![];
    };
    let scaled = |name: &'static str, road: Road, k: f64| {
        let road = Road {
            c1: k * road.c1,
            c3: k * road.c3,
            ..road
        };
        (name, TyreModel::Burckhardt(road))
    };
    let wet = Road::new("wet asphalt", 0.857, 33.82, 0.35);
    let surfaces = [
        scaled("between: wet asphalt x1.15 (0.92)", wet.clone(), 1.15),
        scaled("between: wet asphalt x0.8 (0.64)", wet, 0.8),
        (
            "between: MF 0.95 at s 0.14",
            TyreModel::magic_formula(0.95, 0.14),
        ),
        (
            "between: MF 0.6 at s 0.10",
            TyreModel::magic_formula(0.6, 0.10),
        ),
    ];
    surfaces
        .into_iter()
        .map(|(name, tyre)| Scenario {
            name,
            track: Track::uniform(Surface::new(name, tyre)),
            initial_speed_m_s: 100.0 / 3.6,
            ..base.clone()
        })
        .chain(std::iter::once(Scenario {
            name: "between: traction, MF 1.074 at s 0.12",
            track: Track::uniform(Surface::new(
                "MF 1.074",
                TyreModel::magic_formula(1.074, 0.12),
            )),
            ..traction
        }))
        .collect()
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let all: Vec<Scenario> = scenarios()
        .into_iter()
        .chain(between_table_roads())
        .collect();
    let runs: Vec<_> = all
        .iter()
        .map(|sc| {
            let sims: Vec<_> = (1..=seeds)
                .map(|seed| {
                    simulate(
                        sc,
                        SimOptions {
                            seed,
                            ..SimOptions::default()
                        },
                    )
                })
                .collect();
            (sc.name, sims)
        })
        .collect();
    for (name, base) in variants() {
        println!("== {name}");
        let (mut total, mut counted) = ([0.0; 4], [0usize; 4]);
        for (scenario, sims) in &runs {
            let mut score = Score {
                errors: vec![],
                samples: 0,
                switches: 0,
                wheels: 0,
            };
            for sim in sims {
                let config = Config {
                    vehicle: sim.vehicle.clone(),
                    ..base.clone()
                };
                let Ok(analysis) = analyse(&sim.log, &sim.truth(), &config) else {
                    continue;
                };
                for wheel in Wheel::ALL {
                    let w = wheel as usize;
                    let series = &analysis.wheels[w];
                    let truth = &sim.truth[w].mu_max;
                    score.samples += series.mu_max.len();
                    score.wheels += 1;
                    score.switches += analysis.summary(wheel).road_switches;
                    score.errors.extend(
                        series
                            .mu_max
                            .iter()
                            .zip(truth)
                            .filter(|(m, _)| !m.is_nan())
                            .map(|(m, t)| (m - t).abs()),
                    );
                }
            }
            let figures = score.figures();
            // A scenario with no identification has no error: the error's mean is over
            // the scenarios that identify.
            for ((t, n), f) in total.iter_mut().zip(&mut counted).zip(figures) {
                if f.is_finite() {
                    *t += f;
                    *n += 1;
                }
            }
            println!("  {scenario:36} {}", line(figures));
        }
        let mean: [f64; 4] = std::array::from_fn(|k| total[k] / counted[k].max(1) as f64);
        println!("  {:36} {}", "mean over scenarios", line(mean));
    }
}
