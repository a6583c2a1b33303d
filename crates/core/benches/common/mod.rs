//! The benchmark log, shared by the native (criterion) and the wasm (headless Chromium)
//! benchmarks so that their figures are comparable.

use roadid_core::load::normal_load;
use roadid_core::{
    identify_log, identify_wheels, paper_road_table, Config, Log, VehicleSample, Wheel,
};

/// A 10-minute log at 1 kHz: 2.4 M wheel-samples.
pub const LOG_SECONDS: f64 = 600.0;
pub const LOG_RATE_HZ: f64 = 1000.0;

/// A deterministic braking log on wet asphalt, with no simulator dependency: the slip
/// oscillates as under ABS (0.02–0.14), and each wheel's torque is what the single-wheel
/// model (Eq. 4) needs for wet asphalt's μ at that slip under that axle's load; a_x is
/// what those forces and the drag give the car, so the log passes the force balance. The
/// default configuration identifies it (wet asphalt at all but the first samples), so the
/// benchmark times the identification updates too, not only the window.
pub fn synthetic_log(seconds: f64, rate_hz: f64) -> Log {
    let n = (seconds * rate_hz) as usize;
    let config = Config::default();
    let vehicle = &config.vehicle;
    let (r, inertia) = (vehicle.wheel_radius_m, vehicle.wheel_inertia_kg_m2);
    let Some(road) = paper_road_table()
        .into_iter()
        .find(|r| r.name == "wet asphalt")
    else {
        return Log::default();
    };
    let dt = 1.0 / rate_hz;
    let state = |k: usize| {
        let t = k as f64 * dt;
        let v = 30.0 + 5.0 * (t * 0.01).sin();
        let slip = 0.08 + 0.06 * (t * 10.0).sin();
        (t, v, slip, (1.0 - slip) * v / r)
    };
    let mut log = Log::default();
    for k in 0..n {
        let (t, v, slip, omega) = state(k);
        let omega_next = state(k + 1).3;
        let drag = 0.5 * 1.2 * vehicle.drag_area_m2 * v * v;
        let ax = -road.mu(slip) * 9.80665 - drag / vehicle.mass_kg;
        let loads = normal_load(vehicle, ax);
        // J·ω̇ = T − T_f − R·Fx, with Fx = −μ(s)·Fz in braking.
        let torque = |w: Wheel| {
            let fz = loads.of(w);
            let rolling = vehicle.rolling_resistance_coeff * fz * r;
            inertia * (omega_next - omega) / dt + rolling - r * road.mu(slip) * fz
        };
        log.push(&VehicleSample {
            time_s: t,
            vehicle_speed_m_s: v,
            longitudinal_accel_m_s2: ax,
            wheel_speed_rad_s: [omega; 4],
            wheel_torque_nm: Wheel::ALL.map(torque),
        });
    }
    log
}

/// Refuses a benchmark log that the default configuration would not identify: its
/// figures would then leave out the identification updates.
pub fn assert_identifies(log: &Log, config: &Config) {
    let identified = count_identified(log, config);
    assert!(
        identified as f64 >= 0.99 * (4 * log.len()) as f64,
        "the benchmark log identifies only {identified} of {} wheel-samples",
        4 * log.len()
    );
}

/// The full pipeline over `log` (`identify_log`); returns how many wheel-samples carry
/// an identification.
pub fn count_identified(log: &Log, config: &Config) -> usize {
    let mut identified = 0usize;
    identify_log(log, config, |_, e| {
        identified += e.iter().filter(|w| w.identification.is_some()).count()
    })
    .ok();
    identified
}

/// A counter alone on its cache lines, so that wheels counting side by side on two
/// threads do not write to one line.
#[derive(Default)]
#[repr(align(128))]
pub struct Counter(usize);

/// The same count from `identify_wheels` on `threads` threads, one counter per wheel.
#[allow(dead_code)] // the wasm benchmark has no threads to compare
pub fn count_identified_by_wheel(threads: usize, log: &Log, config: &Config) -> usize {
    let mut counts: [Counter; 4] = Default::default();
    let sinks = counts.each_mut().map(|n| {
        move |_: usize, e: &roadid_core::WheelEstimate| {
            n.0 += usize::from(e.identification.is_some())
        }
    });
    identify_wheels(threads, log, config, sinks).ok();
    counts.iter().map(|n| n.0).sum()
}
