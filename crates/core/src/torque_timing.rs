//! When a logged wheel torque acts within its sample interval, found from the log itself.
//!
//! Eq. (4) integrates ω over [k, k+1] with the torque T(k) of the interval's start: right
//! for a torque held from the instant it is logged (a controller's output, logged as it
//! is issued). A log's torque can as well be a sample of a torque that moves within the
//! interval (then the mean of both ends is right), or a bus frame that carries the mean
//! since the frame before (then the end's value is). At 1 kHz the choice makes no
//! difference; at 100 Hz under ABS, where the brake torque swings by hundreds of N·m from
//! one sample to the next, the wrong one puts most of that swing into the force estimate
//! (`docs/method.md`, "The torque's timing").
//!
//! Contract:
//! - The interval's torque is `T(k) + α·(T(k+1) − T(k))`, α ∈ [0, 1] ([`TorqueTiming::share`]).
//! - α is the share that makes the interval forces least rough: each interval's force is
//!   `F₀ + α·ΔT/R`, F₀ its force with T(k) and ΔT/R its torque step as a force, and α
//!   minimises `Σ (F_α,i − F_α,i−1)²` over consecutive intervals, each pair weighted by
//!   `exp(−age/`[`MEMORY_S`]`)`. A tyre's force follows the slip, which the torque moves
//!   only through the wheel's inertia, so it is smoother than the torque steps; what the
//!   wrong α adds is the steps themselves. In closed form
//!   `α = (½·P − Σ d·g) / (Σ g² + P)`, d the change of F₀ and g that of ΔT/R between
//!   two intervals, P = [`PRIOR_N2`] (α = ½ before the torque has moved), clamped to [0, 1].
//! - White torque noise alone gives α = ½ in expectation; a constant torque gives ½.
//! - Causal: α for an interval comes from the intervals before it
//!   ([`TorqueTiming::share`] then [`TorqueTiming::push`]).
//! - [`TorqueTiming::found`] is the last α the log itself decided: the share at the
//!   latest interval whose torque steps outweighed the prior a hundredfold (Σ g² ≥
//!   [`DECIDED_N2`], so the prior moves it by under 1 % of its distance from ½); `None`
//!   while they never have. It is what the user is told the log's timing was, and it
//!   outlasts a quiet end of the log, over which the sums forget.
//! - Nothing here is non-finite for finite input; a non-finite interval is not pushed.

use crate::numeric::Decay;

/// The memory of the roughness sums, in seconds: the timing is the logging chain's, not the
/// road's, so it is weighed over many ABS cycles.
pub const MEMORY_S: f64 = 5.0;

/// The prior's weight, in N²: the roughness of one pair of intervals with a 100 N step,
/// pulling α to ½ only while the torque has hardly moved.
pub const PRIOR_N2: f64 = 1.0e4;

/// The roughness sum past which α is the log's own decision: a hundred times the prior.
pub const DECIDED_N2: f64 = 100.0 * PRIOR_N2;

/// The running estimate of α for one wheel; see the module docs.
#[derive(Debug, Clone, Copy, Default)]
pub struct TorqueTiming {
    /// Σ d·g and Σ g², decayed [N²].
    sum_dg: f64,
    sum_gg: f64,
    /// The last interval pushed: its F₀ and its ΔT/R [N].
    last: Option<(f64, f64)>,
    decay: Decay,
    /// `(Σ d·g, Σ g²)` at the latest interval past [`DECIDED_N2`]: [`TorqueTiming::found`]'s
    /// α is computed from them when asked, not at every interval.
    decided: Option<(f64, f64)>,
}

impl TorqueTiming {
    /// α for the next interval, from the intervals pushed so far.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn share(&self) -> f64 {
        alpha(self.sum_dg, self.sum_gg)
    }

    /// Weighs an interval of `dt_s` whose force with T(k) is `force_start_n` and whose
    /// torque step, as a force, is `step_n` = (T(k+1) − T(k))/R.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn push(&mut self, dt_s: f64, force_start_n: f64, step_n: f64) {
        if !(force_start_n.is_finite() && step_n.is_finite() && dt_s > 0.0) {
            self.last = None;
            return;
        }
        if let Some((last_force, last_step)) = self.last {
            let keep = self.decay.at(dt_s, MEMORY_S);
            let d = force_start_n - last_force;
            let g = step_n - last_step;
            self.sum_dg = keep * self.sum_dg + d * g;
            self.sum_gg = keep * self.sum_gg + g * g;
            if self.sum_gg >= DECIDED_N2 {
                self.decided = Some((self.sum_dg, self.sum_gg));
            }
        }
        self.last = Some((force_start_n, step_n));
    }

    /// The last α the log decided, past the prior's pull; `None` while the torque has
    /// not moved enough for that.
    pub fn found(&self) -> Option<f64> {
        self.decided.map(|(sum_dg, sum_gg)| alpha(sum_dg, sum_gg))
    }

    /// Forgets the last interval, so the next is not paired with it (a refused one).
    pub fn break_chain(&mut self) {
        self.last = None;
    }
}

/// The closed form's α from the decayed sums `Σ d·g` and `Σ g²`, clamped to [0, 1].
#[cfg_attr(not(target_arch = "wasm32"), inline(always))]
fn alpha(sum_dg: f64, sum_gg: f64) -> f64 {
    ((0.5 * PRIOR_N2 - sum_dg) / (sum_gg + PRIOR_N2)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    const R: f64 = 0.3;
    const J: f64 = 1.0;
    const DT: f64 = 0.01;

    /// The ABS-like brake torque: a 7 Hz sine of 600 N·m about −1000 N·m.
    fn abs_torque(t: f64) -> f64 {
        -1000.0 + 600.0 * (2.0 * std::f64::consts::PI * 7.0 * t).sin()
    }

    /// A wheel at 100 Hz under a constant tyre force of −3000 N, its speed integrated in
    /// 1000 steps per interval. `acting(start, t)` is the torque at time t of the interval
    /// that starts at `start`; `logged(within, end)` what the log holds at the interval's
    /// end, from the torque's values within it. Returns the timing's α after 3 s.
    fn alpha_for(acting: impl Fn(f64, f64) -> f64, logged: impl Fn(&[f64], f64) -> f64) -> f64 {
        timing_for(acting, logged).share()
    }

    /// [`alpha_for`]'s timing itself.
    fn timing_for(
        acting: impl Fn(f64, f64) -> f64,
        logged: impl Fn(&[f64], f64) -> f64,
    ) -> TorqueTiming {
        const STEPS: usize = 1000;
        let force = -3000.0;
        let mut timing = TorqueTiming::default();
        let (mut omega, mut t) = (100.0, 0.0);
        let mut logged_prev = logged(&[abs_torque(0.0)], 0.0);
        for _ in 0..300 {
            let (start, omega_start) = (t, omega);
            let mut within = Vec::with_capacity(STEPS);
            for _ in 0..STEPS {
                let h = DT / STEPS as f64;
                let torque = acting(start, t + 0.5 * h);
                within.push(torque);
                omega += h * (torque - force * R) / J;
                t += h;
            }
            let logged_now = logged(&within, t);
            // F₀ = (T(k) − J·ω̇)/R, with no rolling resistance.
            let f0 = (logged_prev - J * (omega - omega_start) / DT) / R;
            timing.push(DT, f0, (logged_now - logged_prev) / R);
            logged_prev = logged_now;
        }
        timing
    }

    fn mean(within: &[f64]) -> f64 {
        within.iter().sum::<f64>() / within.len() as f64
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_bus_frame_of_the_interval_mean_is_found_to_act_at_the_end() {
        // The frame at k+1 is the mean over [k, k+1]: exactly the torque the interval
        // integrates, so α = 1.
        let alpha = alpha_for(|_, t| abs_torque(t), |within, _| mean(within));
        assert!((alpha - 1.0).abs() < 0.02, "{alpha}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_sampled_torque_is_found_to_act_as_the_mean_of_both_ends() {
        // The log holds the torque's value at each sample: the trapezoid, α = ½, is the
        // interval's mean to second order (7 Hz against 100 Hz).
        let alpha = alpha_for(|_, t| abs_torque(t), |_, end| abs_torque(end));
        assert!((alpha - 0.5).abs() < 0.05, "{alpha}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_torque_held_from_its_sample_is_found_to_act_at_the_start() {
        // A controller's output, logged as it is issued and held until the next sample:
        // Eq. (4)'s T(k), α = 0.
        let alpha = alpha_for(|start, _| abs_torque(start), |_, end| abs_torque(end));
        assert!(alpha < 0.02, "{alpha}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_torque_logged_late_is_taken_as_late_as_it_can_be() {
        // The value at k logged at k+1: the interval's mean is halfway between the next
        // two samples (α = 1.5), beyond the end, so α stops at 1.
        let alpha = alpha_for(|_, t| abs_torque(t), |_, end| abs_torque(end - DT));
        assert!((alpha - 1.0).abs() < 1e-12, "{alpha}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn what_the_log_decided_is_kept_and_a_still_torque_decides_nothing() {
        let mut timing = timing_for(|_, t| abs_torque(t), |within, _| mean(within));
        let found = timing.found().expect("3 s of ABS steps outweigh the prior");
        assert!((found - timing.share()).abs() < 1e-12, "{found}");
        // A minute of a still torque after the stop: the sums forget (e^−12), the last
        // decision stays.
        for _ in 0..6000 {
            timing.push(DT, -3000.0, 0.0);
        }
        let kept = timing.found().unwrap_or(f64::NAN);
        assert!(
            (kept - found).abs() < 0.01 * (found - 0.5).abs(),
            "{kept} {found}"
        );
        let mut still = TorqueTiming::default();
        for _ in 0..1000 {
            still.push(DT, -3000.0, 0.0);
        }
        assert_eq!(still.found(), None);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn noise_alone_and_a_constant_torque_give_one_half() {
        let mut timing = TorqueTiming::default();
        for _ in 0..100 {
            timing.push(DT, -3000.0, 0.0);
        }
        assert_eq!(timing.share(), 0.5);
        // White torque noise n_k: d = (n_k − n_{k−1})/R, g = (n_{k+1} − 2n_k + n_{k−1})/R,
        // E[d·g] = −3σ²/R², E[g²] = 6σ²/R²: α = ½. A fixed LCG draws the noise.
        let mut state: u64 = 12345;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut timing = TorqueTiming::default();
        let mut prev = 100.0 * noise();
        for _ in 0..20_000 {
            let now = 100.0 * noise();
            timing.push(0.001, (prev - 1000.0) / R, (now - prev) / R);
            prev = now;
        }
        let alpha = timing.share();
        assert!((alpha - 0.5).abs() < 0.05, "{alpha}");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_non_finite_interval_breaks_the_chain_and_stays_out() {
        let mut timing = TorqueTiming::default();
        timing.push(DT, 1.0, 2.0);
        timing.push(DT, f64::NAN, 2.0);
        timing.push(DT, 5.0, f64::INFINITY);
        assert_eq!(timing.share(), 0.5);
        assert!(timing.last.is_none());
    }
}
