//! The vehicle-level plausibility checks: what no single wheel can see.
//!
//! Contract:
//! - [`VehicleChecks::push`] takes one log sample for the whole vehicle and returns the
//!   flags of [`SampleFlags::VEHICLE`] that hold for all four wheels at that sample. It
//!   is a pure state machine over the samples, so every path through the estimator (the
//!   streaming one, the batch loops, a wheel alone in a Web Worker) computes the same
//!   flags from the same log: [`vehicle_verdicts`] is it over a whole log.
//! - **Force balance** (`force_balance`): with each wheel's tyre force from its wheel
//!   equation, `Fx_i = (T_i − J·ω̇_i − f_r·F_z,i·R)/R` (the torque over the interval, as
//!   the RLS takes it), the sum over the four wheels must equal `M·a_x + ½ρ·C_dA·v²`
//!   (the accelerometer's specific force includes the grade). Both sides are low-passed
//!   over [`BALANCE_TIME_CONSTANT_S`]; the check flags where they differ by more than
//!   `force_balance_tolerance` × |M·a_x + drag| + [`BALANCE_FLOOR_G`]·M·g, once the
//!   filter has run for one time constant and above [`CHECKS_MIN_SPEED_M_S`]. This is what a torque gain error
//!   (brake pad friction, a wrong engine torque signal), a wrong mass or a wrong wheel
//!   radius breaks.
//! - **Torque gain** (`torque_scaled`): the ratio ĝ that makes the two sides agree,
//!   `M·a_x + drag + J·Σω̇/R + rolling ≈ ĝ·ΣT/R`, is fitted by least squares with
//!   forgetting over [`GAIN_TIME_CONSTANT_S`], for braking and for traction apart (brake
//!   pads and an engine-torque map are wrong apart), from the samples with |ΣT/R| above
//!   [`GAIN_MIN_FORCE_G`]·M·g and no wheel locked. Once [`GAIN_MIN_EXCITATION_S`] of such
//!   samples are in, the wheels' torques are scaled by it ([`VehicleVerdict::torque_gain`])
//!   and the balance is checked on the scaled torques; a gain more than
//!   `force_balance_tolerance` from 1 is flagged `torque_scaled`. A wrong mass or radius
//!   scale the same way, and μ computed with the scaled torque does not depend on the
//!   mass (both Fx and Fz scale with it). What the gain cannot explain (it changing
//!   faster than it is fitted, a wheel locked) stays `force_balance`.
//! - **Stale vehicle speed** (`stale_input`): the logged speed has not changed while the
//!   measured acceleration says it should have moved by more than [`STALE_SPEED_M_S`]
//!   (a frozen signal, or a slow sensor held between its updates); and, from an update
//!   that came after such a hold until one that comes sooner, every sample: a slow speed
//!   (a 10 Hz GNSS) is late as well, by up to its period, which the slip cannot bear.
//! - **Low rate** (`low_rate`): the sample interval is above T / [`MIN_WINDOW_SAMPLES`],
//!   so the recognition window holds too few samples to compare roads.
//! - **Sliding friction**: while a wheel is locked, [`crate::sliding`]'s μ_sliding of the
//!   locked wheels, from the vehicle's deceleration and the rolling wheels' forces
//!   ([`VehicleVerdict::sliding_mu`]).
//! - A sample with a value that is not finite or not plausible ([`SignalLimits`]), or a
//!   time not after the last, changes no state and raises none of these flags (the
//!   wheels flag it themselves).

use crate::config::Config;
use crate::estimator::VehicleVerdict;
use crate::flags::SampleFlags;
use crate::limits::SignalLimits;
use crate::load::GRAVITY_M_S2;
use crate::log::{Log, VehicleSample};
use crate::numeric::Decay;
use crate::sliding::{locked_wheels, IntervalEnd, IntervalStart, SlidingFriction};

/// The force balance's low-pass time constant \[s\]: long enough to average the ABS
/// cycles' wheel accelerations, short enough to follow a stop.
pub const BALANCE_TIME_CONSTANT_S: f64 = 0.1;
/// The force balance's absolute tolerance, in g of the vehicle's weight.
pub const BALANCE_FLOOR_G: f64 = 0.02;
/// The torque gain's forgetting time constant \[s\].
pub const GAIN_TIME_CONSTANT_S: f64 = 2.0;
/// The least |ΣT/R| a sample needs to enter the gain's fit, in g of the weight.
pub const GAIN_MIN_FORCE_G: f64 = 0.15;
/// The gain is used once this long of samples has entered its fit \[s\].
pub const GAIN_MIN_EXCITATION_S: f64 = 0.3;
/// A held speed is stale once the acceleration says it should have moved this much.
pub const STALE_SPEED_M_S: f64 = 0.2;
/// The checks run above this speed, or `min_speed_m_s` if lower: they need no slip, so
/// they see a wrong torque in a parking-lot creep too.
pub const CHECKS_MIN_SPEED_M_S: f64 = 1.0;
/// The fewest samples a recognition window must hold.
pub const MIN_WINDOW_SAMPLES: f64 = 10.0;
/// Air density for the drag force [kg/m³].
const AIR_DENSITY_KG_M3: f64 = 1.2;

#[derive(Debug, Clone, Copy)]
struct Previous {
    time_s: f64,
    interval: IntervalStart,
}

/// The force balance's filtered sides \[N\], and how long it has run \[s\]: the torques'
/// force ΣT/R, what the torques must give (`M·a_x + drag + J·Σω̇/R + rolling`).
#[derive(Debug, Clone, Copy, Default)]
struct Balance {
    torque_n: f64,
    needed_n: f64,
    running_s: f64,
}

/// One torque gain's least-squares sums with forgetting: `Σ u·z`, `Σ u²` (weighted by
/// the interval) and the time of samples in the fit.
#[derive(Debug, Clone, Copy, Default)]
struct GainFit {
    uz: f64,
    uu: f64,
    excitation_s: f64,
    decay: Decay,
}

impl GainFit {
    fn add(&mut self, u: f64, z: f64, dt: f64) {
        let keep = self.decay.at(dt, GAIN_TIME_CONSTANT_S);
        self.uz = keep * self.uz + u * z * dt;
        self.uu = keep * self.uu + u * u * dt;
        self.excitation_s = keep * self.excitation_s + dt;
    }

    /// The gain, once enough samples are in.
    fn gain(&self) -> Option<f64> {
        (self.excitation_s >= GAIN_MIN_EXCITATION_S && self.uu > 0.0).then(|| self.uz / self.uu)
    }
}

/// The vehicle-level checks' state. Build it from a validated [`Config`].
#[derive(Debug, Clone)]
pub struct VehicleChecks {
    mass_kg: f64,
    drag_n_per_m2_s2: f64,
    wheel_radius_m: f64,
    wheel_inertia_kg_m2: f64,
    /// f_r·M·g: the four wheels' rolling resistance together \[N\].
    rolling_n: f64,
    tolerance: f64,
    floor_n: f64,
    min_speed_m_s: f64,
    max_interval_s: f64,
    limits: SignalLimits,
    previous: Option<Previous>,
    balance: Option<Balance>,
    /// The braking and the traction torque gains.
    braking_gain: GainFit,
    traction_gain: GainFit,
    /// The speed last logged, and the speed change the acceleration implies since.
    held_speed_m_s: f64,
    implied_change_m_s: f64,
    /// Whether the speed's last update came after a stale hold.
    slow_speed: bool,
    sliding: SlidingFriction,
}

impl VehicleChecks {
    pub fn new(config: &Config) -> Self {
        let v = &config.vehicle;
        let p = &config.estimator;
        let drag_n_per_m2_s2 = 0.5 * AIR_DENSITY_KG_M3 * v.drag_area_m2;
        Self {
            mass_kg: v.mass_kg,
            drag_n_per_m2_s2,
            wheel_radius_m: v.wheel_radius_m,
            wheel_inertia_kg_m2: v.wheel_inertia_kg_m2,
            rolling_n: v.rolling_resistance_coeff * v.mass_kg * GRAVITY_M_S2,
            tolerance: p.force_balance_tolerance,
            floor_n: BALANCE_FLOOR_G * v.mass_kg * GRAVITY_M_S2,
            min_speed_m_s: p.min_speed_m_s.min(CHECKS_MIN_SPEED_M_S),
            max_interval_s: p.window_s / MIN_WINDOW_SAMPLES,
            limits: SignalLimits::new(config),
            previous: None,
            balance: None,
            braking_gain: GainFit::default(),
            traction_gain: GainFit::default(),
            held_speed_m_s: f64::NAN,
            implied_change_m_s: 0.0,
            slow_speed: false,
            sliding: SlidingFriction::new(config, drag_n_per_m2_s2, BALANCE_TIME_CONSTANT_S),
        }
    }

    /// The verdict at `sample`; see the module docs.
    pub fn push(&mut self, sample: &VehicleSample) -> VehicleVerdict {
        let usable =
            self.plausible(sample) && self.previous.is_none_or(|p| sample.time_s > p.time_s);
        if !usable {
            return VehicleVerdict::NONE;
        }
        let mut flags = SampleFlags::empty();
        let mut torque_gain = 1.0;
        let mut sliding_mu = None;
        let locked = self.locked(sample);
        if let Some(prev) = self.previous {
            let dt = sample.time_s - prev.time_s;
            if dt > self.max_interval_s {
                flags |= SampleFlags::LOW_RATE;
            }
            if self.speed_is_stale(sample, dt) {
                flags |= SampleFlags::STALE_INPUT;
            }
            if self.tolerance > 0.0 {
                let a_wheel_locked = locked.contains(&true);
                let (balanced, gain) = self.balance(&prev, sample, dt, a_wheel_locked);
                torque_gain = gain;
                if !balanced {
                    flags |= SampleFlags::FORCE_BALANCE;
                }
                if (gain - 1.0).abs() > self.tolerance {
                    flags |= SampleFlags::TORQUE_SCALED;
                }
            }
            let end = IntervalEnd {
                vehicle_speed_m_s: sample.vehicle_speed_m_s,
                longitudinal_accel_m_s2: sample.longitudinal_accel_m_s2,
                wheel_speed_rad_s: &sample.wheel_speed_rad_s,
            };
            sliding_mu = (self.sliding).push(&prev.interval, &end, locked, dt, torque_gain);
        }
        self.previous = Some(Previous {
            time_s: sample.time_s,
            interval: IntervalStart {
                wheel_speed_rad_s: sample.wheel_speed_rad_s,
                wheel_torque_nm: sample.wheel_torque_nm,
            },
        });
        VehicleVerdict {
            flags,
            torque_gain,
            sliding_mu,
        }
    }

    /// Whether every value of `sample` is finite and plausible.
    fn plausible(&self, sample: &VehicleSample) -> bool {
        sample.time_s.is_finite()
            && (0..4).all(|w| {
                self.limits.plausible([
                    sample.vehicle_speed_m_s,
                    sample.longitudinal_accel_m_s2,
                    sample.wheel_speed_rad_s[w],
                    sample.wheel_torque_nm[w],
                ])
            })
    }

    /// Whether the logged speed is held while the acceleration says it moved.
    fn speed_is_stale(&mut self, sample: &VehicleSample, dt: f64) -> bool {
        let moving = sample.vehicle_speed_m_s >= self.min_speed_m_s;
        if sample.vehicle_speed_m_s != self.held_speed_m_s {
            self.slow_speed = self.implied_change_m_s.abs() > STALE_SPEED_M_S;
            self.held_speed_m_s = sample.vehicle_speed_m_s;
            self.implied_change_m_s = 0.0;
            return moving && self.slow_speed;
        }
        self.implied_change_m_s += sample.longitudinal_accel_m_s2 * dt;
        moving && (self.slow_speed || self.implied_change_m_s.abs() > STALE_SPEED_M_S)
    }

    /// The interval's torque force ΣT/R, and what the torques must give for the balance:
    /// `M·a_x + drag + J·Σω̇/R + rolling` \[N\].
    fn sides(&self, prev: &Previous, sample: &VehicleSample, dt: f64) -> (f64, f64) {
        let torque: f64 = prev.interval.wheel_torque_nm.iter().sum();
        let speed_change: f64 = sample
            .wheel_speed_rad_s
            .iter()
            .zip(&prev.interval.wheel_speed_rad_s)
            .map(|(now, before)| now - before)
            .sum();
        let v = sample.vehicle_speed_m_s;
        let r = self.wheel_radius_m;
        let needed = self.mass_kg * sample.longitudinal_accel_m_s2
            + self.drag_n_per_m2_s2 * v * v.abs()
            + self.wheel_inertia_kg_m2 * speed_change / dt / r
            + self.rolling_n * v.signum();
        (torque / r, needed)
    }

    /// The wheels braked at a lock's slip.
    fn locked(&self, sample: &VehicleSample) -> [bool; 4] {
        locked_wheels(
            sample.vehicle_speed_m_s,
            &sample.wheel_speed_rad_s,
            self.wheel_radius_m,
            self.min_speed_m_s,
        )
    }

    /// Updates the filtered balance and the gains: whether the balance holds with the
    /// gain in force, and that gain. With `a_wheel_locked` the sample stays out of the
    /// gains' fits.
    fn balance(
        &mut self,
        prev: &Previous,
        sample: &VehicleSample,
        dt: f64,
        a_wheel_locked: bool,
    ) -> (bool, f64) {
        let (torque, needed) = self.sides(prev, sample, dt);
        let alpha = dt / (BALANCE_TIME_CONSTANT_S + dt);
        let b = self.balance.get_or_insert(Balance {
            torque_n: torque,
            needed_n: needed,
            running_s: 0.0,
        });
        b.torque_n += alpha * (torque - b.torque_n);
        b.needed_n += alpha * (needed - b.needed_n);
        b.running_s += dt;
        let (u, z, settled) = (
            b.torque_n,
            b.needed_n,
            b.running_s >= BALANCE_TIME_CONSTANT_S,
        );
        let moving = sample.vehicle_speed_m_s >= self.min_speed_m_s;
        let weight = self.mass_kg * GRAVITY_M_S2;
        let fits = settled && moving && u.abs() >= GAIN_MIN_FORCE_G * weight && !a_wheel_locked;
        let fit = if u < 0.0 {
            &mut self.braking_gain
        } else {
            &mut self.traction_gain
        };
        if fits {
            fit.add(u, z, dt);
        }
        let gain = fit.gain().filter(|g| *g > 0.0).unwrap_or(1.0);
        let allowed = self.tolerance * z.abs() + self.floor_n;
        (!settled || !moving || (gain * u - z).abs() <= allowed, gain)
    }
}

/// [`VehicleChecks`] over a whole log: one verdict per sample.
pub fn vehicle_verdicts(log: &Log, config: &Config) -> Vec<VehicleVerdict> {
    checked(log, config).0
}

/// [`vehicle_verdicts`], and the checks' state after the log's last sample.
pub(crate) fn checked(log: &Log, config: &Config) -> (Vec<VehicleVerdict>, VehicleChecks) {
    let mut checks = VehicleChecks::new(config);
    let flags = (0..log.len())
        .filter_map(|i| log.sample(i))
        .map(|s| checks.push(&s))
        .collect();
    (flags, checks)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// A car braking at a constant 0.6 g on four equal wheels at a constant slip: the
    /// torque that balances it by hand is T = R·(M·a_x + drag)/4 + J·ω̇ + f_r·(M·g/4)·R.
    fn steady_braking(torque_gain: f64, rate_hz: f64, speed_every: usize) -> Vec<SampleFlags> {
        steady_braking_gains(torque_gain, rate_hz, speed_every).0
    }

    /// [`steady_braking`]'s flags, and the torque gain at each sample.
    fn steady_braking_gains(
        torque_gain: f64,
        rate_hz: f64,
        speed_every: usize,
    ) -> (Vec<SampleFlags>, Vec<f64>) {
        let mut gains = Vec::new();
        let config = Config::default();
        let v = &config.vehicle;
        let a = -0.6 * GRAVITY_M_S2;
        let mut checks = VehicleChecks::new(&config);
        let dt = 1.0 / rate_hz;
        let mut held = 30.0;
        let flags = (0..(2.0 * rate_hz) as usize)
            .map(|i| {
                let t = i as f64 * dt;
                let speed = 30.0 + a * t;
                if i % speed_every == 0 {
                    held = speed;
                }
                let omega = 0.9 * speed / v.wheel_radius_m;
                let omega_dot = 0.9 * a / v.wheel_radius_m;
                let drag = 0.5 * 1.2 * v.drag_area_m2 * speed * speed;
                let rolling = v.rolling_resistance_coeff * v.mass_kg * GRAVITY_M_S2 / 4.0;
                let torque = v.wheel_radius_m * ((v.mass_kg * a + drag) / 4.0 + rolling)
                    + v.wheel_inertia_kg_m2 * omega_dot;
                let verdict = checks.push(&VehicleSample {
                    time_s: t,
                    vehicle_speed_m_s: held,
                    longitudinal_accel_m_s2: a,
                    wheel_speed_rad_s: [omega; 4],
                    wheel_torque_nm: [torque * torque_gain; 4],
                });
                gains.push(verdict.torque_gain);
                verdict.flags
            })
            .collect();
        (flags, gains)
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_consistent_stop_passes_and_a_torque_gain_error_is_flagged() {
        let count = |flags: &[SampleFlags], f| flags.iter().filter(|x| x.contains(f)).count();
        let honest = steady_braking(1.0, 1000.0, 1);
        assert_eq!(count(&honest, SampleFlags::FORCE_BALANCE), 0);
        // 15 % too much torque: 0.15 × (M·a_x + drag + rolling + the wheels' J·ω̇/R)
        // ≈ 1040–1080 N off, against 0.1·|M·a_x + drag| + 0.02·M·g ≈ 930–950 N allowed.
        // Both sides start from the first sample, so it is flagged from one time constant
        // (0.1 s) until the gain's fit holds 0.3 s of samples: with forgetting over τ = 2 s
        // that takes −τ·ln(1 − 0.3/τ) = 0.325 s, so until 0.425 s. From then on the
        // torques are scaled by the fitted gain, 1/1.15, and flagged `torque_scaled`.
        let (high, gains) = steady_braking_gains(1.15, 1000.0, 1);
        let unbalanced = count(&high, SampleFlags::FORCE_BALANCE);
        assert!((323..=327).contains(&unbalanced), "{unbalanced}");
        assert!(!high[99].contains(SampleFlags::FORCE_BALANCE));
        assert_eq!(
            count(&high, SampleFlags::TORQUE_SCALED),
            2000 - 100 - unbalanced
        );
        assert_eq!(gains[400], 1.0);
        // The fit finds 1/1.15 to what the interval's held torque leaves: the torque is the
        // interval's start's, the drag its end's (0.3 N apart in 7000): 1e-4 of it.
        let last = gains[1999];
        assert!((last - 1.0 / 1.15).abs() < 1e-4, "{last}");
        // 5 % is within the tolerance.
        let low = steady_braking(1.05, 1000.0, 1);
        assert_eq!(count(&low, SampleFlags::FORCE_BALANCE), 0);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_10_hz_speed_is_stale_between_its_updates_and_100_hz_is_not() {
        let count = |flags: &[SampleFlags], f| flags.iter().filter(|x| x.contains(f)).count();
        // 0.6 g moves the speed 0.2 m/s in 34 ms: the first 100 ms hold is stale for its
        // last 66 ms, and every sample after it, the updates being as slow (and as late).
        let ten_hz = steady_braking(1.0, 1000.0, 100);
        let stale = count(&ten_hz, SampleFlags::STALE_INPUT);
        assert!((2000 - 35..=2000 - 33).contains(&stale), "{stale}");
        // A 10 ms hold moves it 0.06 m/s: never stale.
        assert_eq!(
            count(&steady_braking(1.0, 1000.0, 10), SampleFlags::STALE_INPUT),
            0
        );
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_log_too_slow_for_the_window_is_flagged() {
        // T = 0.2 s needs ≥ 10 samples: 50 Hz is the slowest rate that passes.
        let count = |rate| {
            steady_braking(1.0, rate, 1)
                .iter()
                .filter(|f| f.contains(SampleFlags::LOW_RATE))
                .count()
        };
        assert_eq!(count(100.0), 0);
        assert_eq!(count(50.0 * 1.001), 0);
        assert_eq!(count(40.0), 79);
    }
}
