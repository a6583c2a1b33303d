//! Normal load from static distribution plus longitudinal load transfer.
//!
//! Contract (the physics, not the paper's misprinted Eqs. 10–11):
//! - Per wheel, front: `Fz_f = M·(g·l_r − a_x·h) / (2·l)`;
//!   rear: `Fz_r = M·(g·l_f + a_x·h) / (2·l)`.
//!   The static share of an axle is set by the distance to the *other* axle, and
//!   under braking (`a_x < 0`) the front gains load and the rear loses the same amount.
//!   The paper prints `l_f` in the front equation, `l_r` in the rear one, and the
//!   same sign of transfer on both axles, which would not conserve `M·g`.
//! - The two axles always sum to `M·g` (two wheels each), whatever `a_x`.
//! - The load is not clamped: a negative value (a lifted wheel) is returned as is;
//!   the estimator treats loads below a floor as "no μ".

pub use crate::bounds::GRAVITY_M_S2;
use crate::config::VehicleParams;
use crate::wheel::Wheel;

/// Normal load on one wheel of each axle \[N\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleLoads {
    pub front_n: f64,
    pub rear_n: f64,
}

impl AxleLoads {
    /// The load on `wheel`: its axle's share.
    pub fn of(&self, wheel: Wheel) -> f64 {
        if wheel.is_front() {
            self.front_n
        } else {
            self.rear_n
        }
    }
}

/// One wheel's normal load as a straight line in `a_x`: [`normal_load`]'s formula with its
/// divisions done once, for the estimator's per-sample loop. It agrees with
/// [`normal_load`] to rounding (a test checks it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelLoad {
    /// The load at rest \[N\].
    pub static_n: f64,
    /// The load gained per m/s² of `a_x` [N·s²/m]: negative at the front.
    pub transfer_n_per_m_s2: f64,
}

impl WheelLoad {
    pub fn new(vehicle: &VehicleParams, wheel: Wheel) -> Self {
        let m = vehicle.mass_kg;
        let two_l = 2.0 * vehicle.wheelbase_m;
        let transfer = m * vehicle.cg_height_m / two_l;
        if wheel.is_front() {
            Self {
                static_n: m * GRAVITY_M_S2 * vehicle.cg_to_rear_axle_m / two_l,
                transfer_n_per_m_s2: -transfer,
            }
        } else {
            Self {
                static_n: m * GRAVITY_M_S2 * vehicle.cg_to_front_axle_m / two_l,
                transfer_n_per_m_s2: transfer,
            }
        }
    }

    /// Fz at a longitudinal acceleration `a_x` \[N\].
    #[inline]
    pub fn at(&self, longitudinal_accel_m_s2: f64) -> f64 {
        self.static_n + self.transfer_n_per_m_s2 * longitudinal_accel_m_s2
    }
}

/// Normal loads for a longitudinal acceleration `a_x` (positive forwards).
pub fn normal_load(vehicle: &VehicleParams, longitudinal_accel_m_s2: f64) -> AxleLoads {
    let m = vehicle.mass_kg;
    let l = vehicle.wheelbase_m;
    let transfer = m * longitudinal_accel_m_s2 * vehicle.cg_height_m / (2.0 * l);
    AxleLoads {
        front_n: m * GRAVITY_M_S2 * vehicle.cg_to_rear_axle_m / (2.0 * l) - transfer,
        rear_n: m * GRAVITY_M_S2 * vehicle.cg_to_front_axle_m / (2.0 * l) + transfer,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    fn vehicle() -> VehicleParams {
        VehicleParams {
            mass_kg: 1200.0,
            wheelbase_m: 2.5,
            cg_to_front_axle_m: 1.0,
            cg_to_rear_axle_m: 1.5,
            cg_height_m: 0.5,
            ..VehicleParams::default()
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn braking_at_0_8_g_by_hand() {
        // Static: front wheel 1200·9.80665·1.5/5 = 3530.394 N, rear 1200·9.80665·1.0/5 = 2353.596 N.
        // a_x = −0.8 g = −7.84532 m/s²: transfer 1200·7.84532·0.5/5 = 941.4384 N per wheel.
        let loads = normal_load(&vehicle(), -0.8 * GRAVITY_M_S2);
        assert!(
            (loads.front_n - (3530.394 + 941.4384)).abs() < 1e-3,
            "{loads:?}"
        );
        assert!(
            (loads.rear_n - (2353.596 - 941.4384)).abs() < 1e-3,
            "{loads:?}"
        );
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn static_split_follows_cg_position() {
        let loads = normal_load(&vehicle(), 0.0);
        assert!((loads.front_n / loads.rear_n - 1.5).abs() < 1e-12);
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        #[test]
        fn total_load_is_conserved(ax in -15.0f64..15.0) {
            let v = vehicle();
            let loads = normal_load(&v, ax);
            let total = 2.0 * (loads.front_n + loads.rear_n);
            proptest::prop_assert!((total - v.mass_kg * GRAVITY_M_S2).abs() < 1e-6);
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_per_wheel_line_is_normal_load_to_rounding() {
        let v = vehicle();
        for wheel in Wheel::ALL {
            let line = WheelLoad::new(&v, wheel);
            for i in -12..=12 {
                let ax = i as f64;
                let want = normal_load(&v, ax).of(wheel);
                // Both round a few times on loads of a few kN: 1e-12 N is far above that.
                assert!(
                    (line.at(ax) - want).abs() < 1e-12 * want.abs().max(1.0),
                    "{wheel:?} a_x = {ax}"
                );
            }
        }
    }
}
