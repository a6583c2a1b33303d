//! The recognition window [t − T, t] and its per-road error sums, Eq. (14).
//!
//! Contract:
//! - Holds the (slip, |μ|) samples whose time is ≥ t − T, where t is the newest time seen.
//! - For each road j keeps `Σμ²`, `Σμ·μʲ(s)` and `Σμʲ(s)²` as running sums, so a push or
//!   an eviction costs O(roads). Then `(σ²)ʲ = (Σμ² − 2Σμ·μʲ + Σμʲ²)/N`, and the
//!   least-squares scale `k = Σμ·μʲ / Σμʲ²` comes from the same sums.
//! - Every [`RESYNC_INTERVAL`] pushes the sums are recomputed exactly from the stored
//!   samples, so floating-point drift stays bounded however long the log.
//! - [`brute_force_mse`] is the O(window × roads) reference the sums must equal.
//! - The window's largest slip is kept by a monotonic queue (amortised O(1)): how far
//!   up the curves the samples reach, which says how far a fitted scale can be trusted.
//! - The samples live in contiguous buffers, compacted when their evicted front
//!   outgrows the live part. Memory is O(window × roads); nothing is allocated per
//!   sample once the window is full.
//! - The curves and the per-road sums are held two roads per SIMD vector
//!   ([`crate::curves`]), so a push costs about half the arithmetic of one road at a time.

use std::collections::VecDeque;

use wide::f64x2;

use crate::curves::{lane, RoadCurves, LANES};
use crate::road::Road;

/// How many pushes between exact recomputations of the running sums.
pub const RESYNC_INTERVAL: usize = 4096;

/// Evicted samples kept in front of the buffers before they are compacted.
const COMPACT_MIN_SAMPLES: usize = 1024;

/// The fit of the window's samples to each road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowFit {
    /// Index of the road with the least mean squared error (Eq. 15).
    pub best_road: usize,
    pub best_mse: f64,
    /// The runner-up's error; `INFINITY` with one road.
    pub second_mse: f64,
    /// `1 − best/second` in [0, 1]: 0 when the two best roads fit equally well.
    pub confidence: f64,
    /// Least-squares k with μ ≈ k·μʲ(s) for the best road.
    pub scale: f64,
    /// What [`WindowFit::scale_std`] needs: the residual `Σμ² − k·Σμ·μʲ` and `Σμʲ²` of
    /// the best road. Kept raw because the standard error costs a division and a root,
    /// and is wanted only when the fit becomes an identification.
    scale_residual: f64,
    curve_energy: f64,
    pub samples: usize,
    /// The largest slip in the window.
    pub max_slip: f64,
    /// True once samples have entered without a break for at least T: the window
    /// then covers the whole of [t − T, t], not only its end.
    pub full: bool,
}

#[derive(Debug, Clone)]
pub struct RecognitionWindow {
    window_s: f64,
    curves: RoadCurves,
    /// Per sample, oldest first from `start`: its time, its |μ|, and in `values` its
    /// `curves.vectors()` vectors of μʲ(s). Compacted when the evicted front outgrows the
    /// live part (amortised O(1) per sample).
    times: Vec<f64>,
    mus: Vec<f64>,
    values: Vec<f64x2>,
    start: usize,
    sum_mu2: f64,
    sum_mu_curve: Vec<f64x2>,
    sum_curve2: Vec<f64x2>,
    pushes_since_resync: usize,
    /// (time, slip) with decreasing slip: the front is the window's largest.
    slip_maxima: VecDeque<(f64, f64)>,
    /// Time of the first sample since the window was last empty.
    filling_since_s: Option<f64>,
    newest_s: f64,
}

impl RecognitionWindow {
    pub fn new(roads: &[Road], window_s: f64) -> Self {
        let curves = RoadCurves::new(roads);
        let vectors = curves.vectors();
        Self {
            window_s,
            curves,
            times: Vec::new(),
            mus: Vec::new(),
            values: Vec::new(),
            start: 0,
            sum_mu2: 0.0,
            sum_mu_curve: vec![f64x2::ZERO; vectors],
            sum_curve2: vec![f64x2::ZERO; vectors],
            pushes_since_resync: 0,
            slip_maxima: VecDeque::new(),
            filling_since_s: None,
            newest_s: f64::NEG_INFINITY,
        }
    }

    pub fn len(&self) -> usize {
        self.times.len() - self.start
    }

    pub fn is_empty(&self) -> bool {
        self.start == self.times.len()
    }

    /// Drops samples older than `now_s − T`.
    pub fn evict_before(&mut self, now_s: f64) {
        let oldest_kept = now_s - self.window_s;
        let vectors = self.curves.vectors();
        while self.times.get(self.start).is_some_and(|&t| t < oldest_kept) {
            let mu = self.mus[self.start];
            self.sum_mu2 -= mu * mu;
            let m = f64x2::splat(mu);
            let curve = &self.values[self.start * vectors..(self.start + 1) * vectors];
            let sums = self.sum_mu_curve.iter_mut().zip(&mut self.sum_curve2);
            for ((smc, sc2), &b) in sums.zip(curve) {
                *smc -= m * b;
                *sc2 -= b * b;
            }
            self.start += 1;
        }
        while self
            .slip_maxima
            .front()
            .is_some_and(|&(t, _)| t < oldest_kept)
        {
            self.slip_maxima.pop_front();
        }
        if self.is_empty() {
            self.filling_since_s = None;
        }
        if self.start >= COMPACT_MIN_SAMPLES && 2 * self.start >= self.times.len() {
            self.times.drain(..self.start);
            self.mus.drain(..self.start);
            self.values.drain(..self.start * vectors);
            self.start = 0;
        }
    }

    /// Adds a sample (slip ≥ 0, friction magnitude) at `time_s` and evicts what fell out.
    pub fn push(&mut self, time_s: f64, slip: f64, mu_abs: f64) {
        self.filling_since_s.get_or_insert(time_s);
        self.newest_s = time_s;
        self.times.push(time_s);
        self.mus.push(mu_abs);
        let at = self.values.len();
        self.values.resize(at + self.curves.vectors(), f64x2::ZERO);
        let curve = &mut self.values[at..];
        self.curves.eval(slip, curve);
        while self.slip_maxima.back().is_some_and(|&(_, s)| s <= slip) {
            self.slip_maxima.pop_back();
        }
        self.slip_maxima.push_back((time_s, slip));
        self.sum_mu2 += mu_abs * mu_abs;
        let m = f64x2::splat(mu_abs);
        let sums = self.sum_mu_curve.iter_mut().zip(&mut self.sum_curve2);
        for ((smc, sc2), &b) in sums.zip(&*curve) {
            *smc += m * b;
            *sc2 += b * b;
        }
        self.evict_before(time_s);
        self.pushes_since_resync += 1;
        if self.pushes_since_resync >= RESYNC_INTERVAL {
            self.resync();
        }
    }

    /// Recomputes the running sums exactly from the stored samples.
    pub fn resync(&mut self) {
        let vectors = self.curves.vectors();
        self.sum_mu2 = 0.0;
        self.sum_mu_curve.fill(f64x2::ZERO);
        self.sum_curve2.fill(f64x2::ZERO);
        let live = self.values[self.start * vectors..].chunks_exact(vectors.max(1));
        for (&mu, curve) in self.mus[self.start..].iter().zip(live) {
            self.sum_mu2 += mu * mu;
            let m = f64x2::splat(mu);
            let sums = self.sum_mu_curve.iter_mut().zip(&mut self.sum_curve2);
            for ((smc, sc2), &b) in sums.zip(curve) {
                *smc += m * b;
                *sc2 += b * b;
            }
        }
        self.pushes_since_resync = 0;
    }

    /// `N·(σ²)ʲ`, the un-normalised Eq. (14), from the running sums.
    fn squared_error(&self, road: usize) -> f64 {
        self.sum_mu2 - 2.0 * lane(&self.sum_mu_curve, road) + lane(&self.sum_curve2, road)
    }

    /// Mean squared error of road `j` over the window (Eq. 14).
    pub fn mse(&self, road: usize) -> f64 {
        (self.squared_error(road) / self.len() as f64).max(0.0)
    }

    /// The window's recognition; `None` when it is empty or there are no roads.
    ///
    /// The roads are ranked by `N·(σ²)ʲ`: the same order as Eq. (15), one division fewer per road.
    pub fn fit(&self) -> Option<WindowFit> {
        if self.is_empty() {
            return None;
        }
        let (mut best, mut best_e, mut second_e) = (None, f64::INFINITY, f64::INFINITY);
        let mu2 = f64x2::splat(self.sum_mu2);
        let sums = self.sum_mu_curve.iter().zip(&self.sum_curve2);
        for (v, (&smc, &sc2)) in sums.enumerate() {
            let errors = mu2 - smc - smc + sc2;
            for (l, &e) in errors.as_array_ref().iter().enumerate() {
                let j = v * LANES + l;
                if j >= self.curves.len() {
                    break;
                }
                let e = e.max(0.0);
                if e < best_e {
                    second_e = best_e;
                    best_e = e;
                    best = Some(j);
                } else if e < second_e {
                    second_e = e;
                }
            }
        }
        let best_road = best?;
        let n = self.len();
        let per_sample = 1.0 / n as f64;
        let (scale, scale_residual, curve_energy) = self.scale_fit(best_road);
        Some(WindowFit {
            best_road,
            best_mse: best_e * per_sample,
            second_mse: second_e * per_sample,
            confidence: confidence(best_e, second_e),
            scale,
            scale_residual,
            curve_energy,
            samples: n,
            max_slip: self.max_slip(),
            full: self
                .filling_since_s
                .is_some_and(|since| self.newest_s - since >= self.window_s),
        })
    }

    /// The least-squares scale of `road`, its residual and the curve's energy `Σμʲ²`.
    fn scale_fit(&self, road: usize) -> (f64, f64, f64) {
        let sbb = lane(&self.sum_curve2, road);
        if sbb <= f64::MIN_POSITIVE {
            return (1.0, f64::INFINITY, sbb);
        }
        let smb = lane(&self.sum_mu_curve, road);
        let scale = smb / sbb;
        let residual = (self.sum_mu2 - smb * scale).max(0.0);
        (scale, residual, sbb)
    }

    /// The largest slip in the window; 0 when it is empty.
    pub fn max_slip(&self) -> f64 {
        self.slip_maxima.front().map_or(0.0, |&(_, s)| s)
    }
}

impl WindowFit {
    /// Standard error of [`WindowFit::scale`]; `INFINITY` with fewer than two samples or
    /// a curve that is zero over the window.
    pub fn scale_std(&self) -> f64 {
        if self.samples < 2 || self.curve_energy <= f64::MIN_POSITIVE {
            return f64::INFINITY;
        }
        let dof = (self.samples - 1) as f64;
        (self.scale_residual / (self.curve_energy * dof)).sqrt()
    }
}

fn confidence(best_mse: f64, second_mse: f64) -> f64 {
    if second_mse.is_infinite() {
        1.0
    } else if second_mse <= 0.0 {
        0.0
    } else {
        (1.0 - best_mse / second_mse).clamp(0.0, 1.0)
    }
}

/// Eq. (14) computed directly: the reference for the running sums.
pub fn brute_force_mse(samples: &[(f64, f64)], roads: &[Road]) -> Vec<f64> {
    let n = samples.len() as f64;
    roads
        .iter()
        .map(|road| {
            samples
                .iter()
                .map(|&(s, mu)| (mu - road.mu(s)).powi(2))
                .sum::<f64>()
                / n
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::paper_road_table;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn noise_free_samples_of_each_road_recognise_it() {
        let roads = paper_road_table();
        for (j, road) in roads.iter().enumerate() {
            let mut window = RecognitionWindow::new(&roads, 0.2);
            for i in 0..200 {
                let s = 0.02 + 0.2 * i as f64 / 200.0;
                window.push(i as f64 * 1e-3, s, road.mu(s));
            }
            let fit = window.fit().unwrap();
            assert_eq!(fit.best_road, j, "{}", road.name);
            assert!(fit.best_mse < 1e-20);
            assert!((fit.scale - 1.0).abs() < 1e-9);
            assert!(fit.confidence > 0.999);
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn scale_is_recovered_for_a_scaled_curve() {
        let roads = paper_road_table();
        let mut window = RecognitionWindow::new(&roads, 1.0);
        for i in 0..100 {
            let s = 0.03 + i as f64 * 1e-3;
            window.push(i as f64 * 1e-3, s, 0.985 * roads[4].mu(s));
        }
        let fit = window.fit().unwrap();
        assert_eq!(fit.best_road, 4);
        assert!((fit.scale - 0.985).abs() < 1e-12);
        // An exact fit leaves only cancellation in Σμ² − k·Σμμʲ (~1e-14 of 100): std ≤ 1e-6.
        assert!(fit.scale_std() < 1e-6, "{}", fit.scale_std());
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn window_holds_exactly_the_last_t_seconds() {
        let roads = paper_road_table();
        let mut window = RecognitionWindow::new(&roads, 0.05);
        for i in 0..1000 {
            window.push(i as f64 * 0.01, 0.1, 0.5);
        }
        // Times 9.94, 9.95, .., 9.99 are ≥ 9.99 − 0.05 (up to rounding at the edge).
        assert!((5..=6).contains(&window.len()), "{}", window.len());
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn the_window_is_full_after_t_seconds_without_a_break() {
        let roads = paper_road_table();
        let mut window = RecognitionWindow::new(&roads, 0.1);
        let fill = |w: &RecognitionWindow| w.fit().map(|f| f.full);
        // Pushes every 10 ms from t = 1.0: full once t − 1.0 ≥ 0.1 s.
        for i in 0..=9 {
            window.push(1.0 + i as f64 * 0.01, 0.1, 0.5);
            assert_eq!(fill(&window), Some(false), "t = {}", 1.0 + i as f64 * 0.01);
        }
        window.push(1.1, 0.1, 0.5);
        assert_eq!(fill(&window), Some(true));
        // A break longer than T empties the window; it must fill again.
        window.evict_before(2.0);
        assert!(window.is_empty());
        window.push(2.0, 0.1, 0.5);
        assert_eq!(fill(&window), Some(false));
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn drift_stays_bounded_over_a_long_run() {
        let roads = paper_road_table();
        let mut window = RecognitionWindow::new(&roads, 0.2);
        let mut all = Vec::new();
        let mut state = 12345u64;
        for i in 0..2_000_000usize {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let r = (state >> 11) as f64 / (1u64 << 53) as f64;
            let (s, mu) = (r * 0.3, 0.2 + 1.5 * r * r);
            window.push(i as f64 * 1e-3, s, mu);
            all.push((s, mu));
        }
        let kept = &all[all.len() - window.len()..];
        let want = brute_force_mse(kept, &roads);
        for (j, w) in want.iter().enumerate() {
            assert!(
                (window.mse(j) - w).abs() < 1e-12,
                "road {j}: {} vs {w}",
                window.mse(j)
            );
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn confidence_edges() {
        assert_eq!(confidence(0.0, f64::INFINITY), 1.0);
        assert_eq!(confidence(0.0, 0.0), 0.0);
        assert!((confidence(1.0, 4.0) - 0.75).abs() < 1e-15);
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        #[test]
        fn incremental_window_equals_brute_force(
            samples in proptest::collection::vec((0.0f64..1.0, 0.0f64..2.0, 0.0f64..0.02), 1..600),
            window_s in 0.005f64..0.5,
        ) {
            let roads = paper_road_table();
            let mut window = RecognitionWindow::new(&roads, window_s);
            let mut t = 0.0;
            let mut kept: VecDeque<(f64, f64, f64)> = VecDeque::new();
            for (s, mu, dt) in samples {
                t += dt;
                window.push(t, s, mu);
                kept.push_back((t, s, mu));
                while kept.front().is_some_and(|&(tk, _, _)| tk < t - window_s) {
                    kept.pop_front();
                }
                let pairs: Vec<(f64, f64)> = kept.iter().map(|&(_, s, mu)| (s, mu)).collect();
                let want = brute_force_mse(&pairs, &roads);
                proptest::prop_assert_eq!(window.len(), kept.len());
                let max_slip = kept.iter().map(|&(_, s, _)| s).fold(0.0, f64::max);
                proptest::prop_assert_eq!(window.max_slip(), max_slip);
                for (j, w) in want.iter().enumerate() {
                    proptest::prop_assert!((window.mse(j) - w).abs() < 1e-9, "road {}: {} vs {}", j, window.mse(j), w);
                }
            }
        }
    }
}
