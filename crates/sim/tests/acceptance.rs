//! The paper's results (Section 4), as the bar: the core run on the simulator's logs.
//!
//! Each test states the figure it reproduces and its tolerance. Seeds 1–3 (sensor noise)
//! are all checked, so no result rests on one lucky noise draw.

use roadid_core::{identify_log, Config, SampleFlags, Wheel, WheelEstimate};
use roadid_sim::{scenario, simulate, SimLog, SimOptions};

const SEEDS: [u64; 3] = [1, 2, 3];

fn run(name: &str, seed: u64, config: &Config) -> (SimLog, Vec<[WheelEstimate; 4]>) {
    run_at(name, seed, SimOptions::default().rate_hz, config)
}

/// [`run`] with the log at `rate_hz`.
fn run_at(
    name: &str,
    seed: u64,
    rate_hz: f64,
    config: &Config,
) -> (SimLog, Vec<[WheelEstimate; 4]>) {
    let sim = simulate(
        &scenario(name).expect("a preset"),
        SimOptions { seed, rate_hz },
    );
    let config = Config {
        vehicle: sim.vehicle.clone(),
        ..config.clone()
    };
    let mut out = Vec::new();
    identify_log(&sim.log, &config, |_, e| out.push(*e)).expect("a valid configuration");
    (sim, out)
}

fn road_name(config: &Config, e: &WheelEstimate) -> Option<String> {
    e.identification
        .map(|id| config.roads[id.road].name.clone())
}

fn time_of(sim: &SimLog, i: usize) -> f64 {
    sim.log.time_s[i]
}

/// Section 4.1, Figs. 5–10: emergency braking at 0.2 s from 120 km/h on the 1.074 road.
/// The paper recognises dry cement and reports 1.08 (Table 2's truncated value, an error
/// of 0.0056); Table 1's closed form gives dry cement 1.0893, an error of 0.015.
#[test]
fn paper_braking_recognises_dry_cement_after_half_a_second() {
    let config = Config::paper();
    let cement = config.roads[4].peak().mu_max;
    assert!((cement - 1.0893).abs() < 1e-4);
    assert!((cement - 1.074).abs() <= 0.03);
    for seed in SEEDS {
        let (sim, out) = run("paper-braking", seed, &config);
        let fl = Wheel::FrontLeft as usize;
        let after: Vec<&[WheelEstimate; 4]> = out
            .iter()
            .enumerate()
            .filter(|(i, _)| time_of(&sim, *i) >= 0.2 + 0.5)
            .map(|(_, e)| e)
            .collect();
        assert!(after.len() > 2000, "seed {seed}: {} samples", after.len());
        for e in after {
            assert_eq!(road_name(&config, &e[fl]).as_deref(), Some("dry cement"));
            let mu_max = e[fl].identification.map(|id| id.mu_max);
            assert_eq!(mu_max, Some(cement));
        }
    }
}

/// The same run with roadid's default: the continuous μmax finds the preset 1.074 itself.
#[test]
fn paper_braking_continuous_mu_max_is_within_0_01_of_the_preset() {
    let config = Config::default();
    for seed in SEEDS {
        let (sim, out) = run("paper-braking", seed, &config);
        let mut errors: Vec<f64> = out
            .iter()
            .enumerate()
            .filter(|(i, _)| time_of(&sim, *i) >= 0.7)
            .filter_map(|(_, e)| e[0].identification.map(|id| (id.mu_max - 1.074).abs()))
            .collect();
        errors.sort_by(f64::total_cmp);
        let median = errors[errors.len() / 2];
        assert!(median <= 0.01, "seed {seed}: median error {median}");
    }
}

/// Section 4.1, Figs. 11–16: traction with a dip to 15 % throttle in a high gear. The
/// paper finds 1.08 where slip allows, and no identification in the dip. Its slip stays
/// below 0.04 (a quarter of the road's s_op), where only the table's slopes tell the
/// roads apart: the paper's result holds with the band rule off, which trusts them.
#[test]
fn paper_traction_identifies_where_slip_allows_and_not_in_the_dip() {
    let mut config = Config::default();
    config.estimator.max_band_width = 0.0;
    let threshold = config.estimator.min_slip;
    for seed in SEEDS {
        let (sim, out) = run("paper-traction", seed, &config);
        let fl = Wheel::FrontLeft as usize;
        let updated: Vec<&WheelEstimate> =
            out.iter().map(|e| &e[fl]).filter(|e| e.updated).collect();
        // Identified where slip exceeds the threshold: at least a second of it, all 1.08–1.09.
        assert!(
            updated.len() >= 1000,
            "seed {seed}: {} updates",
            updated.len()
        );
        for e in &updated {
            assert!(e.slip.is_some_and(|s| s >= threshold));
            let table = e.identification.map_or(0.0, |id| id.mu_max_table);
            assert!((1.08..=1.09).contains(&table), "seed {seed}: {table}");
        }
        // The dip (throttle 15 % from 7.5 s to 11 s): slip stays below the threshold, so
        // the identification is not effective there; it holds what it had.
        let dip: Vec<&WheelEstimate> = out
            .iter()
            .enumerate()
            .filter(|(i, _)| (8.0..11.0).contains(&time_of(&sim, *i)))
            .map(|(_, e)| &e[fl])
            .collect();
        assert!(dip.len() > 2500);
        assert!(dip
            .iter()
            .all(|e| !e.updated && e.slip.is_some_and(|s| s < threshold)));
        // The undriven rear wheels barely slip at all: never identified.
        let rear = Wheel::RearLeft as usize;
        assert!(out.iter().all(|e| e[rear].identification.is_none()));
    }
}

/// Issue 21: the same run with the default. A tyre of another slope would give the same
/// samples on another road, so the default does not identify; it reports the lower
/// bound, the window's largest |μ|, which never exceeds the road's 1.074 and reaches 0.6.
#[test]
fn paper_traction_by_default_reports_only_the_lower_bound() {
    let config = Config::default();
    for seed in SEEDS {
        let (_, out) = run("paper-traction", seed, &config);
        let fl = Wheel::FrontLeft as usize;
        assert!(
            out.iter().all(|e| e[fl].identification.is_none()),
            "seed {seed}"
        );
        let excited = out
            .iter()
            .filter(|e| e[fl].slip.is_some_and(|s| s >= config.estimator.min_slip))
            .count();
        let flagged = out
            .iter()
            .filter(|e| e[fl].flags.contains(SampleFlags::LOW_EXCITATION))
            .count();
        assert!(
            flagged >= 1000 && flagged <= excited,
            "seed {seed}: {flagged} of {excited}"
        );
        let seen = out.iter().filter_map(|e| e[fl].mu_seen).fold(0.0, f64::max);
        assert!((0.6..=1.074).contains(&seen), "seed {seed}: {seen}");
    }
}

/// Section 4.2, Figs. 17–21: braking from 140 km/h over dry asphalt, wet asphalt from
/// 30 m and snow from 60 m, the PID slip controller aiming at the identified s_op.
/// Measured latency from a wheel reaching a change to its recognition: 0.15–0.20 s (T is
/// 0.2 s) on every wheel and seed. Bound asserted: 0.25 s.
#[test]
fn paper_joint_braking_tracks_each_change_and_slip_follows_s_op() {
    let config = Config::default();
    for seed in SEEDS {
        let (sim, out) = run("paper-joint-braking", seed, &config);
        for wheel in Wheel::ALL {
            let w = wheel as usize;
            let truth = sim.road_names(w);
            let changes: Vec<usize> = (1..truth.len())
                .filter(|&i| truth[i] != truth[i - 1])
                .collect();
            assert_eq!(changes.len(), 2, "{wheel:?}: dry → wet → snow");
            for (n, &change) in changes.iter().enumerate() {
                let end = changes.get(n + 1).copied().unwrap_or(truth.len());
                let name = truth[change].as_str();
                let is_truth = |k: usize| road_name(&config, &out[k][w]).as_deref() == Some(name);
                let hit = (change..end).find(|&k| is_truth(k));
                let hit =
                    hit.unwrap_or_else(|| panic!("seed {seed} {wheel:?}: {name} never recognised"));
                let latency = time_of(&sim, hit) - time_of(&sim, change);
                assert!(
                    latency <= 0.25,
                    "seed {seed} {wheel:?} {name}: latency {latency} s"
                );
                // Once recognised, it stays until the next change.
                assert!(
                    (hit..end).all(is_truth),
                    "seed {seed} {wheel:?} {name}: switched away"
                );
                // 0.2 s after recognition the controlled slip sits at the road's s_op.
                let errors: Vec<f64> = (hit + 200..end)
                    .filter_map(|k| {
                        out[k][w]
                            .slip
                            .map(|s| (s - sim.truth[w].optimal_slip[k]).abs())
                    })
                    .collect();
                let mean = errors.iter().sum::<f64>() / errors.len() as f64;
                let max = errors.iter().copied().fold(0.0, f64::max);
                assert!(
                    mean <= 0.005 && max <= 0.03,
                    "seed {seed} {wheel:?} {name}: slip error mean {mean}, max {max}"
                );
            }
        }
    }
}

/// Issue 21: a locked-wheel stop without ABS on a Magic Formula road of peak 0.5. Where a
/// wheel is locked, its `mu_sliding` is the locked wheels' sliding friction, checked
/// against the simulator's own tyre forces at the same samples: `Σ|F_x| / ΣF_z` over the
/// wheels locked then (the wheels' flags from the estimates). Measured over about 4 200
/// samples a seed: a median error of 0.0003 and a 95th percentile under 0.001; asserted
/// 0.005 and 0.01 (the accelerometer's noise, the 0.1 s low-pass's lag). It stays below
/// the road's μmax, as a sliding tyre's friction does, and no identification is made
/// from a locked wheel's μ.
#[test]
fn a_locked_wheel_reports_its_sliding_friction_not_mu_max() {
    let config = Config::default();
    for seed in SEEDS {
        let (sim, out) = run("locked-wheel-stop", seed, &config);
        let mut errors = Vec::new();
        for (i, estimates) in out.iter().enumerate() {
            let locked: Vec<usize> = (0..4)
                .filter(|&w| estimates[w].flags.contains(SampleFlags::WHEEL_LOCKED))
                .collect();
            let Some(measured) = locked.iter().find_map(|&w| estimates[w].mu_sliding) else {
                continue;
            };
            let truth = &sim.truth;
            let fx: f64 = locked.iter().map(|&w| truth[w].fx_n[i].abs()).sum();
            let fz: f64 = locked.iter().map(|&w| truth[w].fz_n[i]).sum();
            errors.push((measured - fx / fz).abs());
            assert!(measured < 0.5, "seed {seed}, sample {i}: {measured}");
            assert!(
                locked
                    .iter()
                    .all(|&w| estimates[w].mu_sliding == Some(measured)),
                "one value for the locked wheels"
            );
        }
        assert!(errors.len() > 500, "seed {seed}: {} samples", errors.len());
        errors.sort_by(f64::total_cmp);
        let (median, p95) = (errors[errors.len() / 2], errors[errors.len() * 95 / 100]);
        assert!(median < 0.005 && p95 < 0.01, "seed {seed}: {median}, {p95}");
        // No wheel without the flag carries it.
        assert!(out
            .iter()
            .flatten()
            .all(|e| e.mu_sliding.is_none() || e.flags.contains(SampleFlags::WHEEL_LOCKED)));
    }
}

/// Issue 21, rate independence: under ABS at 100 Hz the brake torque moves by hundreds of
/// N·m between samples, and the simulator's controller sets it at each sample, so a
/// logged sample is the torque of the interval before it. Eq. (4) takes the interval's
/// start (the paper's method); the torque's timing found from the log takes its end. The
/// RLS force's RMS error against the simulator's tyre force (the interval's mean of it),
/// all wheels while above 5 m/s, seeds 1–3: at 100 Hz the timing must cut it by more
/// than 1.6× (measured: 392 → 103 N with the default τ of 9.5 ms, 320 → 162 N with 19.5
/// ms; the wheel model's own interval force, before the RLS, 616 → 65 N on the front
/// left); at 1 kHz, where the choice hardly matters, not raise it by 2 % (77 → 72 N;
/// 136 → 132 N with 19.5 ms).
#[test]
fn the_torques_timing_found_from_the_log_keeps_the_force_at_100_hz() {
    let rms = |rate_hz: f64, adapt: bool| {
        let (mut sum, mut n) = (0.0, 0usize);
        let mut config = Config::default();
        config.estimator.adapt_torque_timing = adapt;
        for seed in SEEDS {
            let (sim, out) = run_at("paper-braking", seed, rate_hz, &config);
            for i in 1..out.len() {
                if sim.log.vehicle_speed_m_s[i] < 5.0 {
                    continue;
                }
                for (estimate, truth) in out[i].iter().zip(&sim.truth) {
                    let truth = &truth.fx_n;
                    if let Some(fx) = estimate.fx_n {
                        sum += (fx - 0.5 * (truth[i] + truth[i - 1])).powi(2);
                        n += 1;
                    }
                }
            }
        }
        (sum / n as f64).sqrt()
    };
    let (paper_100, timed_100) = (rms(100.0, false), rms(100.0, true));
    assert!(timed_100 < paper_100 / 1.6, "{paper_100} → {timed_100} N");
    let (paper_1k, timed_1k) = (rms(1000.0, false), rms(1000.0, true));
    assert!(timed_1k < 1.02 * paper_1k, "{paper_1k} → {timed_1k} N");
}

/// Issue 21, the RLS's memory: under an ABS that sweeps the slip through the peak in a
/// cycle of about 0.1 s, behind 100 Hz CAN, the RLS's μ falls short of the tyre's where the
/// true slip is near the peak (0.7–1.5 × s_op), by what its memory averages away. On
/// `production-abs` (1 kHz, the rear wheels, seeds 1–3) the default τ of 9.5 ms must
/// leave at most two thirds of the mean shortfall that 19.5 ms, the former default,
/// leaves (measured: 0.175 → 0.096, on a tyre of peak 1.15).
#[test]
fn a_shorter_memory_follows_the_abs_cycles_peaks() {
    let shortfall = |tau_s: f64| {
        let (mut sum, mut n) = (0.0, 0usize);
        let mut config = Config::default();
        config.estimator.forgetting_time_s = tau_s;
        for seed in SEEDS {
            let (sim, out) = run("production-abs", seed, &config);
            for (i, estimates) in out.iter().enumerate() {
                for w in [Wheel::RearLeft, Wheel::RearRight] {
                    let truth = &sim.truth[w as usize];
                    let near_peak = (0.7..=1.5).contains(&(truth.slip[i] / truth.optimal_slip[i]));
                    let flagged = estimates[w as usize].flags.intersects(SampleFlags::NO_MU);
                    if let (Some(mu), true, false) = (estimates[w as usize].mu, near_peak, flagged)
                    {
                        sum += (truth.fx_n[i] / truth.fz_n[i]).abs() - mu.abs();
                        n += 1;
                    }
                }
            }
        }
        sum / n as f64
    };
    let (former, default) = (
        shortfall(0.019496),
        shortfall(Config::default().estimator.forgetting_time_s),
    );
    assert!(default < 2.0 / 3.0 * former, "{former} → {default}");
}
