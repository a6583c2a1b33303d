//! The sliding friction of locked wheels, from the vehicle's deceleration.
//!
//! Contract:
//! - A wheel braked at a slip ≥ [`LOCK_SLIP`] at a vehicle speed of at least the checks'
//!   minimum is locked ([`locked_wheels`]). Its logged torque is then the brake's, not what
//!   the tyre transmits, so its own wheel equation gives no tyre force. The vehicle's
//!   does: the locked wheels together transmit
//!   `F_L = M·a_x + drag − Σ_{j rolling} F_x,j`, each rolling wheel's force from its wheel
//!   equation `F_x,j = (ĝ·T_j − J·ω̇_j)/R − f_r·F_z,j` (ĝ the force balance's torque gain,
//!   [`crate::checks`]; the torque held over the interval, as there).
//! - The sliding friction is `μ_sliding = −F_L / Σ_{i locked} F_z,i` (positive when
//!   braking), the loads by load transfer ([`crate::load`]). Numerator and denominator are
//!   low-passed over the time constant it is built with (the force balance's,
//!   [`crate::checks::BALANCE_TIME_CONSTANT_S`]) from the sample at which the
//!   set of locked wheels last changed, and μ_sliding is given once that set has held for
//!   one time constant; otherwise `None`.
//! - It is what the road gives a tyre sliding at a slip near 1, which on every road is
//!   below μmax: it is reported as what it is, beside the held identification, never as
//!   μmax. With two or more wheels locked it is their joint value: the balance cannot
//!   split the force between them.
//! - A sample whose interval is not positive, or whose values are not finite, resets the
//!   filter and gives `None`.

use crate::config::Config;
use crate::load::WheelLoad;
use crate::wheel::Wheel;

/// A braked wheel at this slip or more is locked or near lock: past every road's s_op
/// (the table's largest is dry cobblestone's 0.4), where ABS would have released it.
pub const LOCK_SLIP: f64 = 0.6;

/// Which wheels are braked at a lock's slip, at a vehicle speed of at least
/// `min_speed_m_s`.
pub fn locked_wheels(
    vehicle_speed_m_s: f64,
    wheel_speed_rad_s: &[f64; 4],
    wheel_radius_m: f64,
    min_speed_m_s: f64,
) -> [bool; 4] {
    // (v − ω·R)/v ≥ LOCK_SLIP without the division, v being positive.
    let v = vehicle_speed_m_s;
    let rim_limit = (1.0 - LOCK_SLIP) * v;
    wheel_speed_rad_s.map(|w| v > 0.0 && v >= min_speed_m_s && w * wheel_radius_m <= rim_limit)
}

/// The filter's state while one set of wheels stays locked.
#[derive(Debug, Clone, Copy)]
struct Filtered {
    locked: [bool; 4],
    force_n: f64,
    load_n: f64,
    running_s: f64,
}

/// What the previous sample left for this interval: the wheel speeds and torques.
#[derive(Debug, Clone, Copy)]
pub struct IntervalStart {
    pub wheel_speed_rad_s: [f64; 4],
    pub wheel_torque_nm: [f64; 4],
}

/// What this sample says at the interval's end.
#[derive(Debug, Clone, Copy)]
pub struct IntervalEnd<'a> {
    pub vehicle_speed_m_s: f64,
    pub longitudinal_accel_m_s2: f64,
    pub wheel_speed_rad_s: &'a [f64; 4],
}

/// The sliding-friction state of one vehicle. Build it from a validated [`Config`].
#[derive(Debug, Clone)]
pub struct SlidingFriction {
    mass_kg: f64,
    drag_n_per_m2_s2: f64,
    wheel_radius_m: f64,
    wheel_inertia_kg_m2: f64,
    rolling_coeff: f64,
    loads: [WheelLoad; 4],
    time_constant_s: f64,
    filtered: Option<Filtered>,
}

impl SlidingFriction {
    pub fn new(config: &Config, drag_n_per_m2_s2: f64, time_constant_s: f64) -> Self {
        let v = &config.vehicle;
        Self {
            mass_kg: v.mass_kg,
            drag_n_per_m2_s2,
            wheel_radius_m: v.wheel_radius_m,
            wheel_inertia_kg_m2: v.wheel_inertia_kg_m2,
            rolling_coeff: v.rolling_resistance_coeff,
            loads: Wheel::ALL.map(|w| WheelLoad::new(v, w)),
            time_constant_s,
            filtered: None,
        }
    }

    /// μ_sliding at `sample`, with `locked` the wheels locked at it, over the interval `dt`
    /// from `start`, the torques scaled by `torque_gain`; see the module docs.
    pub fn push(
        &mut self,
        start: &IntervalStart,
        sample: &IntervalEnd<'_>,
        locked: [bool; 4],
        dt: f64,
        torque_gain: f64,
    ) -> Option<f64> {
        if !locked.contains(&true) || dt.is_nan() || dt <= 0.0 {
            self.filtered = None;
            return None;
        }
        let (force, load) = self.locked_force_and_load(start, sample, locked, dt, torque_gain);
        if !(force.is_finite() && load.is_finite()) {
            self.filtered = None;
            return None;
        }
        let alpha = dt / (self.time_constant_s + dt);
        let f = match &mut self.filtered {
            Some(f) if f.locked == locked => {
                f.force_n += alpha * (force - f.force_n);
                f.load_n += alpha * (load - f.load_n);
                f.running_s += dt;
                *f
            }
            other => *other.insert(Filtered {
                locked,
                force_n: force,
                load_n: load,
                running_s: 0.0,
            }),
        };
        (f.running_s >= self.time_constant_s && f.load_n > 0.0).then(|| -f.force_n / f.load_n)
    }

    /// The force the locked wheels transmit together, `F_L`, and their normal load \[N\].
    fn locked_force_and_load(
        &self,
        start: &IntervalStart,
        sample: &IntervalEnd<'_>,
        locked: [bool; 4],
        dt: f64,
        torque_gain: f64,
    ) -> (f64, f64) {
        let v = sample.vehicle_speed_m_s;
        let a_x = sample.longitudinal_accel_m_s2;
        let r = self.wheel_radius_m;
        let mut force = self.mass_kg * a_x + self.drag_n_per_m2_s2 * v * v.abs();
        let mut load = 0.0;
        for (w, (wheel_load, is_locked)) in self.loads.iter().zip(locked).enumerate() {
            let fz = wheel_load.at(a_x);
            if is_locked {
                load += fz;
                continue;
            }
            let omega = sample.wheel_speed_rad_s[w];
            let omega_dot = (omega - start.wheel_speed_rad_s[w]) / dt;
            let rolling = self.rolling_coeff * fz.max(0.0) * omega.signum();
            let torque = torque_gain * start.wheel_torque_nm[w];
            force -= (torque - self.wheel_inertia_kg_m2 * omega_dot) / r - rolling;
        }
        (force, load)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::GRAVITY_M_S2;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// A stop at `decel_g` for 1 s at 1 kHz from 20 m/s, the wheels in `locked` at a slip
    /// of 0.9 and still, the others rolling at a slip of 0.05 with the torque that gives
    /// each `rolling_mu` by hand: `T = R·(−μ·F_z + f_r·F_z) + J·ω̇`.
    fn stop(config: &Config, decel_g: f64, locked: [bool; 4], rolling_mu: f64) -> Vec<Option<f64>> {
        let v = &config.vehicle;
        let drag = 0.5 * 1.2 * v.drag_area_m2;
        let mut sliding = SlidingFriction::new(config, drag, 0.1);
        let a = -decel_g * GRAVITY_M_S2;
        let dt = 1e-3;
        let wheel = |t: f64, w: usize| {
            let speed = 20.0 + a * t;
            let slip = if locked[w] { 0.9 } else { 0.05 };
            (1.0 - slip) * speed / v.wheel_radius_m
        };
        let torque = |t: f64, w: usize| {
            let fz = WheelLoad::new(v, Wheel::ALL[w]).at(a);
            let omega_dot = (wheel(t + dt, w) - wheel(t, w)) / dt;
            if locked[w] {
                -3000.0 // the brake's capacity, not the tyre's
            } else {
                v.wheel_radius_m * (-rolling_mu * fz + v.rolling_resistance_coeff * fz)
                    + v.wheel_inertia_kg_m2 * omega_dot
            }
        };
        (1..1000)
            .map(|i| {
                let (t0, t) = ((i - 1) as f64 * dt, i as f64 * dt);
                let start = IntervalStart {
                    wheel_speed_rad_s: std::array::from_fn(|w| wheel(t0, w)),
                    wheel_torque_nm: std::array::from_fn(|w| torque(t0, w)),
                };
                let speeds = std::array::from_fn(|w| wheel(t, w));
                let end = IntervalEnd {
                    vehicle_speed_m_s: 20.0 + a * t,
                    longitudinal_accel_m_s2: a,
                    wheel_speed_rad_s: &speeds,
                };
                sliding.push(&start, &end, locked, dt, 1.0)
            })
            .collect()
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn four_locked_wheels_slide_at_the_deceleration_less_the_drag() {
        // All four locked: μ = (M·|a_x| − drag) / (M·g), by hand at the last sample.
        let config = Config::default();
        let v = &config.vehicle;
        let mu = stop(&config, 0.5, [true; 4], 0.0);
        assert!(
            mu[..99].iter().all(Option::is_none),
            "given before it settled"
        );
        let speed = 20.0 - 0.5 * GRAVITY_M_S2 * 0.999;
        let drag = 0.5 * 1.2 * v.drag_area_m2 * speed * speed;
        // The four static loads sum to the weight, whatever a_x.
        let expected = (v.mass_kg * 0.5 * GRAVITY_M_S2 - drag) / (v.mass_kg * GRAVITY_M_S2);
        let last = mu[998].unwrap();
        // The low-pass lags the drag's fall by its 0.1 s: ρ·C_dA·v·|a_x|·0.1 s ≈ 6 N of
        // the weight's 15 kN, 4e-4.
        assert!((last - expected).abs() < 1e-3, "{last} against {expected}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn two_locked_wheels_carry_what_the_rolling_ones_do_not() {
        // The rears locked at 0.7 g, the fronts rolling at μ 0.6 each: the rears carry
        // M·a_x − 2·(−0.6·F_z,f), against the rear loads, by hand. Without drag every
        // term is constant, so the low-pass holds it to rounding.
        let mut config = Config::default();
        config.vehicle.drag_area_m2 = 0.0;
        let v = &config.vehicle;
        let a = -0.7 * GRAVITY_M_S2;
        let mu = stop(&config, 0.7, [false, false, true, true], 0.6);
        let front = WheelLoad::new(v, Wheel::FrontLeft).at(a);
        let rear = WheelLoad::new(v, Wheel::RearLeft).at(a);
        let rears_force = v.mass_kg * a + 2.0 * 0.6 * front;
        let expected = -rears_force / (2.0 * rear);
        let last = mu[998].unwrap();
        assert!((last - expected).abs() < 1e-9, "{last} against {expected}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn no_lock_gives_none_and_a_new_lock_starts_over() {
        let config = Config::default();
        assert!(stop(&config, 0.5, [false; 4], 0.5)
            .iter()
            .all(Option::is_none));
        let mut sliding = SlidingFriction::new(&config, 0.0, 0.1);
        let start = IntervalStart {
            wheel_speed_rad_s: [10.0; 4],
            wheel_torque_nm: [-500.0; 4],
        };
        let sample = IntervalEnd {
            vehicle_speed_m_s: 20.0,
            longitudinal_accel_m_s2: -5.0,
            wheel_speed_rad_s: &[10.0; 4],
        };
        let one = [true, false, false, false];
        let given: Vec<bool> = (0..300)
            .map(|i| {
                let locked = if i < 150 {
                    one
                } else {
                    [true, true, false, false]
                };
                sliding.push(&start, &sample, locked, 1e-3, 1.0).is_some()
            })
            .collect();
        // Given after 0.1 s of each set, not before.
        assert!(!given[99] && given[100] && given[149]);
        assert!(!given[150] && !given[249] && given[250]);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn locked_wheels_by_slip_and_speed() {
        let r = 0.3;
        let speeds = [20.0 / r, 0.35 * 20.0 / r, 0.45 * 20.0 / r, 0.0];
        assert_eq!(
            locked_wheels(20.0, &speeds, r, 1.0),
            [false, true, false, true]
        );
        assert_eq!(locked_wheels(0.5, &[0.0; 4], r, 1.0), [false; 4]);
    }
}
