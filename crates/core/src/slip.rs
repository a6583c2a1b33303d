//! Slip ratio, Eqs. (1)–(2).
//!
//! Contract:
//! - The mode is decided per sample, by kinematics: the wheel's rim speed ωR above
//!   the vehicle speed Vx is traction, Eq. (1) `s = (ωR − Vx)/(ωR)`; below it is
//!   braking, Eq. (2) `s = (Vx − ωR)/Vx`. So slip is ≥ 0 in both modes, as in the paper.
//! - Slip is clamped to [0, 1] (a wheel turning backwards under braking gives 1).
//! - Below `min_speed_m_s` (or with a non-finite input) there is no slip: `None`.
//!   Both denominators are then ≥ `min_speed_m_s` > 0, so nothing divides by zero.

/// Which of Eqs. (1)–(2) applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlipMode {
    Traction,
    Braking,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slip {
    pub ratio: f64,
    pub mode: SlipMode,
}

/// Slip ratio of one wheel; `None` below `min_speed_m_s` or on non-finite input.
pub fn slip_ratio(
    wheel_speed_rad_s: f64,
    vehicle_speed_m_s: f64,
    wheel_radius_m: f64,
    min_speed_m_s: f64,
) -> Option<Slip> {
    let rim_speed = wheel_speed_rad_s * wheel_radius_m;
    let vx = vehicle_speed_m_s;
    if !(rim_speed.is_finite() && vx.is_finite()) || vx < min_speed_m_s {
        return None;
    }
    let slip = if rim_speed > vx {
        Slip {
            ratio: (rim_speed - vx) / rim_speed,
            mode: SlipMode::Traction,
        }
    } else {
        Slip {
            ratio: (vx - rim_speed) / vx,
            mode: SlipMode::Braking,
        }
    };
    Some(Slip {
        ratio: slip.ratio.clamp(0.0, 1.0),
        ..slip
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn braking_and_traction_by_hand() {
        // Braking: Vx = 20 m/s, ωR = 60 · 0.3 = 18 m/s: s = 2/20 = 0.1.
        let s = slip_ratio(60.0, 20.0, 0.3, 1.0).unwrap();
        assert_eq!(s.mode, SlipMode::Braking);
        assert!((s.ratio - 0.1).abs() < 1e-12);
        // Traction: ωR = 80 · 0.3 = 24 m/s, Vx = 20 m/s: s = 4/24.
        let s = slip_ratio(80.0, 20.0, 0.3, 1.0).unwrap();
        assert_eq!(s.mode, SlipMode::Traction);
        assert!((s.ratio - 4.0 / 24.0).abs() < 1e-12);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn free_rolling_is_zero_and_locked_is_one() {
        assert_eq!(slip_ratio(100.0, 30.0, 0.3, 1.0).unwrap().ratio, 0.0);
        assert_eq!(slip_ratio(0.0, 30.0, 0.3, 1.0).unwrap().ratio, 1.0);
        assert_eq!(slip_ratio(-5.0, 30.0, 0.3, 1.0).unwrap().ratio, 1.0);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn low_speed_and_nan_give_none() {
        assert!(slip_ratio(0.0, 0.0, 0.3, 1.0).is_none());
        assert!(slip_ratio(3.0, 0.99, 0.3, 1.0).is_none());
        assert!(slip_ratio(f64::NAN, 20.0, 0.3, 1.0).is_none());
        assert!(slip_ratio(60.0, f64::INFINITY, 0.3, 1.0).is_none());
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        #[test]
        fn slip_is_in_unit_interval(w in -1e4f64..1e4, v in -100.0f64..100.0) {
            if let Some(s) = slip_ratio(w, v, 0.3, 0.5) {
                proptest::prop_assert!((0.0..=1.0).contains(&s.ratio));
            }
        }
    }
}
