//! A log without wheel torque, vehicle speed or acceleration: the reader derives them
//! (Section 2) from brake pressures, engine torque and gear, and the wheels, and the
//! identification still comes out right. The simulator knows the truth to compare with.

use roadid_core::{identify_log, Config};
use roadid_io::{log_from_table, Origin, Table};
use roadid_sim::{scenario, simulate, SimLog, SimOptions};

fn without(table: &Table, dropped: &[&str]) -> Table {
    Table {
        channels: table
            .channels
            .iter()
            .filter(|c| !dropped.iter().any(|d| c.name == *d))
            .cloned()
            .collect(),
        time_base: None,
        notes: Vec::new(),
        unread: Vec::new(),
    }
}

fn run(name: &str) -> (SimLog, Config) {
    let sim = simulate(&scenario(name).unwrap(), SimOptions::default());
    let config = Config {
        vehicle: sim.vehicle.clone(),
        ..Config::default()
    };
    (sim, config)
}

const MEASURED: [&str; 6] = [
    "vx",
    "ax",
    "torque_fl",
    "torque_fr",
    "torque_rl",
    "torque_rr",
];

/// vx and the torques dropped; the accelerometer kept, as on a car without a speed
/// reference and without torque sensors.
#[test]
fn braking_from_brake_pressures_the_wheels_and_ax() {
    let (sim, config) = run("paper-braking");
    let dropped: Vec<&str> = MEASURED.iter().copied().filter(|&c| c != "ax").collect();
    let table = without(&sim.to_table(), &dropped);
    let loaded = log_from_table(&table, &[], "derived", &config).unwrap();
    for signal in ["vx", "torque_fl", "torque_rr"] {
        let origin = &loaded
            .signals
            .iter()
            .find(|s| s.signal == signal)
            .unwrap()
            .origin;
        assert!(matches!(origin, Origin::Derived(_)), "{signal}: {origin}");
    }
    // Brake torque: exactly −gain × pressure, the simulator's own brake model.
    let gain = config.input.brakes.front_nm_per_bar;
    for (k, p) in sim.aux.brake_pressure_bar[0].iter().enumerate().step_by(97) {
        assert!((loaded.log.wheel_torque_nm[0][k] + gain * p).abs() < 1e-9);
    }
    // Speed: ABS lets some wheel spin back up each cycle, and ax bridges the rest.
    let true_speed: Vec<f64> = sim.log.vehicle_speed_m_s.clone(); // measured with 0.02 m/s noise
    let worst = loaded
        .log
        .vehicle_speed_m_s
        .iter()
        .zip(&true_speed)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.5, "derived vx off by up to {worst} m/s");
    // And the recognition is the same as from the measured channels: dry cement.
    let mut roads = Vec::new();
    identify_log(&loaded.log, &config, |_, e| {
        roads.push(e[0].identification.map(|id| id.road))
    })
    .unwrap();
    assert_eq!(roads.last().copied().flatten(), Some(4), "dry cement");
}

/// Without ax too, vx is the fastest wheel under braking: low by the slip, so the
/// derived ax comes from it and the identification degrades. The signal table says so.
#[test]
fn without_ax_speed_is_the_fastest_wheel_and_ax_its_slope() {
    let (sim, config) = run("paper-braking");
    let table = without(&sim.to_table(), &MEASURED);
    let loaded = log_from_table(&table, &[], "derived", &config).unwrap();
    let origin = |s: &str| {
        loaded
            .signals
            .iter()
            .find(|o| o.signal == s)
            .unwrap()
            .origin
            .to_string()
    };
    assert!(origin("vx").contains("fastest wheel") && !origin("vx").contains("integrated"));
    assert!(origin("ax").contains("slope"), "{}", origin("ax"));
    // Under braking every wheel is at or below the vehicle: the estimate never overshoots
    // by more than the speed sensor's noise.
    let over = loaded
        .log
        .vehicle_speed_m_s
        .iter()
        .zip(&sim.log.vehicle_speed_m_s)
        .map(|(a, b)| a - b)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(over < 0.2, "{over}");
}

#[test]
fn traction_torque_from_the_engine_and_gear() {
    let (sim, config) = run("paper-traction");
    let table = without(&sim.to_table(), &MEASURED[2..]);
    let loaded = log_from_table(&table, &[], "derived", &config).unwrap();
    // Where the converter is locked (speed ratio ≥ 0.85, so torque ratio 1), the derived
    // drive torque is the simulator's: T_e·i_g·i_0·η/2, to the torque sensor's 10 N·m noise.
    let (t, truth) = (&loaded.log.wheel_torque_nm[0], &sim.log.wheel_torque_nm[0]);
    let late: Vec<usize> = (0..t.len())
        .filter(|&k| sim.log.time_s[k] > 5.0 && sim.log.time_s[k] < 7.0)
        .collect();
    let mean_error = late.iter().map(|&k| (t[k] - truth[k]).abs()).sum::<f64>() / late.len() as f64;
    assert!(
        mean_error < 12.0,
        "mean |derived − measured| = {mean_error} N·m"
    );
    // The undriven rear wheels: no drive torque, and the log has brake pressures (zero).
    assert!(loaded.log.wheel_torque_nm[2].iter().all(|&x| x == 0.0));
}

/// Issue 21: the production-sensors ABS stop, its speed from a 10 Hz GNSS 0.1 s late. The
/// reader finds it slow and late, says so in the signal's origin, and fuses it with a_x;
/// the slip it gives is then near the simulator's true slip, where the logged speed's is
/// not. Measured on the front-left wheel (seed 1, the default): the median |error| of
/// the slip 0.0025 with the fused speed, 0.079 with the logged one. Asserted: under 0.005,
/// and under a tenth of the logged one's.
#[test]
fn a_slow_late_speed_is_fused_with_ax_and_gives_the_true_slip() {
    let (sim, config) = run("production-abs");
    let table = sim.to_table();
    let loaded = log_from_table(&table, &[], "production", &config).unwrap();
    let vx = loaded.signals.iter().find(|s| s.signal == "vx").unwrap();
    let Origin::Fused { channel, how } = &vx.origin else {
        panic!("vx not fused: {}", vx.origin);
    };
    assert_eq!(channel, "vx");
    assert!(
        how.contains("updates every 0.1 s") && how.contains("s late"),
        "{how}"
    );
    let r = config.vehicle.wheel_radius_m;
    let slip = |v: f64, omega: f64| {
        roadid_core::slip::slip_ratio(omega, v, r, config.estimator.min_speed_m_s).map(|s| s.ratio)
    };
    let truth = &sim.truth[0].slip;
    let omega = &sim.log.wheel_speed_rad_s[0];
    let errors = |speed: &[f64]| {
        let mut e: Vec<f64> = (0..speed.len())
            .filter_map(|i| Some((slip(speed[i], omega[i])? - truth[i]).abs()))
            .collect();
        e.sort_by(f64::total_cmp);
        e[e.len() / 2]
    };
    let fused = errors(&loaded.log.vehicle_speed_m_s);
    let logged = errors(&sim.log.vehicle_speed_m_s);
    assert!(
        fused < 0.005 && fused < logged / 10.0,
        "{fused} against {logged}"
    );
}

/// The simulator's other scenarios log the speed at the log's own rate and on time: the
/// reader keeps it as measured.
#[test]
fn a_speed_on_time_is_kept_as_measured() {
    for name in ["paper-joint-braking", "split-mu-braking", "ice-braking"] {
        let (sim, config) = run(name);
        let loaded = log_from_table(&sim.to_table(), &[], name, &config).unwrap();
        let vx = loaded.signals.iter().find(|s| s.signal == "vx").unwrap();
        assert!(
            matches!(vx.origin, Origin::Measured { .. }),
            "{name}: {}",
            vx.origin
        );
    }
}
