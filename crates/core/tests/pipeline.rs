//! The estimator over whole synthetic logs whose truth is known in closed form.
//!
//! The synthetic wheel obeys Eq. (3) exactly: for a chosen slip s(t) on road j, the
//! tyre force is Fx = −μʲ(s)·Fz (braking), and the torque is chosen so that the wheel
//! decelerates as ω = (1 − s)·v/R requires. So the RLS must find Fx, and the window
//! must recognise road j.

#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use roadid_core::load::normal_load;
use roadid_core::{
    identify_log, identify_wheel, paper_road_table, Config, Estimator, Log, SampleFlags,
    VehicleSample, Wheel, WheelEstimate,
};

/// A braking log on one table road with slip ramping from `s0` to `s1`.
fn braking_log(
    config: &Config,
    road: usize,
    s0: f64,
    s1: f64,
    n: usize,
    dt: impl Fn(usize) -> f64,
) -> Log {
    let slip_at = |k: usize| s0 + (s1 - s0) * k as f64 / n as f64;
    braking_log_with(config, road, slip_at, n, dt)
}

/// A braking log on one table road with slip `slip_at(k)` at sample k.
fn braking_log_with(
    config: &Config,
    road: usize,
    slip_at: impl Fn(usize) -> f64,
    n: usize,
    dt: impl Fn(usize) -> f64,
) -> Log {
    let v = &config.vehicle;
    let curve = &config.roads[road];
    let (r, j) = (v.wheel_radius_m, v.wheel_inertia_kg_m2);
    let mut log = Log::default();
    let (mut t, mut speed) = (0.0, 45.0);
    let omega_at = |k: usize, speed: f64| (1.0 - slip_at(k)) * speed / r;
    for k in 0..n {
        let step = dt(k);
        // The deceleration the four tyres' forces give: Σ μ·Fz = μ·M·g, less the drag,
        // so that the log passes the force-balance check.
        let drag = 0.5 * 1.2 * v.drag_area_m2 * speed * speed;
        let ax = -curve.mu(slip_at(k)) * 9.80665 - drag / v.mass_kg;
        let loads = normal_load(v, ax);
        let next_speed = speed + ax * step;
        let omega = omega_at(k, speed);
        let omega_next = omega_at(k + 1, next_speed);
        let torque = |fz: f64| {
            let fx = -curve.mu(slip_at(k)) * fz;
            let rolling = v.rolling_resistance_coeff * fz * r;
            j * (omega_next - omega) / step + fx * r + rolling
        };
        log.push(&VehicleSample {
            time_s: t,
            vehicle_speed_m_s: speed,
            longitudinal_accel_m_s2: ax,
            wheel_speed_rad_s: [omega; 4],
            wheel_torque_nm: [
                torque(loads.front_n),
                torque(loads.front_n),
                torque(loads.rear_n),
                torque(loads.rear_n),
            ],
        });
        t += step;
        speed = next_speed;
    }
    log
}

fn run(log: &Log, config: &Config) -> Vec<[WheelEstimate; 4]> {
    let mut out = Vec::new();
    identify_log(log, config, |_, e| out.push(*e)).unwrap();
    out
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn each_road_is_recognised_and_its_force_found() {
    let config = Config::default();
    for road in 0..config.roads.len() {
        let peak = config.roads[road].peak();
        let log = braking_log(&config, road, 0.02, peak.optimal_slip * 1.5, 2000, |_| 1e-3);
        let out = run(&log, &config);
        let last = out.last().unwrap()[0];
        let id = last.identification.unwrap();
        assert_eq!(id.road, road, "{}", config.roads[road].name);
        assert!((id.mu_max_table - peak.mu_max).abs() < 1e-12);
        // The default reports the continuous k·μmax. k is fitted to the RLS's μ, which lags
        // the ramp by about τ/Δt ≈ 10 samples: within the 2 % the force check allows.
        assert!(
            (id.mu_max - peak.mu_max).abs() < 0.02 * peak.mu_max,
            "{}: {} vs {}",
            config.roads[road].name,
            id.mu_max,
            peak.mu_max
        );
        let want = -config.roads[road].mu(last.slip.unwrap()) * last.fz_n.unwrap();
        assert!(
            (last.fx_n.unwrap() - want).abs() < 0.02 * want.abs() + 1.0,
            "{}: {} vs {want}",
            config.roads[road].name,
            last.fx_n.unwrap()
        );
    }
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn streaming_and_batch_agree_exactly() {
    let config = Config::default();
    let log = braking_log(&config, 4, 0.01, 0.2, 3000, |_| 1e-3);
    let batch = run(&log, &config);
    let mut stream = Estimator::new(&config).unwrap();
    for (i, expected) in batch.iter().enumerate() {
        assert_eq!(
            &stream.push(&log.sample(i).unwrap()),
            expected,
            "sample {i}"
        );
    }
}

/// The wheels on any number of threads are the batch's, sample for sample, over a log
/// with skipped samples (NaN on one wheel, inf on another, a repeated time on all four)
/// and irregular steps; so is the state returned.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn the_wheels_on_any_number_of_threads_are_the_batch() {
    let config = Config::default();
    // 4500 samples (5 s): the synthetic car, braking at up to 0.8 g from 45 m/s, still rolls.
    let n = 4500;
    let mut log = braking_log(&config, 3, 0.01, 0.2, n, |k| 1e-3 + 1e-4 * (k % 3) as f64);
    log.wheel_speed_rad_s[1][2500] = f64::NAN;
    log.wheel_torque_nm[3][3600] = f64::INFINITY;
    log.time_s[4000] = log.time_s[3999];
    let batch = run(&log, &config);
    for threads in 0..=5 {
        let mut got: [Vec<(usize, WheelEstimate)>; 4] = Default::default();
        let sinks = got
            .each_mut()
            .map(|out| move |i: usize, e: &WheelEstimate| out.push((i, *e)));
        let end = roadid_core::identify_wheels(threads, &log, &config, sinks).unwrap();
        for wheel in Wheel::ALL {
            let got = &got[wheel as usize];
            assert_eq!(got.len(), n, "{threads} threads, {wheel:?}");
            for (k, (i, e)) in got.iter().enumerate() {
                assert_eq!(
                    (*i, e),
                    (k, &batch[k][wheel as usize]),
                    "{threads} threads, {wheel:?}, sample {k}"
                );
            }
            let last = batch[n - 1][wheel as usize].identification;
            assert_eq!(
                (end.wheel(wheel).wheel(), end.wheel(wheel).identification()),
                (wheel, last)
            );
        }
        // The repeated time skips sample 4000 on every wheel; NaN and inf one wheel each.
        assert_eq!(end.skipped(), [1, 2, 1, 2], "{threads} threads");
    }
    let mut bad = config.clone();
    bad.estimator.window_s = 0.0;
    let none = |_: usize, _: &WheelEstimate| {};
    assert!(roadid_core::identify_wheels(2, &log, &bad, [none; 4]).is_err());
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn one_wheel_alone_is_that_wheels_part_of_the_batch() {
    let config = Config::default();
    let log = braking_log(&config, 4, 0.01, 0.2, 3000, |_| 1e-3);
    let batch = run(&log, &config);
    for wheel in Wheel::ALL {
        let mut alone = Vec::new();
        identify_wheel(&log, &config, wheel, |i, e| alone.push((i, *e))).unwrap();
        assert_eq!(alone.len(), batch.len(), "{wheel:?}");
        for (i, e) in alone {
            assert_eq!(e, batch[i][wheel as usize], "{wheel:?}, sample {i}");
        }
    }
    let mut bad = config.clone();
    bad.estimator.forgetting_factor = 1.5;
    assert!(identify_wheel(&log, &bad, Wheel::FrontLeft, |_, _| {}).is_err());
}

/// A log on wet asphalt scaled by `k` (μ = k·μ_wet(s), exactly the continuous model),
/// with slip ramping from 0.02 to `top` × the road's s_op.
fn scaled_wet_asphalt_log(config: &Config, k: f64, top: f64) -> Log {
    let mut truth = config.clone();
    let wet = &mut truth.roads[3];
    assert_eq!(wet.name, "wet asphalt");
    wet.c1 *= k;
    wet.c3 *= k;
    let s_op = config.roads[3].peak().optimal_slip;
    braking_log(&truth, 3, 0.02, top * s_op, 2000, |_| 1e-3)
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn continuous_mu_max_finds_a_road_between_the_curves() {
    let config = Config::default();
    let table = config.roads[3].peak().mu_max; // 0.80
    let last = run(&scaled_wet_asphalt_log(&config, 0.9, 1.5), &config)
        .last()
        .unwrap()[0];
    let id = last.identification.unwrap();
    assert_eq!(id.road, 3);
    assert_eq!(id.mu_max_table, table);
    // Truth is 0.9 × 0.80 = 0.72; the table alone would say 0.80. The fit sees the RLS's μ,
    // which lags the ramp (see above): allow 1 % of k.
    assert!((id.scale - 0.9).abs() < 0.009, "k = {}", id.scale);
    assert!((id.mu_max - 0.9 * table).abs() < 0.01, "{}", id.mu_max);
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn continuous_mu_max_needs_slip_near_the_peak() {
    // Slip only up to 0.4 × s_op: below the 0.5 × s_op excitation, so the table's μmax
    // (with the band rule off: the default does not identify at all, see below).
    let mut config = Config::default();
    config.estimator.max_band_width = 0.0;
    let last = run(&scaled_wet_asphalt_log(&config, 0.9, 0.4), &config)
        .last()
        .unwrap()[0];
    let id = last.identification.unwrap();
    assert_eq!(id.road, 3);
    assert_eq!(id.mu_max, id.mu_max_table);
    assert!(
        id.scale < 0.95,
        "the fit itself still sees the lower road: {}",
        id.scale
    );
}

/// Issue 21: slip only on the curves' linear part cannot tell μmax; the default says
/// "not identified, μmax ≥ what was seen" instead of the table's guess.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn below_the_peak_the_default_answers_only_a_lower_bound() {
    let config = Config::default();
    let truth = 0.9 * config.roads[3].peak().mu_max;
    let out = run(&scaled_wet_asphalt_log(&config, 0.9, 0.4), &config);
    let last = out.last().unwrap()[0];
    assert_eq!(last.identification, None);
    assert!(
        last.flags.contains(SampleFlags::LOW_EXCITATION),
        "{:?}",
        last.flags
    );
    // The lower bound is the window's largest |μ|: the RLS's μ at the ramp's end, within
    // the 2 % its lag costs (see above) of 0.9·μ_wet(0.4·s_op), and below the truth.
    let s_top = 0.4 * config.roads[3].peak().optimal_slip;
    let at_top = 0.9 * config.roads[3].mu(s_top);
    let seen = last.mu_seen.unwrap();
    assert!(
        (seen - at_top).abs() < 0.02 * at_top,
        "{seen} against {at_top}"
    );
    assert!(seen < truth);
    // Up to 1.5 × s_op the same road identifies, its band narrow and holding the truth.
    let last = run(&scaled_wet_asphalt_log(&config, 0.9, 1.5), &config)
        .last()
        .unwrap()[0];
    let id = last.identification.unwrap();
    assert!(id.mu_max_lo <= truth && truth <= id.mu_max_hi, "{id:?}");
    assert!(id.mu_max_hi - id.mu_max_lo <= config.estimator.max_band_width);
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn the_default_waits_for_a_full_window_and_the_paper_does_not() {
    let default = Config::default();
    let log = braking_log(&default, 4, 0.05, 0.2, 1000, |_| 1e-3);
    let first = |config: &Config| {
        run(&log, config)
            .iter()
            .position(|e| e[0].identification.is_some())
            .map(|i| log.time_s[i])
    };
    // The first window sample is at 1 ms (sample 0 has no force yet), so the window is
    // full at 1 ms + T: with the band rule off, that is when the default identifies.
    let full = Config {
        estimator: roadid_core::EstimatorParams {
            max_band_width: 0.0,
            ..default.estimator.clone()
        },
        ..default.clone()
    };
    let t = first(&full).unwrap();
    assert!(
        (t - (0.001 + full.estimator.window_s)).abs() < 1.5e-3,
        "{t}"
    );
    // The band rule waits, besides, for the window to reach half the band's roads'
    // largest s_op: never earlier.
    assert!(first(&default).unwrap() >= t);
    assert!(first(&Config::paper()).unwrap() < 0.005);
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn irregular_sampling_uses_each_interval() {
    let config = Config::default();
    // Intervals cycling 0.5, 1, 2 ms: the closed-form torque uses each one, so must the RLS.
    let log = braking_log(&config, 5, 0.02, 0.25, 3000, |k| {
        [0.5e-3, 1e-3, 2e-3][k % 3]
    });
    let last = run(&log, &config).last().unwrap()[0];
    assert_eq!(last.identification.unwrap().road, 5);
    let want = -config.roads[5].mu(last.slip.unwrap()) * last.fz_n.unwrap();
    assert!((last.fx_n.unwrap() - want).abs() < 0.02 * want.abs());
}

/// The reported band carries the table's shape error: on clean braking on each table
/// road, at least 2 × 8 % of μmax wide (`BAND_SHAPE_FLOOR`), and 2 × 0.02 at the least
/// (`BAND_MIN_HALF_WIDTH`), holding μmax. The paper's method, without the plausibility
/// rules, reports the window's noise band alone: on such a log narrower wherever 8 % of
/// μmax is above 0.02.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn the_band_carries_the_tables_shape_error() {
    let config = Config::default();
    let paper = Config::paper();
    for road in 0..config.roads.len() {
        let peak = config.roads[road].peak();
        let log = braking_log(&config, road, 0.02, peak.optimal_slip * 1.5, 2000, |_| 1e-3);
        let id = run(&log, &config).last().unwrap()[0]
            .identification
            .unwrap();
        let width = id.mu_max_hi - id.mu_max_lo;
        let name = &config.roads[road].name;
        let floor = (2.0 * 0.08 * id.mu_max).max(0.04);
        assert!(width >= floor - 1e-12, "{name}: {width}");
        assert!(
            id.mu_max_lo <= id.mu_max && id.mu_max <= id.mu_max_hi,
            "{name}"
        );
        let paper_id = run(&log, &paper).last().unwrap()[0].identification.unwrap();
        let paper_width = paper_id.mu_max_hi - paper_id.mu_max_lo;
        if 0.08 * id.mu_max > 0.02 {
            assert!(
                paper_width < width,
                "{name}: paper {paper_width}, default {width}"
            );
        }
    }
}

/// A table with one road twice (the second a copy under another name): the two best
/// roads fit exactly alike, so the confidence 1 − best/second is 0, under the default's
/// ambiguity gate at every sample. No sample identifies, and each one that would have is
/// flagged `ambiguous`; without the gate (the paper's method) the same log identifies.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn two_roads_alike_are_ambiguous_not_identified() {
    let mut config = Config::default();
    let mut twin = config.roads[2].clone();
    twin.name = format!("{} (copy)", twin.name);
    config.roads.push(twin);
    let peak = config.roads[2].peak();
    let log = braking_log(&config, 2, 0.02, peak.optimal_slip * 1.5, 2000, |_| 1e-3);
    let out = run(&log, &config);
    assert!(out.iter().all(|e| e[0].identification.is_none()));
    let ambiguous = out
        .iter()
        .filter(|e| e[0].flags.contains(SampleFlags::AMBIGUOUS))
        .count();
    // The slip passes min_slip 0.03 within the first 120 samples and the window is full
    // after T = 0.2 s: from the 200th sample on, every one reaches the gate.
    assert!(ambiguous >= 1700, "{ambiguous} of {}", out.len());
    let paper = Config {
        roads: config.roads.clone(),
        ..Config::paper()
    };
    let out = run(&log, &paper);
    let last = out.last().unwrap()[0];
    assert!(last.identification.is_some());
    assert!(out
        .iter()
        .all(|e| !e[0].flags.contains(SampleFlags::AMBIGUOUS)));
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn below_min_slip_the_identification_is_held() {
    let config = Config::default();
    // Slip up to 0.15 on wet asphalt, back down to 0.02 over 0.3 s, then 0.02 for 0.5 s:
    // below the 0.03 threshold, no new identification.
    let slip_at = |k: usize| match k {
        0..1000 => 0.05 + 0.1 * k as f64 / 1000.0,
        1000..1300 => 0.15 - 0.13 * (k - 1000) as f64 / 300.0,
        _ => 0.02,
    };
    let log = braking_log_with(&config, 3, slip_at, 1800, |_| 1e-3);
    let out = run(&log, &config);
    let first_below = (1000..1300)
        .find(|&k| slip_at(k) < config.estimator.min_slip)
        .unwrap();
    let held = out[first_below - 1][0].identification.unwrap();
    assert_eq!(held.road, 3);
    for e in &out[first_below + 20..] {
        assert!(e[0].slip.unwrap() < config.estimator.min_slip);
        assert!(!e[0].updated);
        assert!(e[0].flags.contains(SampleFlags::HELD));
        assert_eq!(e[0].identification, Some(held));
    }
}

/// A log that steps from 15 % slip to free rolling in one sample, which no wheel does:
/// the force balance flags the step and drops the identification.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn an_unphysical_step_drops_the_identification() {
    let config = Config::default();
    let mut log = braking_log(&config, 3, 0.05, 0.15, 1000, |_| 1e-3);
    let end = log.sample(log.len() - 1).unwrap();
    let v = &config.vehicle;
    let speed = end.vehicle_speed_m_s;
    // Coasting: drag and rolling resistance are all that slow the car.
    let coasting = -(0.5 * 1.2 * v.drag_area_m2 * speed * speed
        + v.rolling_resistance_coeff * v.mass_kg * 9.80665)
        / v.mass_kg;
    for k in 1..=500 {
        log.push(&VehicleSample {
            time_s: end.time_s + k as f64 * 1e-3,
            longitudinal_accel_m_s2: coasting,
            wheel_speed_rad_s: [speed / v.wheel_radius_m; 4],
            wheel_torque_nm: [0.0; 4],
            ..end
        });
    }
    let out = run(&log, &config);
    assert!(out[999][0].identification.is_some());
    assert!(out[1000][0].flags.contains(SampleFlags::FORCE_BALANCE));
    assert_eq!(out[1000][0].identification, None);
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn before_the_first_identification_the_target_is_dry_asphalt() {
    let config = Config::default();
    let log = braking_log(&config, 0, 0.0, 0.005, 100, |_| 1e-3);
    let out = run(&log, &config);
    let dry_asphalt = paper_road_table()[5].peak().optimal_slip;
    assert!(out
        .iter()
        .all(|e| e[0].identification.is_none() && e[0].target_slip == dry_asphalt));
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn nan_inf_and_backwards_time_are_skipped_and_counted() {
    let config = Config::default();
    let mut log = braking_log(&config, 4, 0.02, 0.2, 1000, |_| 1e-3);
    log.wheel_speed_rad_s[0][500] = f64::NAN;
    log.wheel_torque_nm[0][501] = f64::INFINITY;
    log.time_s[502] = log.time_s[100]; // backwards
    let mut estimator = Estimator::new(&config).unwrap();
    let mut skipped_estimates = 0;
    for i in 0..log.len() {
        let e = estimator.push(&log.sample(i).unwrap());
        if e[0].slip.is_none() {
            skipped_estimates += 1;
        }
    }
    assert_eq!(estimator.skipped(), [3, 1, 1, 1]);
    assert_eq!(skipped_estimates, 3);
    assert_eq!(
        estimator
            .wheel(roadid_core::Wheel::FrontLeft)
            .identification()
            .unwrap()
            .road,
        4
    );
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn zero_speed_gives_no_slip_and_no_panic() {
    let config = Config::default();
    let mut estimator = Estimator::new(&config).unwrap();
    for k in 0..100 {
        let s = VehicleSample {
            time_s: k as f64 * 1e-3,
            vehicle_speed_m_s: 0.0,
            longitudinal_accel_m_s2: 0.0,
            wheel_speed_rad_s: [0.0; 4],
            wheel_torque_nm: [-500.0; 4],
        };
        let e = estimator.push(&s);
        assert!(e
            .iter()
            .all(|w| w.slip.is_none() && w.identification.is_none()));
    }
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn invalid_configuration_is_refused() {
    let mut config = Config::default();
    config.estimator.forgetting_factor = 0.0;
    assert!(Estimator::new(&config).is_err());
    assert!(identify_log(&Log::default(), &config, |_, _| {}).is_err());
}

#[cfg(not(target_arch = "wasm32"))]
proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    #[test]
    fn no_input_panics(values in proptest::collection::vec(proptest::num::f64::ANY, 11 * 64)) {
        let mut estimator = Estimator::new(&Config::default()).unwrap();
        for c in values.chunks(11) {
            let s = VehicleSample {
                time_s: c[0],
                vehicle_speed_m_s: c[1],
                longitudinal_accel_m_s2: c[2],
                wheel_speed_rad_s: [c[3], c[4], c[5], c[6]],
                wheel_torque_nm: [c[7], c[8], c[9], c[10]],
            };
            for e in estimator.push(&s) {
                if let Some(s) = e.slip { proptest::prop_assert!((0.0..=1.0).contains(&s)); }
            }
        }
    }
}

/// The log's signals that one spike is put into, and the wheels it concerns.
#[derive(Debug, Clone, Copy)]
enum Spiked {
    TorqueFrontLeft,
    WheelSpeedFrontLeft,
    Acceleration,
    VehicleSpeed,
}

fn spike(log: &mut Log, signal: Spiked, at: usize, value: f64) {
    match signal {
        Spiked::TorqueFrontLeft => log.wheel_torque_nm[0][at] = value,
        Spiked::WheelSpeedFrontLeft => log.wheel_speed_rad_s[0][at] = value,
        Spiked::Acceleration => log.longitudinal_accel_m_s2[at] = value,
        Spiked::VehicleSpeed => log.vehicle_speed_m_s[at] = value,
    }
}

/// A braking on wet asphalt, up to 1.5 × its s_op, at 1 kHz: the default configuration,
/// the road's index, the log and its estimates, for the tests that spoil one sample.
fn wet_braking() -> (Config, usize, Log, Vec<[WheelEstimate; 4]>) {
    let config = Config::default();
    let road = 3; // wet asphalt
    let top = config.roads[road].peak().optimal_slip * 1.5;
    let clean = braking_log(&config, road, 0.02, top, 2000, |_| 1e-3);
    let reference = run(&clean, &config);
    (config, road, clean, reference)
}

/// One finite but impossible sample (float32's largest, the usual "invalid" marker, or a
/// 1e20 spike) in any signal is skipped and flagged at that sample, on the wheels that
/// read it; afterwards every wheel is identified as on the clean log, and no μ beyond
/// the physical goes unflagged.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn one_implausible_sample_does_not_ruin_a_wheel() {
    use roadid_core::{SampleFlags, SignalLimits};
    let (config, road, clean, reference) = wet_braking();
    let limits = SignalLimits::new(&config);
    let cases = [
        (
            Spiked::TorqueFrontLeft,
            f64::from(f32::MAX),
            SampleFlags::MISSING_INPUT,
            1,
        ),
        (
            Spiked::TorqueFrontLeft,
            3.4028235e38,
            SampleFlags::MISSING_INPUT,
            1,
        ),
        (Spiked::TorqueFrontLeft, 1e20, SampleFlags::OUT_OF_RANGE, 1),
        (
            Spiked::WheelSpeedFrontLeft,
            1e20,
            SampleFlags::OUT_OF_RANGE,
            1,
        ),
        (Spiked::Acceleration, 1e20, SampleFlags::OUT_OF_RANGE, 4),
        (Spiked::VehicleSpeed, -1e20, SampleFlags::OUT_OF_RANGE, 4),
    ];
    let at = 100;
    for (signal, value, flag, wheels) in cases {
        let mut log = clean.clone();
        spike(&mut log, signal, at, value);
        let out = run(&log, &config);
        let flagged = out[at].iter().filter(|e| e.flags.contains(flag)).count();
        assert_eq!(flagged, wheels, "{signal:?} = {value:e}: wheels flagged");
        for (k, estimates) in out.iter().enumerate() {
            for e in estimates {
                if let Some(mu) = e.mu {
                    assert!(mu.is_finite(), "{signal:?}: μ {mu} at {k}");
                    assert!(
                        mu.abs() <= limits.max_abs_mu
                            || e.flags.contains(SampleFlags::MU_IMPLAUSIBLE),
                        "{signal:?}: |μ| = {mu} unflagged at {k}"
                    );
                }
            }
        }
        // After the window has passed the spike, the roads are the clean log's.
        let after = at + 400;
        let same = (after..out.len())
            .filter(|&k| {
                (0..4).all(|w| {
                    out[k][w].identification.map(|i| i.road)
                        == reference[k][w].identification.map(|i| i.road)
                })
            })
            .count();
        let share = same as f64 / (out.len() - after) as f64;
        assert!(
            share >= 0.99,
            "{signal:?} = {value:e}: {share} of samples as on the clean log"
        );
        let last = out.last().unwrap();
        assert!(last
            .iter()
            .all(|e| e.identification.is_some_and(|i| i.road == road)));
    }
}

/// Wheel speeds of the wrong sign are outside the plausible range at every sample: the
/// wheels are flagged throughout and never identified, instead of reporting a road.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn wheel_speeds_of_the_wrong_sign_are_flagged_not_identified() {
    use roadid_core::SampleFlags;
    let config = Config::default();
    let mut log = braking_log(&config, 5, 0.02, 0.2, 1000, |_| 1e-3);
    for omega in &mut log.wheel_speed_rad_s {
        omega.iter_mut().for_each(|w| *w = -*w);
    }
    let out = run(&log, &config);
    for estimates in &out {
        for e in estimates {
            assert!(e.flags.contains(SampleFlags::OUT_OF_RANGE));
            assert_eq!(e.identification, None);
        }
    }
}

/// A μ beyond the physical (a torque within range but far from what the wheel's motion
/// needs) is reported, flagged and kept out of the window; the flag counts add up. The
/// torque rises over 0.1 s, so the RLS follows it up to the largest interval force it
/// takes (`force_outlier` beyond, where μ is about 3.5: still beyond the physical 1.75);
/// once the torque is back, the RLS takes every interval again.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn an_unphysical_mu_is_flagged_and_counted() {
    use roadid_core::{SampleFlags, SignalLimits};
    let config = Config::default();
    let limits = SignalLimits::new(&config);
    let mut log = braking_log(&config, 3, 0.02, 0.2, 1000, |_| 1e-3);
    // Up to 90 % of the plausible torque, braking, over 100 samples, then held for 20.
    let from = log.wheel_torque_nm[0][300];
    let to = -0.9 * limits.wheel_torque_nm.high;
    for k in 300..420 {
        let share = ((k - 300) as f64 / 100.0).min(1.0);
        log.wheel_torque_nm[0][k] = from + share * (to - from);
    }
    let mut estimator = Estimator::new(&config).unwrap();
    let (mut implausible, mut outliers_after) = (0, 0);
    for k in 0..log.len() {
        let e = estimator.push(&log.sample(k).unwrap())[0];
        outliers_after += usize::from(k > 420 && e.flags.contains(SampleFlags::FORCE_OUTLIER));
        let beyond = e.mu.is_some_and(|mu| mu.abs() > limits.max_abs_mu);
        assert_eq!(
            beyond,
            e.flags.contains(SampleFlags::MU_IMPLAUSIBLE),
            "at {k}"
        );
        implausible += u64::from(beyond);
    }
    assert!(
        implausible > 0,
        "the test's torque must give an unphysical μ"
    );
    assert_eq!(
        estimator.flag_counts()[0].of(SampleFlags::MU_IMPLAUSIBLE),
        implausible
    );
    assert_eq!(
        outliers_after, 0,
        "the RLS takes the intervals after the ramp"
    );
}

/// What an exit 0 promises of the estimates, for the fuzz properties below: one estimate
/// per wheel and sample (none lost), every μ and identification finite, and any μ
/// beyond the physical flagged.
#[cfg(not(target_arch = "wasm32"))]
fn assert_trustworthy(log: &Log, config: &Config) {
    let limits = roadid_core::SignalLimits::new(config);
    let out = run(log, config);
    assert_eq!(out.len(), log.len(), "an estimate per sample");
    for (k, estimates) in out.iter().enumerate() {
        for e in estimates {
            assert_eq!(e.untrustworthy(&limits), None, "at {k}: {e:?}");
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn fuzz_cases() -> u32 {
    std::env::var("ROADID_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64)
}

/// Values loggers and damaged files put in place of a sample.
#[cfg(not(target_arch = "wasm32"))]
const NASTY: [f64; 12] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    3.4028235e38,
    -3.4028235e38,
    1e20,
    -1e20,
    1e308,
    7e303,
    -0.0,
    1e-300,
    65535.0,
];

#[cfg(not(target_arch = "wasm32"))]
proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(fuzz_cases()))]

    /// Any nasty values at any samples of any signals: the estimates stay trustworthy.
    #[test]
    fn nasty_samples_never_give_untrustworthy_estimates(
        hits in proptest::collection::vec((0usize..1500, 0usize..11, 0usize..NASTY.len()), 1..20)
    ) {
        let config = Config::default();
        let mut log = braking_log(&config, 4, 0.02, 0.2, 1500, |_| 1e-3);
        for (at, signal, value) in hits {
            let v = NASTY[value];
            match signal {
                0 => log.time_s[at] = v,
                1 => log.vehicle_speed_m_s[at] = v,
                2 => log.longitudinal_accel_m_s2[at] = v,
                3..=6 => log.wheel_speed_rad_s[signal - 3][at] = v,
                _ => log.wheel_torque_nm[signal - 7][at] = v,
            }
        }
        assert_trustworthy(&log, &config);
    }

    /// Any configuration that validates, its numbers drawn anywhere inside their physical
    /// bounds (log-uniformly where the bound is above 0), gives trustworthy estimates:
    /// the bounds leave nothing that could overflow.
    #[test]
    fn any_valid_configuration_gives_trustworthy_estimates(
        picks in proptest::collection::vec((0usize..17, 0.0f64..1.0), 1..6)
    ) {
        let base = Config::default();
        let mut json = serde_json::to_value(&base).unwrap();
        let fields = [
            ("vehicle", "mass_kg"), ("vehicle", "cg_height_m"), ("vehicle", "wheel_radius_m"),
            ("vehicle", "wheel_inertia_kg_m2"), ("vehicle", "rolling_resistance_coeff"),
            ("estimator", "forgetting_factor"), ("estimator", "window_s"),
            ("estimator", "min_slip"), ("estimator", "min_speed_m_s"),
            ("estimator", "initial_force_n"), ("estimator", "initial_gain"),
            ("estimator", "max_gain"), ("estimator", "min_confidence"),
            ("estimator", "continuous_min_excitation"),
            ("road", "c1"), ("road", "c2"), ("road", "c3"),
        ];
        for (field, u) in picks {
            let (section, key) = fields[field];
            let b = roadid_core::bounds::bounds_of(section, key).unwrap();
            let low = if b.low > 0.0 { b.low } else { b.high * 1e-9 };
            let value = if b.low >= 0.0 {
                low * (b.high / low).powf(u)
            } else {
                b.low + (b.high - b.low) * u
            };
            let value = serde_json::json!(value);
            if section == "road" {
                json["roads"][field % 6][key] = value;
            } else {
                json[section][key] = value;
            }
        }
        let Ok(config) = serde_json::from_value::<Config>(json) else { return Ok(()); };
        if config.validate().is_err() {
            return Ok(());
        }
        let log = braking_log(&base, 4, 0.02, 0.2, 800, |_| 1e-3);
        assert_trustworthy(&log, &config);
    }
}

/// A plausible-looking but impossible sample: a wheel-speed dropout to 0 for one sample,
/// or a braking torque spike at 0.9 of the plausible range for one sample. Each value is
/// inside its range, so only the RLS's measurement can tell: the wheel model's force over
/// the interval is about 10⁵ N (the dropout: J·ω̇/R with ω̇ = ω/Δt) or 2·μ·M·g (the spike),
/// far beyond what a tyre gives. The intervals it touches are flagged `force_outlier` and
/// not taken: the dropout's two; the spike's two as well, since the torque's timing
/// (`adapt_torque_timing`) gives each interval a share of both ends' torques, and only
/// the one after it with Eq. (4)'s torque at the start. The force afterwards is the clean
/// log's to 20 N, and the clean log raises no such flag. With the plausibility rules off
/// they are flagged but taken, and the force is bent by more than 500 N.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn an_in_range_dropout_or_spike_does_not_bend_the_force() {
    use roadid_core::{SampleFlags, SignalLimits};
    let (config, _, clean, reference) = wet_braking();
    let limits = SignalLimits::new(&config);
    let outliers = |out: &[[WheelEstimate; 4]]| {
        (out.iter().enumerate())
            .filter(|(_, e)| e[0].flags.contains(SampleFlags::FORCE_OUTLIER))
            .map(|(k, _)| k)
            .collect::<Vec<_>>()
    };
    assert!(outliers(&reference).is_empty(), "no flag on the clean log");
    let at = 1000;
    let spike_torque = -0.9 * limits.wheel_torque_nm.high;
    let mut at_start = config.clone();
    at_start.estimator.adapt_torque_timing = false;
    let cases = [
        (Spiked::WheelSpeedFrontLeft, 0.0, &config, vec![at, at + 1]),
        (
            Spiked::TorqueFrontLeft,
            spike_torque,
            &config,
            vec![at, at + 1],
        ),
        (
            Spiked::TorqueFrontLeft,
            spike_torque,
            &at_start,
            vec![at + 1],
        ),
    ];
    for (signal, value, config, flagged) in cases {
        let reference = run(&clean, config);
        let mut log = clean.clone();
        spike(&mut log, signal, at, value);
        let out = run(&log, config);
        assert_eq!(outliers(&out), flagged, "{signal:?} = {value}");
        let bent = |out: &[[WheelEstimate; 4]]| {
            (at + 2..out.len())
                .map(|k| (out[k][0].fx_n.unwrap() - reference[k][0].fx_n.unwrap()).abs())
                .fold(0.0, f64::max)
        };
        assert!(bent(&out) <= 20.0, "{signal:?}: {} N", bent(&out));
        let mut rules_off = config.clone();
        rules_off.estimator.plausibility_rules = false;
        let taken = run(&log, &rules_off);
        assert_eq!(outliers(&taken), flagged, "{signal:?}, rules off");
        let clean_off = run(&clean, &rules_off);
        let off_bent = (at + 2..at + 5)
            .map(|k| (taken[k][0].fx_n.unwrap() - clean_off[k][0].fx_n.unwrap()).abs())
            .fold(0.0, f64::max);
        assert!(off_bent > 500.0, "{signal:?}, rules off: {off_bent} N");
    }
}

/// A wheel speed held between a slow sensor's updates (here 5 Hz in a 1 kHz log) makes
/// each update's whole change in one interval: ω̇ over that one sample is beyond the
/// outlier bound (checked here by hand), but over the time since the last update it is
/// the wheel's real deceleration. No interval is refused as `force_outlier`.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn a_held_wheel_speed_is_not_an_outlier() {
    use roadid_core::load::WheelLoad;
    use roadid_core::{SampleFlags, SignalLimits};
    let (config, _, mut log, _) = wet_braking();
    let hold = 200;
    let speeds = &mut log.wheel_speed_rad_s[0];
    for k in 0..speeds.len() {
        speeds[k] = speeds[k - k % hold];
    }
    let v = &config.vehicle;
    let bound = 2.0
        * SignalLimits::new(&config).max_abs_mu
        * WheelLoad::new(v, Wheel::FrontLeft).static_n
        * 1.6; // the front load at most 1.6 × static under this braking
    let jump = (1..speeds.len())
        .map(|k| {
            let accel = (speeds[k] - speeds[k - 1]) / (log.time_s[k] - log.time_s[k - 1]);
            v.wheel_inertia_kg_m2 * accel.abs() / v.wheel_radius_m
        })
        .fold(0.0, f64::max);
    assert!(
        jump > bound,
        "the test's hold must make a one-sample jump: {jump} N"
    );
    let out = run(&log, &config);
    let outliers = (out.iter())
        .filter(|e| e[0].flags.contains(SampleFlags::FORCE_OUTLIER))
        .count();
    assert_eq!(outliers, 0);
}
