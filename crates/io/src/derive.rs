//! Signals derived where the log has none (Section 2 of the paper), as pure functions.
//!
//! Contract:
//! - [`traction_torque`]: on each driven wheel `T = T_engine · i_g(gear) · i_0 · η / 2`.
//!   The gear is the log's gear number, counted from 1; 0, a gear the driveline does not
//!   have, or NaN gives no drive torque (neutral). A torque converter's multiplication is
//!   not modelled: with an open converter (launch) the derived torque is low by its ratio.
//! - [`brake_torque`]: `T = −gain · p` for a wheel-cylinder (or master-cylinder) pressure
//!   in bar; negative pressure readings (sensor offset) count as 0.
//! - [`vehicle_speed`]: under braking (every wheel's torque ≤ 0 and one < 0) all wheels
//!   may slip, so the speed is the fastest wheel's rim speed or, when the acceleration is
//!   known, the previous speed integrated with it, whichever is larger. Otherwise the
//!   speed is the mean rim speed of the non-driven wheels, which roll freely.
//! - [`longitudinal_accel`]: the least-squares slope of speed over a centred window of
//!   ±`half_window_s`; it is exact for a speed quadratic in time.
//!   NaN inputs propagate to the samples whose window holds them.

use roadid_core::input::{Driveline, DrivenAxle};

/// Half-width of the window [`longitudinal_accel`] differentiates over.
pub const ACCEL_HALF_WINDOW_S: f64 = 0.025;

/// The drive torque on one driven wheel, per sample.
pub fn traction_torque(engine_torque_nm: &[f64], gear: &[f64], driveline: &Driveline) -> Vec<f64> {
    engine_torque_nm
        .iter()
        .zip(gear)
        .map(|(&te, &g)| {
            let ratio = (g.is_finite() && g >= 1.0)
                .then(|| driveline.gear_ratios.get(g.round() as usize - 1))
                .flatten();
            ratio.map_or(0.0, |i_g| {
                te * i_g * driveline.final_drive_ratio * driveline.efficiency / 2.0
            })
        })
        .collect()
}

/// The brake torque on one wheel, per sample (braking negative).
pub fn brake_torque(pressure_bar: &[f64], gain_nm_per_bar: f64) -> Vec<f64> {
    pressure_bar
        .iter()
        .map(|&p| -gain_nm_per_bar * p.max(0.0))
        .collect()
}

/// Is sample `i` braking, by the four wheels' torques?
fn braking(torque: [&[f64]; 4], i: usize) -> bool {
    let at = |w: &&[f64]| w.get(i).copied().unwrap_or(0.0);
    torque.iter().all(|w| at(w) <= 0.0) && torque.iter().any(|w| at(w) < 0.0)
}

/// Vehicle speed from the wheels' rim speeds (`ω·R`, in [`roadid_core::Wheel::ALL`] order).
pub fn vehicle_speed(
    time_s: &[f64],
    rim_speed_m_s: &[Vec<f64>; 4],
    torque_nm: [&[f64]; 4],
    accel_m_s2: Option<&[f64]>,
    driven_axle: DrivenAxle,
) -> Vec<f64> {
    let free: [usize; 2] = match driven_axle {
        DrivenAxle::Front => [2, 3],
        DrivenAxle::Rear => [0, 1],
    };
    let mut speed: Vec<f64> = Vec::with_capacity(time_s.len());
    for i in 0..time_s.len() {
        let rim = |w: usize| rim_speed_m_s[w].get(i).copied().unwrap_or(f64::NAN);
        let v = if braking(torque_nm, i) {
            let fastest = (0..4).map(rim).fold(f64::NAN, f64::max);
            let integrated = match (accel_m_s2, speed.last(), i.checked_sub(1)) {
                (Some(a), Some(&v_prev), Some(p)) => v_prev + a[p] * (time_s[i] - time_s[p]),
                _ => f64::NAN,
            };
            fastest.max(integrated)
        } else {
            (rim(free[0]) + rim(free[1])) / 2.0
        };
        speed.push(v);
    }
    speed
}

/// The filtered derivative of `speed` over ±`half_window_s`.
pub fn longitudinal_accel(time_s: &[f64], speed_m_s: &[f64], half_window_s: f64) -> Vec<f64> {
    let n = time_s.len().min(speed_m_s.len());
    // A hair wider than asked, so that rounding in the times keeps the window symmetric.
    let h = half_window_s * (1.0 + 1e-9);
    let (mut lo, mut hi) = (0, 0);
    (0..n)
        .map(|i| {
            while time_s[lo] < time_s[i] - h {
                lo += 1;
            }
            while hi + 1 < n && time_s[hi + 1] <= time_s[i] + h {
                hi += 1;
            }
            slope(&time_s[lo..=hi], &speed_m_s[lo..=hi])
        })
        .collect()
}

/// Least-squares slope of y over t; NaN with fewer than two distinct times.
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (tm, ym) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (num, den) = t.iter().zip(y).fold((0.0, 0.0), |(num, den), (&ti, &yi)| {
        (num + (ti - tm) * (yi - ym), den + (ti - tm) * (ti - tm))
    });
    if den > 0.0 {
        num / den
    } else {
        f64::NAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traction_torque_by_hand() {
        let d = Driveline::default(); // i_g 2.875 1.568 1.0 0.697, i_0 4.1, η 0.90307
        let t = traction_torque(
            &[100.0, 100.0, 100.0, 100.0],
            &[2.0, 0.0, 5.0, f64::NAN],
            &d,
        );
        // 100 N·m in second gear: 100 × 1.568 × 4.1 × 0.90307 / 2 = 290.28282...
        assert!((t[0] - 290.282_820_8).abs() < 1e-6, "{}", t[0]);
        assert_eq!(
            &t[1..],
            &[0.0, 0.0, 0.0],
            "neutral, no such gear, unknown gear"
        );
    }

    #[test]
    fn brake_torque_by_hand() {
        assert_eq!(
            brake_torque(&[50.0, -0.3, 0.0], 20.0),
            vec![-1000.0, 0.0, 0.0]
        );
    }

    #[test]
    fn speed_in_traction_is_the_free_wheels() {
        let t = [0.0, 0.001];
        let rim = [vec![10.0; 2], vec![10.2; 2], vec![9.0; 2], vec![9.2; 2]];
        let torque = [vec![200.0; 2], vec![200.0; 2], vec![0.0; 2], vec![0.0; 2]];
        let torque = torque.each_ref().map(Vec::as_slice);
        let v = vehicle_speed(&t, &rim, torque, None, DrivenAxle::Front);
        assert!((v[0] - 9.1).abs() < 1e-12);
        let v = vehicle_speed(&t, &rim, torque, None, DrivenAxle::Rear);
        assert!((v[1] - 10.1).abs() < 1e-12);
    }

    #[test]
    fn speed_under_braking_integrates_past_locked_wheels() {
        // 20 m/s, then every wheel locks under braking at −8 m/s²: after 1 s, 12 m/s.
        let n = 1001;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        let rim: [Vec<f64>; 4] =
            std::array::from_fn(|_| (0..n).map(|k| if k == 0 { 20.0 } else { 0.0 }).collect());
        let torque: [Vec<f64>; 4] =
            std::array::from_fn(|_| (0..n).map(|k| if k == 0 { 0.0 } else { -1000.0 }).collect());
        let torque = torque.each_ref().map(Vec::as_slice);
        let a = vec![-8.0; n];
        let v = vehicle_speed(&t, &rim, torque, Some(&a), DrivenAxle::Front);
        assert!((v[n - 1] - 12.0).abs() < 1e-9, "{}", v[n - 1]);
        // Without the acceleration, the fastest wheel is all there is.
        let v = vehicle_speed(&t, &rim, torque, None, DrivenAxle::Front);
        assert_eq!(v[n - 1], 0.0);
    }

    #[test]
    fn accel_is_the_derivative_of_a_quadratic_speed() {
        // v = 30 − 2t − 1.5t², so a = −2 − 3t, sampled at 1 kHz with one irregular gap.
        let t: Vec<f64> = (0..2000)
            .map(|k| k as f64 * 1e-3 + if k > 1000 { 0.004 } else { 0.0 })
            .collect();
        let v: Vec<f64> = t.iter().map(|t| 30.0 - 2.0 * t - 1.5 * t * t).collect();
        let a = longitudinal_accel(&t, &v, ACCEL_HALF_WINDOW_S);
        for k in [25, 500, 1500, 1974] {
            let want = -2.0 - 3.0 * t[k];
            assert!(
                (a[k] - want).abs() < 1e-6,
                "t = {}: {} vs {want}",
                t[k],
                a[k]
            );
        }
    }
}
