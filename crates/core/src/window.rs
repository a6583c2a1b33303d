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
//! - Memory is O(window × roads); nothing is allocated per sample once it is full.

use std::collections::VecDeque;

use crate::road::Road;

/// How many pushes between exact recomputations of the running sums.
pub const RESYNC_INTERVAL: usize = 4096;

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
    /// Standard error of `scale`; `INFINITY` with fewer than two samples.
    pub scale_std: f64,
    pub samples: usize,
}

#[derive(Debug, Clone)]
pub struct RecognitionWindow {
    window_s: f64,
    roads: Vec<Road>,
    time_s: VecDeque<f64>,
    mu: VecDeque<f64>,
    /// μʲ(sᵢ), `roads.len()` values per sample.
    curve_mu: VecDeque<f64>,
    sum_mu2: f64,
    sum_mu_curve: Vec<f64>,
    sum_curve2: Vec<f64>,
    pushes_since_resync: usize,
}

impl RecognitionWindow {
    pub fn new(roads: &[Road], window_s: f64) -> Self {
        Self {
            window_s,
            roads: roads.to_vec(),
            time_s: VecDeque::new(),
            mu: VecDeque::new(),
            curve_mu: VecDeque::new(),
            sum_mu2: 0.0,
            sum_mu_curve: vec![0.0; roads.len()],
            sum_curve2: vec![0.0; roads.len()],
            pushes_since_resync: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.mu.len()
    }

    pub fn is_empty(&self) -> bool {
        self.mu.is_empty()
    }

    /// Drops samples older than `now_s − T`.
    pub fn evict_before(&mut self, now_s: f64) {
        let oldest_kept = now_s - self.window_s;
        while self.time_s.front().is_some_and(|&t| t < oldest_kept) {
            self.pop_front();
        }
    }

    /// Adds a sample (slip ≥ 0, friction magnitude) at `time_s` and evicts what fell out.
    pub fn push(&mut self, time_s: f64, slip: f64, mu_abs: f64) {
        self.time_s.push_back(time_s);
        self.mu.push_back(mu_abs);
        self.sum_mu2 += mu_abs * mu_abs;
        for (j, road) in self.roads.iter().enumerate() {
            let b = road.mu(slip);
            self.curve_mu.push_back(b);
            self.sum_mu_curve[j] += mu_abs * b;
            self.sum_curve2[j] += b * b;
        }
        self.evict_before(time_s);
        self.pushes_since_resync += 1;
        if self.pushes_since_resync >= RESYNC_INTERVAL {
            self.resync();
        }
    }

    fn pop_front(&mut self) {
        let (Some(_), Some(mu)) = (self.time_s.pop_front(), self.mu.pop_front()) else {
            return;
        };
        self.sum_mu2 -= mu * mu;
        for j in 0..self.roads.len() {
            let b = self.curve_mu.pop_front().unwrap_or(0.0);
            self.sum_mu_curve[j] -= mu * b;
            self.sum_curve2[j] -= b * b;
        }
    }

    /// Recomputes the running sums exactly from the stored samples.
    pub fn resync(&mut self) {
        let n_roads = self.roads.len();
        self.sum_mu2 = self.mu.iter().map(|m| m * m).sum();
        self.sum_mu_curve.iter_mut().for_each(|s| *s = 0.0);
        self.sum_curve2.iter_mut().for_each(|s| *s = 0.0);
        for (i, &mu) in self.mu.iter().enumerate() {
            for j in 0..n_roads {
                let b = self.curve_mu[i * n_roads + j];
                self.sum_mu_curve[j] += mu * b;
                self.sum_curve2[j] += b * b;
            }
        }
        self.pushes_since_resync = 0;
    }

    /// Mean squared error of road `j` over the window (Eq. 14).
    pub fn mse(&self, road: usize) -> f64 {
        let n = self.mu.len() as f64;
        let sum = self.sum_mu2 - 2.0 * self.sum_mu_curve[road] + self.sum_curve2[road];
        (sum / n).max(0.0)
    }

    /// The window's recognition; `None` when it is empty or there are no roads.
    pub fn fit(&self) -> Option<WindowFit> {
        if self.mu.is_empty() {
            return None;
        }
        let (mut best, mut best_mse, mut second_mse) = (None, f64::INFINITY, f64::INFINITY);
        for j in 0..self.roads.len() {
            let e = self.mse(j);
            if e < best_mse {
                second_mse = best_mse;
                best_mse = e;
                best = Some(j);
            } else if e < second_mse {
                second_mse = e;
            }
        }
        let best_road = best?;
        let n = self.mu.len();
        let (scale, scale_std) = self.scale_fit(best_road, n);
        Some(WindowFit {
            best_road,
            best_mse,
            second_mse,
            confidence: confidence(best_mse, second_mse),
            scale,
            scale_std,
            samples: n,
        })
    }

    fn scale_fit(&self, road: usize, n: usize) -> (f64, f64) {
        let sbb = self.sum_curve2[road];
        if sbb <= f64::MIN_POSITIVE {
            return (1.0, f64::INFINITY);
        }
        let scale = self.sum_mu_curve[road] / sbb;
        if n < 2 {
            return (scale, f64::INFINITY);
        }
        let residual = (self.sum_mu2 - self.sum_mu_curve[road] * scale).max(0.0);
        (scale, (residual / (n - 1) as f64 / sbb).sqrt())
    }

    /// The running sums `(Σμ², Σμ·μʲ, Σμʲ²)`, for checking drift.
    pub fn sums(&self) -> (f64, &[f64], &[f64]) {
        (self.sum_mu2, &self.sum_mu_curve, &self.sum_curve2)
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
        assert!(fit.scale_std < 1e-6, "{}", fit.scale_std);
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
                for (j, w) in want.iter().enumerate() {
                    proptest::prop_assert!((window.mse(j) - w).abs() < 1e-9, "road {}: {} vs {}", j, window.mse(j), w);
                }
            }
        }
    }
}
