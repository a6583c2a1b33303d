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
//! - The window's largest slip and largest |μ| are kept by monotonic queues (amortised
//!   O(1)): how far up the curves the samples reach, which says how far a fitted scale
//!   can be trusted, and the certain lower bound on μmax.
//! - [`RecognitionWindow::band`] is the μmax range of the roads and scales the window
//!   cannot tell apart within its noise ([`MuMaxBand`]), from the same sums.
//! - The samples live in contiguous buffers, compacted when their evicted front
//!   outgrows the live part. Memory is O(window × roads); nothing is allocated per
//!   sample once the window is full.
//! - The curves and the per-road sums are held [`LANES`] roads per SIMD vector
//!   ([`crate::curves`]), so a push costs a half (two lanes) or a quarter (four) of the
//!   arithmetic of one road at a time. The sums are `f64`; the curves' decay is `f32`
//!   (within ~2e-7 of the formula, see [`crate::curves`]), and a sample's curve values are
//!   stored, so its eviction subtracts exactly what its push added.

use crate::curves::{Lanes, RoadCurves, LANES};
use crate::numeric::non_negative;
use crate::road::{Road, RoadPeak};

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
    /// What the scale's standard error needs ([`ScaleSpread::std`]).
    pub scale_spread: ScaleSpread,
    pub samples: usize,
    /// The largest slip in the window.
    pub max_slip: f64,
    /// True once samples have entered without a break for at least T: the window
    /// then covers the whole of [t − T, t], not only its end.
    pub full: bool,
}

/// What the standard error of a fitted scale k needs: the residual `Σμ² − k·Σμ·μʲ`, the
/// curve's energy `Σμʲ²` and the number of samples. Kept raw, and the error computed only
/// when asked for: it costs a division and a square root, which every identification
/// update would pay, and only the CLI's `scale_std` column reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleSpread {
    residual: f64,
    curve_energy: f64,
    samples: usize,
}

impl ScaleSpread {
    /// The standard error of the scale; `INFINITY` with fewer than two samples or a curve
    /// that is zero over the window.
    pub fn std(&self) -> f64 {
        if self.samples < 2 || self.curve_energy <= f64::MIN_POSITIVE {
            return f64::INFINITY;
        }
        let dof = (self.samples - 1) as f64;
        (self.residual / (self.curve_energy * dof)).sqrt()
    }
}

/// One stored sample: its time and friction magnitude. Its curve values sit in
/// [`RecognitionWindow`]'s `values`.
#[derive(Debug, Clone, Copy)]
struct Stored {
    time_s: f64,
    mu: f64,
}

/// One vector's roads' running sums over the window: `Σμ·μʲ(s)` and `Σμʲ(s)²`.
#[derive(Debug, Clone, Copy)]
struct VectorSums {
    mu_curve: Lanes,
    curve2: Lanes,
}

impl VectorSums {
    const ZERO: Self = Self {
        mu_curve: Lanes::ZERO,
        curve2: Lanes::ZERO,
    };

    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn add(&mut self, mu: Lanes, curve: Lanes) {
        self.mu_curve += mu * curve;
        self.curve2 += curve * curve;
    }

    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn remove(&mut self, mu: Lanes, curve: Lanes) {
        self.mu_curve -= mu * curve;
        self.curve2 -= curve * curve;
    }
}

#[derive(Debug, Clone)]
pub struct RecognitionWindow {
    window_s: f64,
    curves: RoadCurves,
    /// The samples, oldest first from `start`, and in `values` each one's
    /// `curves.vectors()` vectors of μʲ(s). Compacted when the evicted front outgrows the
    /// live part (amortised O(1) per sample).
    samples: Vec<Stored>,
    values: Vec<Lanes>,
    start: usize,
    sum_mu2: f64,
    sums: Vec<VectorSums>,
    pushes_since_resync: usize,
    /// The window's largest slip and largest |μ|.
    slip_max: WindowMax,
    mu_max: WindowMax,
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
            samples: Vec::new(),
            values: Vec::new(),
            start: 0,
            sum_mu2: 0.0,
            sums: vec![VectorSums::ZERO; vectors],
            pushes_since_resync: 0,
            slip_max: WindowMax::default(),
            mu_max: WindowMax::default(),
            filling_since_s: None,
            newest_s: f64::NEG_INFINITY,
        }
    }

    pub fn len(&self) -> usize {
        self.samples.len() - self.start
    }

    pub fn is_empty(&self) -> bool {
        self.start == self.samples.len()
    }

    /// Drops samples older than `now_s − T`.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn evict_before(&mut self, now_s: f64) {
        let oldest_kept = now_s - self.window_s;
        let vectors = self.sums.len();
        // Sample i's curve values are `values[i·vectors..][..vectors]`, found by a product:
        // `chunks_exact` would divide for its length on every call, once per sample.
        while let Some(sample) = self.samples.get(self.start) {
            if sample.time_s >= oldest_kept {
                break;
            }
            self.sum_mu2 -= sample.mu * sample.mu;
            let m = Lanes::splat(sample.mu);
            let from = self.start * vectors;
            let curve = self.values.get(from..from + vectors).unwrap_or_default();
            for (sums, &b) in self.sums.iter_mut().zip(curve) {
                sums.remove(m, b);
            }
            self.start += 1;
        }
        self.slip_max.evict_before(oldest_kept);
        self.mu_max.evict_before(oldest_kept);
        if self.is_empty() {
            self.filling_since_s = None;
        }
        if self.start >= COMPACT_MIN_SAMPLES && 2 * self.start >= self.samples.len() {
            self.compact();
        }
    }

    /// Drops the evicted front of the buffers.
    #[cold]
    #[inline(never)]
    fn compact(&mut self) {
        self.samples.drain(..self.start);
        self.values.drain(..self.start * self.sums.len());
        self.slip_max.compact();
        self.mu_max.compact();
        self.start = 0;
    }

    /// Adds a sample (slip ≥ 0, friction magnitude) at `time_s` and evicts what fell out.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn push(&mut self, time_s: f64, slip: f64, mu_abs: f64) {
        self.filling_since_s.get_or_insert(time_s);
        self.newest_s = time_s;
        self.samples.push(Stored { time_s, mu: mu_abs });
        self.sum_mu2 += mu_abs * mu_abs;
        let m = Lanes::splat(mu_abs);
        let (values, mut sums) = (&mut self.values, self.sums.iter_mut());
        self.curves.mu(slip, |curve| {
            if let Some(sums) = sums.next() {
                sums.add(m, curve);
            }
            values.push(curve);
        });
        self.slip_max.push(time_s, slip);
        self.mu_max.push(time_s, mu_abs);
        self.evict_before(time_s);
        self.pushes_since_resync += 1;
        if self.pushes_since_resync >= RESYNC_INTERVAL {
            self.resync();
        }
    }

    /// Recomputes the running sums exactly from the stored samples.
    #[cold]
    #[inline(never)]
    pub fn resync(&mut self) {
        let vectors = self.sums.len();
        self.sum_mu2 = 0.0;
        self.sums.fill(VectorSums::ZERO);
        let live = self.values[self.start * vectors..].chunks_exact(vectors);
        for (sample, curve) in self.samples[self.start..].iter().zip(live) {
            self.sum_mu2 += sample.mu * sample.mu;
            let m = Lanes::splat(sample.mu);
            for (sums, &b) in self.sums.iter_mut().zip(curve) {
                sums.add(m, b);
            }
        }
        self.pushes_since_resync = 0;
    }

    /// Road j's `(Σμ·μʲ, Σμʲ²)`: lane `j % LANES` of vector `j / LANES`.
    fn road_sums(&self, road: usize) -> Option<(f64, f64)> {
        let sums = self.sums.get(road / LANES)?;
        let l = road % LANES;
        Some((
            sums.mu_curve.as_array_ref()[l],
            sums.curve2.as_array_ref()[l],
        ))
    }

    /// `N·(σ²)ʲ`, the un-normalised Eq. (14), from the running sums.
    fn squared_error(&self, road: usize) -> f64 {
        self.road_sums(road)
            .map_or(f64::NAN, |(smb, sbb)| self.sum_mu2 - 2.0 * smb + sbb)
    }

    /// Mean squared error of road `j` over the window (Eq. 14).
    pub fn mse(&self, road: usize) -> f64 {
        non_negative(self.squared_error(road) / self.len() as f64)
    }

    /// The window's recognition; `None` when it is empty or there are no roads.
    ///
    /// The roads are ranked by `N·(σ²)ʲ`: the same order as Eq. (15), one division fewer per road.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn fit(&self) -> Option<WindowFit> {
        if self.is_empty() {
            return None;
        }
        let (best_road, best_e, second_e) = self.two_best()?;
        let n = self.len();
        let per_sample = 1.0 / n as f64;
        let (scale, residual, curve_energy) = self.scale_fit(best_road);
        Some(WindowFit {
            best_road,
            best_mse: best_e * per_sample,
            second_mse: second_e * per_sample,
            confidence: confidence(best_e, second_e),
            scale,
            scale_spread: ScaleSpread {
                residual,
                curve_energy,
                samples: n,
            },
            samples: n,
            max_slip: self.max_slip(),
            full: self
                .filling_since_s
                .is_some_and(|since| self.newest_s - since >= self.window_s),
        })
    }

    /// The road with the least `N·(σ²)ʲ`, that error and the runner-up's (`INFINITY` with
    /// one road); `None` without roads. The first of equal errors wins.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn two_best(&self) -> Option<(usize, f64, f64)> {
        let (mut best, mut best_e, mut second_e) = (None, f64::INFINITY, f64::INFINITY);
        let mu2 = Lanes::splat(self.sum_mu2);
        let roads = self.curves.len();
        for (v, sums) in self.sums.iter().enumerate() {
            let errors = (mu2 - sums.mu_curve - sums.mu_curve + sums.curve2).to_array();
            let first = v * LANES;
            for (l, &e) in errors.iter().enumerate().take(roads.saturating_sub(first)) {
                let e = non_negative(e);
                if e < best_e {
                    second_e = best_e;
                    best_e = e;
                    best = Some(first + l);
                } else if e < second_e {
                    second_e = e;
                }
            }
        }
        best.map(|j| (j, best_e, second_e))
    }

    /// The least-squares scale of `road`, its residual and the curve's energy `Σμʲ²`.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn scale_fit(&self, road: usize) -> (f64, f64, f64) {
        let Some((smb, sbb)) = self.road_sums(road) else {
            return (1.0, f64::INFINITY, 0.0);
        };
        if sbb <= f64::MIN_POSITIVE {
            return (1.0, f64::INFINITY, sbb);
        }
        let scale = smb / sbb;
        let residual = non_negative(self.sum_mu2 - smb * scale);
        (scale, residual, sbb)
    }

    /// The largest slip in the window; 0 when it is empty.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn max_slip(&self) -> f64 {
        self.slip_max.max().unwrap_or(0.0)
    }

    /// The largest |μ| in the window; `None` when it is empty. The road's μmax is at
    /// least this (up to the noise in μ).
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn max_mu(&self) -> Option<f64> {
        self.mu_max.max()
    }

    /// The μmax range of the roads and scales the window cannot tell apart.
    ///
    /// Each road j, scaled by its least-squares k_j, leaves the residual
    /// `r_j = Σμ² − (Σμμʲ)²/Σμʲ²`. With σ² = r_best/(N − 1) (at least
    /// `noise_floor²`) the noise variance per sample and `m = correlation_samples` the
    /// samples over which the noise is correlated (the RLS memory), the roads with
    /// `r_j − r_best ≤ sigmas²·m·σ²` fit as well within the noise. Each adds
    /// `μmax_j·(k_j ± sigmas·sd_j)`, where `sd_j = √(m·σ²/Σμʲ²)` is k_j's standard error.
    /// The band is the hull of those, floored at the largest |μ| less `sigmas·σ`, and
    /// carries the largest s_op among those roads. `peaks[j]` is road j's peak; `None`
    /// for an empty window or no road.
    pub fn band(
        &self,
        peaks: &[RoadPeak],
        correlation_samples: f64,
        sigmas: f64,
        noise_floor: f64,
    ) -> Option<MuMaxBand> {
        let n = self.len();
        if n == 0 {
            return None;
        }
        // Each road's k_j = Σμμʲ/Σμʲ² and r_j = Σμ² − k_j·Σμμʲ, a vector of roads at a
        // time (two divisions for the paper's six roads); a curve that is zero over the
        // window has no fit (its Σμʲ² is not above zero, or its r not finite).
        let roads = self.curves.len().min(peaks.len());
        let mu2 = Lanes::splat(self.sum_mu2);
        let fit = |v: &VectorSums| {
            let k = v.mu_curve / v.curve2;
            (
                k.to_array(),
                (mu2 - k * v.mu_curve).to_array(),
                v.curve2.to_array(),
            )
        };
        let usable = |r: f64, c2: f64| r.is_finite() && c2 > f64::MIN_POSITIVE;
        let mut best = f64::INFINITY;
        for (v, sums) in self.sums.iter().enumerate() {
            let (_, r, c2) = fit(sums);
            for l in 0..LANES.min(roads.saturating_sub(v * LANES)) {
                if usable(r[l], c2[l]) {
                    best = best.min(non_negative(r[l]));
                }
            }
        }
        if !best.is_finite() {
            return None;
        }
        let variance = (best / n.saturating_sub(1).max(1) as f64).max(noise_floor * noise_floor);
        let m = correlation_samples.max(1.0);
        let threshold = sigmas * sigmas * m * variance;
        let (mut lo, mut hi, mut widest) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for (v, sums) in self.sums.iter().enumerate() {
            let (k, r, c2) = fit(sums);
            for l in 0..LANES.min(roads.saturating_sub(v * LANES)) {
                if !(usable(r[l], c2[l]) && non_negative(r[l]) - best <= threshold) {
                    continue;
                }
                let Some(peak) = peaks.get(v * LANES + l) else {
                    continue;
                };
                let sd = (m * variance / c2[l]).sqrt();
                lo = lo.min(peak.mu_max * (k[l] - sigmas * sd));
                hi = hi.max(peak.mu_max * (k[l] + sigmas * sd));
                widest = widest.max(peak.optimal_slip);
            }
        }
        let seen = self.max_mu().unwrap_or(0.0) - sigmas * variance.sqrt();
        let lo = lo.max(seen).max(0.0);
        Some(MuMaxBand {
            lo,
            hi: hi.max(lo),
            widest_optimal_slip: widest,
        })
    }
}

/// A μmax range: what the window's samples allow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuMaxBand {
    pub lo: f64,
    pub hi: f64,
    /// The largest s_op of the roads in the band: the slip the window must reach
    /// (a share of it) before every one of them has shown its peak.
    pub widest_optimal_slip: f64,
}

impl MuMaxBand {
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// The band widened to at least `half_width` either side of its middle.
    pub fn at_least(self, half_width: f64) -> Self {
        let mid = 0.5 * (self.lo + self.hi);
        Self {
            lo: self.lo.min(mid - half_width).max(0.0),
            hi: self.hi.max(mid + half_width),
            ..self
        }
    }

    /// The band stretched to hold `mu_max`.
    pub fn holding(self, mu_max: f64) -> Self {
        Self {
            lo: self.lo.min(mu_max),
            hi: self.hi.max(mu_max),
            ..self
        }
    }
}

/// A sliding window's maximum: (time, value) with decreasing values from `start`, so
/// the first is the largest. A new value retires every earlier one it is not below.
#[derive(Debug, Clone, Default)]
struct WindowMax {
    items: Vec<(f64, f64)>,
    start: usize,
}

impl WindowMax {
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn push(&mut self, time_s: f64, value: f64) {
        while self.items.len() > self.start && self.items.last().is_some_and(|&(_, v)| v <= value) {
            self.items.pop();
        }
        self.items.push((time_s, value));
    }

    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn evict_before(&mut self, oldest_kept: f64) {
        while self
            .items
            .get(self.start)
            .is_some_and(|&(t, _)| t < oldest_kept)
        {
            self.start += 1;
        }
    }

    fn compact(&mut self) {
        self.items.drain(..self.start);
        self.start = 0;
    }

    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn max(&self) -> Option<f64> {
        self.items.get(self.start).map(|&(_, v)| v)
    }
}

impl WindowFit {
    /// Standard error of [`WindowFit::scale`]; `INFINITY` with fewer than two samples or
    /// a curve that is zero over the window.
    pub fn scale_std(&self) -> f64 {
        self.scale_spread.std()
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

/// Eq. (14) computed directly, sample by sample, with the window's curve values
/// ([`RoadCurves::mu`]): the reference for the running sums.
pub fn brute_force_mse(samples: &[(f64, f64)], roads: &[Road]) -> Vec<f64> {
    let curves = RoadCurves::new(roads);
    let mut errors = vec![0.0; roads.len()];
    for &(s, mu) in samples {
        let mut road = 0;
        curves.mu(s, |values| {
            for &curve in values.as_array_ref() {
                if let Some(e) = errors.get_mut(road) {
                    *e += (mu - curve) * (mu - curve);
                }
                road += 1;
            }
        });
    }
    let n = samples.len() as f64;
    errors.into_iter().map(|e| e / n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curves::curve_error_bound;
    use crate::road::paper_road_table;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn noise_free_samples_of_each_road_recognise_it() {
        let roads = paper_road_table();
        for (j, road) in roads.iter().enumerate() {
            let mut window = RecognitionWindow::new(&roads, 0.2);
            let slips = (0..200).map(|i| 0.02 + 0.2 * i as f64 / 200.0);
            let mu: Vec<f64> = slips.clone().map(|s| road.mu(s)).collect();
            for (i, (s, &m)) in slips.zip(&mu).enumerate() {
                window.push(i as f64 * 1e-3, s, m);
            }
            let fit = window.fit().unwrap();
            assert_eq!(fit.best_road, j, "{}", road.name);
            // The samples are the formula's μ, the curve within δ of it: σ² ≤ δ², and
            // |k − 1| = |Σδ·μʲ|/Σμʲ² ≤ δ·Σ|μ|/Σμ² (to first order).
            let delta = curve_error_bound(road);
            assert!(
                fit.best_mse <= delta * delta,
                "{}: {:e}",
                road.name,
                fit.best_mse
            );
            let spread = mu.iter().sum::<f64>() / mu.iter().map(|m| m * m).sum::<f64>();
            assert!(
                (fit.scale - 1.0).abs() <= 1.01 * delta * spread,
                "{}",
                road.name
            );
            assert!(fit.confidence > 0.999);
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn scale_is_recovered_for_a_scaled_curve() {
        let roads = paper_road_table();
        let mut window = RecognitionWindow::new(&roads, 1.0);
        let slips = (0..100).map(|i| 0.03 + i as f64 * 1e-3);
        let curve: Vec<f64> = slips.clone().map(|s| roads[4].mu(s)).collect();
        for (i, (s, &c)) in slips.zip(&curve).enumerate() {
            window.push(i as f64 * 1e-3, s, 0.985 * c);
        }
        let fit = window.fit().unwrap();
        assert_eq!(fit.best_road, 4);
        // As in the noise-free test: |k − 0.985| ≤ 0.985·δ·Σ|μʲ|/Σμʲ² to first order.
        let spread = curve.iter().sum::<f64>() / curve.iter().map(|c| c * c).sum::<f64>();
        let delta = curve_error_bound(&roads[4]);
        assert!((fit.scale - 0.985).abs() <= 1.01 * 0.985 * delta * spread);
        // An exact fit leaves only cancellation in Σμ² − k·Σμμʲ (~1e-14 of 100): std ≤ 1e-6.
        assert!(fit.scale_std() < 1e-6, "{}", fit.scale_std());
    }

    /// The scale's standard error from the running sums against the textbook formula over
    /// the samples: k = Σμb/Σb², se = √(Σ(μ − k·b)² / ((N − 1)·Σb²)), b the window's curve.
    #[wasm_bindgen_test(unsupported = test)]
    fn scale_std_is_the_least_squares_standard_error() {
        let roads = paper_road_table();
        let curves = RoadCurves::new(&roads);
        let mut window = RecognitionWindow::new(&roads, 1.0);
        let (mut mu_b, mut b2, mut samples) = (0.0, 0.0, Vec::new());
        for i in 0..200 {
            let s = 0.02 + i as f64 * 1e-3;
            // 0.9 × wet asphalt with a deterministic ±0.005 ripple.
            let mu = 0.9 * roads[3].mu(s) + 0.01 * ((i * 7919) % 13) as f64 / 13.0 - 0.005;
            window.push(i as f64 * 1e-3, s, mu);
            let mut values = Vec::new();
            curves.mu(s, |v| values.extend(v.to_array()));
            let b = values[3];
            (mu_b, b2) = (mu_b + mu * b, b2 + b * b);
            samples.push((mu, b));
        }
        let fit = window.fit().unwrap();
        assert_eq!(fit.best_road, 3);
        let k = mu_b / b2;
        let rss: f64 = samples.iter().map(|&(mu, b)| (mu - k * b).powi(2)).sum();
        let want = (rss / (199.0 * b2)).sqrt();
        // Σμ² − k·Σμb cancels ~40 down to ~2e-3: 1e-9 relative leaves room for that.
        assert!((fit.scale - k).abs() <= 1e-12, "{} against {k}", fit.scale);
        let got = fit.scale_std();
        assert!(
            (got - want).abs() <= 1e-9 * want,
            "{got:e} against {want:e}"
        );
    }

    /// The band: past the peak only shapes like the true road's fit, so the band is narrow
    /// about its scaled μmax; on the curves' linear part most roads fit with some scale,
    /// so the band is wider.
    #[wasm_bindgen_test(unsupported = test)]
    fn the_band_is_narrow_past_the_peak_and_wide_on_the_linear_part() {
        let roads = paper_road_table();
        let peaks: Vec<_> = roads.iter().map(Road::peak).collect();
        let band = |from: f64, to: f64| {
            let mut window = RecognitionWindow::new(&roads, 1.0);
            for i in 0..200 {
                let s = from + (to - from) * i as f64 / 199.0;
                window.push(i as f64 * 1e-3, s, 0.9 * roads[3].mu(s));
            }
            // Noise-free samples: the floor sets σ = 0.01, correlated over 20 samples.
            window.band(&peaks, 20.0, 2.0, 0.01).unwrap()
        };
        let truth = 0.9 * peaks[3].mu_max;
        // Past the peak, wet asphalt's shape and the asphalts' and cement's (whose curves
        // differ by less than the noise over ten independent samples) scale to fit.
        let past = band(0.02, 0.3);
        assert!(past.lo <= truth && truth <= past.hi, "{past:?}");
        assert!(past.width() < 0.3, "{past:?}");
        // Below a sixth of s_op more roads, of more different μmax, scale to fit.
        let linear = band(0.005, 0.02);
        assert!(linear.lo <= truth && truth <= linear.hi, "{linear:?}");
        assert!(
            linear.width() > 2.0 * past.width(),
            "{linear:?} against {past:?}"
        );
        // The floor: the largest μ seen, less 2σ.
        assert!(
            linear.lo >= 0.9 * roads[3].mu(0.02) - 0.02 - 1e-12,
            "{linear:?}"
        );
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn window_holds_exactly_the_last_t_seconds() {
        let roads = paper_road_table();
        let mut window = RecognitionWindow::new(&roads, 0.05);
        for i in 0..1000 {
            window.push(i as f64 * 0.01, 0.1, 0.5);
        }
        // Times 9.94, 9.95, .., 9.99 are ≥ 9.99 − 0.05 (up to rounding at the edge).
        assert!((5..=6).contains(&window.len()), "{}", window.len());
    }

    #[wasm_bindgen_test(unsupported = test)]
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

    #[wasm_bindgen_test(unsupported = test)]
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

    #[wasm_bindgen_test(unsupported = test)]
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
            let mut kept = std::collections::VecDeque::<(f64, f64, f64)>::new();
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
                let max_mu = kept.iter().map(|&(_, _, mu)| mu).fold(f64::NEG_INFINITY, f64::max);
                proptest::prop_assert_eq!(window.max_mu(), Some(max_mu));
                for (j, w) in want.iter().enumerate() {
                    proptest::prop_assert!((window.mse(j) - w).abs() < 1e-9, "road {}: {} vs {}", j, window.mse(j), w);
                }
            }
        }
    }
}
