//! The vehicle speed fused from a slow or late speed sensor and the accelerometer.
//!
//! A 10 Hz GNSS speed held between its updates, or a speed that arrives 0.1 s late, is
//! wrong by `a_x` times its age: 0.8 m/s at 0.8 g and 0.1 s, several per cent of slip.
//! The accelerometer is fast and on time; the speed sensor is right on average. Together:
//!
//! Contract:
//! - [`speed_timing`] measures a logged speed against the measured `a_x`:
//!   - its *updates* are the samples where its value changes (finite values only);
//!   - its *update period* is the median interval between updates over the intervals in
//!     which the vehicle moves (≥ [`MOVING_M_S`]) and `a_x` averages at least
//!     [`MIN_ACCEL_M_S2`] in magnitude (a hold while the speed is steady is no sign of a
//!     slow sensor); `None` with fewer than [`MIN_INTERVALS`] of them;
//!   - its *lag* L and the accelerometer's bias b are fitted by least squares: each change
//!     between updates `v_k − v_j` is set against `A(t_k − L) − A(t_j − L) + b·(t_k − t_j)`,
//!     A the integral of `a_x`, for L up to [`MAX_LAG_S`] (b in closed form for each L),
//!     the smallest residual winning: on a grid of [`COARSE_LAG_STEP_S`], then of
//!     [`LAG_STEP_S`] about its best. Pairs of updates at least
//!     [`MIN_PAIR_S`] apart, at most [`MAX_PAIRS`] of them, spread over the log. A lag is
//!     kept only where its residual is at most [`LAG_EXPLAINS`] of the residual at no lag
//!     (else 0, with the bias fitted at no lag).
//! - [`SpeedTiming::needs_fusion`]: the update period is above both [`SLOW_SAMPLES`] log
//!   samples and [`SLOW_PERIOD_S`] (slow), or the lag is at least [`LATE_S`] and two log
//!   samples (late).
//! - [`fuse_speed`]: at each sample, the last update `v_k` (measured at `t_k − L`) plus
//!   `a_x` integrated from `t_k − L` to the sample, plus `b` over the same time. It uses no
//!   sample after the one it gives, so it is causal. Before the first update, and where
//!   the speed or `a_x` is missing for longer than [`MAX_HOLD_S`], the logged value is
//!   kept.
//! - [`fused_if_needed`] is both, over one integral of `a_x`, for a speed that needs it:
//!   what the log reader calls.
//! - A missing `a_x` sample counts as the last finite one; a missing speed sample is no
//!   update. Everything is total: NaN in, no panic.

/// The vehicle moves above this speed \[m/s\].
pub const MOVING_M_S: f64 = 3.0;
/// An interval counts towards the update period when `a_x` averages this much over it
/// \[m/s²\].
pub const MIN_ACCEL_M_S2: f64 = 1.0;
/// The fewest intervals that give an update period.
pub const MIN_INTERVALS: usize = 10;
/// A speed is slow when its updates are more than this many log samples apart…
pub const SLOW_SAMPLES: f64 = 2.5;
/// …and more than this apart \[s\].
pub const SLOW_PERIOD_S: f64 = 0.005;
/// A speed is late from this lag \[s\], and from two log samples.
pub const LATE_S: f64 = 0.02;
/// A lag is claimed where its residual is at most this share of the residual at no lag.
pub const LAG_EXPLAINS: f64 = 0.5;
/// The lags tried: 0 to this \[s\]…
pub const MAX_LAG_S: f64 = 0.4;
/// …first in steps of this \[s\]…
pub const COARSE_LAG_STEP_S: f64 = 0.01;
/// …then in steps of this about the best of those \[s\].
pub const LAG_STEP_S: f64 = 0.001;
/// The pairs of updates compared are at least this far apart \[s\].
pub const MIN_PAIR_S: f64 = 0.05;
/// At most this many pairs are compared.
pub const MAX_PAIRS: usize = 500;
/// A speed or `a_x` missing for longer than this leaves the logged speed \[s\].
pub const MAX_HOLD_S: f64 = 1.0;

/// How a logged speed arrives, measured against `a_x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTiming {
    /// The log's median sample interval \[s\].
    pub sample_s: f64,
    /// The median interval between the speed's updates \[s\], where it can be told.
    pub update_period_s: Option<f64>,
    /// The speed's lag behind `a_x` \[s\].
    pub lag_s: f64,
    /// The accelerometer's bias against the speed \[m/s²\].
    pub accel_bias_m_s2: f64,
}

impl SpeedTiming {
    /// Whether the speed is slow or late enough to be fused with `a_x`.
    pub fn needs_fusion(&self) -> bool {
        let slow = self
            .update_period_s
            .is_some_and(|p| p > SLOW_SAMPLES * self.sample_s && p > SLOW_PERIOD_S);
        slow || self.lag_s >= LATE_S.max(2.0 * self.sample_s)
    }
}

/// `a_x`'s integral at each sample (trapezoids; a missing `a_x` is the last finite one).
fn accel_integral(time_s: &[f64], accel_m_s2: &[f64]) -> Vec<f64> {
    let mut integral = Vec::with_capacity(time_s.len());
    let (mut sum, mut last_a) = (0.0, 0.0);
    for (i, &t) in time_s.iter().enumerate() {
        let a = accel_m_s2.get(i).copied().filter(|a| a.is_finite());
        let a = a.unwrap_or(last_a);
        if i > 0 {
            let dt = t - time_s[i - 1];
            if dt.is_finite() && dt > 0.0 {
                sum += 0.5 * (a + last_a) * dt;
            }
        }
        last_a = a;
        integral.push(sum);
    }
    integral
}

/// The integral at time `t`, linear between samples, held before the first and after
/// the last (the times increasing, as a log's are). `near` is a sample at or after `t`,
/// where the search starts: it gallops back from there, so a lag of a few hundred samples
/// stays in the cache.
fn integral_at(time_s: &[f64], integral: &[f64], t: f64, near: usize) -> f64 {
    let n = time_s.len().min(integral.len());
    if n == 0 || !t.is_finite() {
        return 0.0;
    }
    // A range [lo, hi) that holds the first sample after t.
    let hi = (near + 1).min(n);
    let mut back = 1;
    let mut lo = hi.saturating_sub(back);
    while lo > 0 && time_s[lo] > t {
        back *= 2;
        lo = hi.saturating_sub(back);
    }
    // The last sample at or before t.
    let mut after = lo + time_s[lo..hi].partition_point(|&x| x <= t);
    if after == hi && hi < n && time_s[hi] <= t {
        // `near` was before t after all.
        after = hi + time_s[hi..n].partition_point(|&x| x <= t);
    }
    let Some(i) = after.checked_sub(1) else {
        return integral[0];
    };
    if i + 1 >= n {
        return integral[n - 1];
    }
    let span = time_s[i + 1] - time_s[i];
    let share = if span > 0.0 {
        (t - time_s[i]) / span
    } else {
        0.0
    };
    integral[i] + share * (integral[i + 1] - integral[i])
}

/// The samples at which `speed` takes a new finite value, the first finite one included.
fn updates(speed_m_s: &[f64]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut last = f64::NAN;
    for (i, &v) in speed_m_s.iter().enumerate() {
        if v.is_finite() && v != last {
            out.push(i);
            last = v;
        }
    }
    out
}

/// The median of `values` (the upper one of an even count); `None` for none.
fn median(mut values: Vec<f64>) -> Option<f64> {
    let middle = values.len() / 2;
    (middle < values.len()).then(|| *values.select_nth_unstable_by(middle, f64::total_cmp).1)
}

/// The update period: see the module docs.
fn update_period(time_s: &[f64], speed: &[f64], integral: &[f64], ups: &[usize]) -> Option<f64> {
    let intervals: Vec<f64> = ups
        .windows(2)
        .filter(|p| speed[p[0]] >= MOVING_M_S)
        .filter(|p| {
            let dt = time_s[p[1]] - time_s[p[0]];
            (integral[p[1]] - integral[p[0]]).abs() >= MIN_ACCEL_M_S2 * dt
        })
        .map(|p| time_s[p[1]] - time_s[p[0]])
        .collect();
    (intervals.len() >= MIN_INTERVALS)
        .then(|| median(intervals))
        .flatten()
}

/// The pairs of updates the lag is fitted on: each update with the first one at least
/// [`MIN_PAIR_S`] later, both moving, every so many to keep to [`MAX_PAIRS`].
fn pairs(time_s: &[f64], speed: &[f64], ups: &[usize]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut later = 0;
    for (j, &a) in ups.iter().enumerate() {
        later = later.max(j + 1);
        while later < ups.len() && time_s[ups[later]] - time_s[a] < MIN_PAIR_S {
            later += 1;
        }
        let Some(&b) = ups.get(later) else { break };
        if speed[a] >= MOVING_M_S && speed[b] >= MOVING_M_S && time_s[b] - time_s[a] <= MAX_HOLD_S {
            out.push((a, b));
        }
    }
    let stride = out.len().div_ceil(MAX_PAIRS).max(1);
    out.into_iter().step_by(stride).collect()
}

/// The fit of the speed's changes at one lag: its residual, the lag and the bias.
#[derive(Debug, Clone, Copy)]
struct LagFit {
    residual: f64,
    lag_s: f64,
    bias_m_s2: f64,
}

/// The fit at `lag`: the bias in closed form, and the residual it leaves.
fn fit_at(
    time_s: &[f64],
    speed: &[f64],
    integral: &[f64],
    pairs: &[(usize, usize)],
    lag: f64,
) -> LagFit {
    // The residuals without bias, r = Δv − ΔA(L), and the intervals Δt.
    let (mut rt, mut tt, mut rr) = (0.0, 0.0, 0.0);
    for &(a, b) in pairs {
        let (ta, tb) = (time_s[a], time_s[b]);
        let moved =
            integral_at(time_s, integral, tb - lag, b) - integral_at(time_s, integral, ta - lag, a);
        let r = speed[b] - speed[a] - moved;
        let dt = tb - ta;
        rt += r * dt;
        tt += dt * dt;
        rr += r * r;
    }
    let bias = if tt > 0.0 { rt / tt } else { 0.0 };
    LagFit {
        residual: rr - bias * rt,
        lag_s: lag,
        bias_m_s2: bias,
    }
}

/// The best fit over `steps + 1` lags from `first` in steps of `step`.
fn best_on_grid(fit: &dyn Fn(f64) -> LagFit, first: f64, step: f64, steps: usize) -> LagFit {
    (0..=steps)
        .map(|k| fit((first + k as f64 * step).max(0.0)))
        .fold(None, |best: Option<LagFit>, f| match best {
            Some(b) if b.residual <= f.residual => Some(b),
            _ => Some(f),
        })
        .unwrap_or_else(|| fit(0.0))
}

/// The lag and bias that fit the pairs best, and the fit at no lag: a grid of
/// [`COARSE_LAG_STEP_S`] up to [`MAX_LAG_S`], then one of [`LAG_STEP_S`] about its best.
fn fit_lag(
    time_s: &[f64],
    speed: &[f64],
    integral: &[f64],
    pairs: &[(usize, usize)],
) -> (LagFit, LagFit) {
    let fit = |lag: f64| fit_at(time_s, speed, integral, pairs, lag);
    let coarse_steps = (MAX_LAG_S / COARSE_LAG_STEP_S).round() as usize;
    let coarse = best_on_grid(&fit, 0.0, COARSE_LAG_STEP_S, coarse_steps);
    let fine_steps = (2.0 * COARSE_LAG_STEP_S / LAG_STEP_S).round() as usize;
    let first = coarse.lag_s - COARSE_LAG_STEP_S;
    let fine = best_on_grid(&fit, first, LAG_STEP_S, fine_steps);
    let best = if fine.residual < coarse.residual {
        fine
    } else {
        coarse
    };
    (best, fit(0.0))
}

/// How the logged `speed_m_s` arrives against `accel_m_s2`; see the module docs.
pub fn speed_timing(time_s: &[f64], speed_m_s: &[f64], accel_m_s2: &[f64]) -> SpeedTiming {
    let n = time_s.len().min(speed_m_s.len());
    let (time_s, speed) = (&time_s[..n], &speed_m_s[..n]);
    timing_over(time_s, speed, &accel_integral(time_s, accel_m_s2))
}

/// The fused speed where the logged one is slow or late ([`SpeedTiming::needs_fusion`]),
/// with its timing: [`speed_timing`] and [`fuse_speed`] over one integral of `a_x`.
/// `None` for a speed that needs none.
pub fn fused_if_needed(
    time_s: &[f64],
    speed_m_s: &[f64],
    accel_m_s2: &[f64],
) -> Option<(Vec<f64>, SpeedTiming)> {
    let n = time_s.len().min(speed_m_s.len());
    let (time_s, speed) = (&time_s[..n], &speed_m_s[..n]);
    let integral = accel_integral(time_s, accel_m_s2);
    let timing = timing_over(time_s, speed, &integral);
    timing.needs_fusion().then(|| {
        (
            fused_over(time_s, speed, accel_m_s2, &integral, &timing),
            timing,
        )
    })
}

/// [`speed_timing`] of a speed as long as the time, with `a_x`'s integral.
fn timing_over(time_s: &[f64], speed: &[f64], integral: &[f64]) -> SpeedTiming {
    let n = time_s.len();
    // The median interval, of at most 10 000 spread over the log.
    let every = (n / 10_000).max(1);
    let steps: Vec<f64> = (time_s.windows(2).step_by(every))
        .map(|p| p[1] - p[0])
        .collect();
    let sample_s = median(steps).unwrap_or(0.0);
    let ups = updates(speed);
    let update_period_s = update_period(time_s, speed, integral, &ups);
    let pairs = pairs(time_s, speed, &ups);
    let (lag_s, accel_bias_m_s2) = if pairs.is_empty() {
        (0.0, 0.0)
    } else {
        // A lag is claimed only where it explains a good share of what no lag leaves:
        // noise alone moves the best lag about, but hardly lowers the residual.
        let (best, none) = fit_lag(time_s, speed, integral, &pairs);
        if best.residual <= LAG_EXPLAINS * none.residual {
            (best.lag_s, best.bias_m_s2)
        } else {
            (0.0, none.bias_m_s2)
        }
    };
    SpeedTiming {
        sample_s,
        update_period_s,
        lag_s,
        accel_bias_m_s2,
    }
}

/// The fused speed at every sample; see the module docs.
pub fn fuse_speed(
    time_s: &[f64],
    speed_m_s: &[f64],
    accel_m_s2: &[f64],
    timing: &SpeedTiming,
) -> Vec<f64> {
    let n = time_s.len().min(speed_m_s.len());
    let (time_s, speed) = (&time_s[..n], &speed_m_s[..n]);
    fused_over(
        time_s,
        speed,
        accel_m_s2,
        &accel_integral(time_s, accel_m_s2),
        timing,
    )
}

/// [`fuse_speed`] of a speed as long as the time, with `a_x`'s integral.
fn fused_over(
    time_s: &[f64],
    speed_m_s: &[f64],
    accel_m_s2: &[f64],
    integral: &[f64],
    timing: &SpeedTiming,
) -> Vec<f64> {
    let n = time_s.len();
    let (lag, bias) = (timing.lag_s, timing.accel_bias_m_s2);
    let mut last: Option<(f64, f64, f64)> = None; // (v_k, t_k − L, A(t_k − L))
    let mut last_accel_s = f64::NEG_INFINITY;
    (0..n)
        .map(|i| {
            let (t, v) = (time_s[i], speed_m_s[i]);
            if accel_m_s2.get(i).is_some_and(|a| a.is_finite()) {
                last_accel_s = t;
            }
            let new = v.is_finite() && last.is_none_or(|(v_k, _, _)| v != v_k);
            if new {
                let at = t - lag;
                last = Some((v, at, integral_at(time_s, integral, at, i)));
            }
            match last {
                Some((v_k, at, a_k))
                    if t - at <= MAX_HOLD_S + lag && t - last_accel_s <= MAX_HOLD_S =>
                {
                    v_k + (integral[i] - a_k) + bias * (t - at)
                }
                _ => v,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// A stop: cruising at 30 m/s for 1 s, then braking at 8 m/s² for 2 s, then cruising
    /// at the reached speed; logged at `rate_hz`, the speed updated at `speed_hz`, `lag_s`
    /// late, held between, with a sensor's ±1 mm/s of noise (so that each update is a new
    /// value); `a_x` with `bias` added.
    fn stop(
        rate_hz: f64,
        speed_hz: f64,
        lag_s: f64,
        bias: f64,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let decel = 8.0;
        let speed = |t: f64| {
            let braking = (t - 1.0).clamp(0.0, 2.0);
            30.0 - decel * braking
        };
        let accel = |t: f64| if (1.0..3.0).contains(&t) { -decel } else { 0.0 };
        let n = (4.0 * rate_hz) as usize;
        let time: Vec<f64> = (0..n).map(|i| i as f64 / rate_hz).collect();
        let true_speed: Vec<f64> = time.iter().map(|&t| speed(t)).collect();
        let logged: Vec<f64> = time
            .iter()
            .map(|&t| {
                let k = (t * speed_hz).floor();
                let noise = 0.001 * (k * 2.3).sin();
                speed(k / speed_hz - lag_s) + noise
            })
            .collect();
        let ax: Vec<f64> = time.iter().map(|&t| accel(t) + bias).collect();
        (time, true_speed, logged, ax)
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_10_hz_speed_a_tenth_late_is_found_slow_and_late() {
        let (time, _, logged, ax) = stop(1000.0, 10.0, 0.1, 0.0);
        let timing = speed_timing(&time, &logged, &ax);
        assert_eq!(
            timing.update_period_s.map(|p| (p * 1e3).round()),
            Some(100.0)
        );
        // To the fine grid's step, and the trapezoids' smearing of a_x's steps.
        assert!((timing.lag_s - 0.1).abs() <= 2.0 * LAG_STEP_S, "{timing:?}");
        assert!(timing.needs_fusion());
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_fused_speed_follows_the_true_one() {
        // The true speed is piecewise linear and a_x exact: the fused speed is right to
        // the lag's grid step times the deceleration, and the bias is found.
        for (rate, speed_hz, lag, bias) in [
            (1000.0, 10.0, 0.1, 0.0),
            (100.0, 10.0, 0.1, 0.05),
            (1000.0, 20.0, 0.0, 0.0),
        ] {
            let (time, truth, logged, ax) = stop(rate, speed_hz, lag, bias);
            let timing = speed_timing(&time, &logged, &ax);
            assert!((timing.accel_bias_m_s2 + bias).abs() < 0.01, "{timing:?}");
            let fused = fuse_speed(&time, &logged, &ax, &timing);
            let worst = (0..time.len())
                .filter(|&i| time[i] >= 0.2)
                .map(|i| (fused[i] - truth[i]).abs())
                .fold(0.0, f64::max);
            // 8 m/s² × the lag's step (2 ms), the bias's misfit over 0.2 s, and the
            // trapezoids' smearing of a_x's steps over a sample: ½ × 8 m/s² × Δt.
            let allowed = 0.02 + 0.5 * 8.0 / rate;
            assert!(
                worst < allowed,
                "{rate} Hz, {speed_hz} Hz, {lag} s: {worst} m/s"
            );
            let held = (0..time.len())
                .map(|i| (logged[i] - truth[i]).abs())
                .fold(0.0, f64::max);
            assert!(held > 0.3, "the logged speed is off by {held} m/s");
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn fused_if_needed_is_the_check_and_the_fusion_together() {
        let (time, _, logged, ax) = stop(1000.0, 10.0, 0.1, 0.05);
        let timing = speed_timing(&time, &logged, &ax);
        let apart = fuse_speed(&time, &logged, &ax, &timing);
        let (together, same_timing) = fused_if_needed(&time, &logged, &ax).unwrap();
        assert_eq!(same_timing, timing);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&together), bits(&apart));
        let (time, _, logged, ax) = stop(1000.0, 1000.0, 0.0, 0.0);
        assert!(fused_if_needed(&time, &logged, &ax).is_none());
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_fast_speed_on_time_is_left_alone() {
        let (time, _, logged, ax) = stop(1000.0, 1000.0, 0.0, 0.0);
        let timing = speed_timing(&time, &logged, &ax);
        assert_eq!(timing.update_period_s.map(|p| (p * 1e3).round()), Some(1.0));
        assert!(timing.lag_s < LATE_S, "{timing:?}");
        assert!(!timing.needs_fusion());
        // A 100 Hz log's 100 Hz speed is as fast as the log.
        let (time, _, logged, ax) = stop(100.0, 100.0, 0.0, 0.0);
        assert!(!speed_timing(&time, &logged, &ax).needs_fusion());
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn missing_values_give_no_panic_and_keep_the_logged_speed() {
        assert!(!speed_timing(&[], &[], &[]).needs_fusion());
        let (time, _, mut logged, mut ax) = stop(1000.0, 10.0, 0.1, 0.0);
        for v in &mut logged[1500..1700] {
            *v = f64::NAN;
        }
        for a in &mut ax[2000..3600] {
            *a = f64::NAN;
        }
        let timing = speed_timing(&time, &logged, &ax);
        let fused = fuse_speed(&time, &logged, &ax, &timing);
        assert_eq!(fused.len(), time.len());
        assert!(fused[1600].is_finite());
        // a_x missing for 1.6 s: after a second of it, the logged speed is kept.
        assert_eq!(fused[3500].to_bits(), logged[3500].to_bits());
        assert!(fuse_speed(&[0.0, 1.0], &[f64::NAN; 2], &[], &timing)
            .iter()
            .all(|v| v.is_nan()));
    }
}
