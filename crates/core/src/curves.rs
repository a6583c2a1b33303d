//! The road table's Burckhardt curves (Eq. 13), evaluated for all roads at once.
//!
//! Contract:
//! - [`RoadPair::mu`], over [`RoadCurves::pairs`], gives `μʲ(s) = c1ʲ·(1 − e^(−c2ʲ·s)) − c3ʲ·s` for every road j,
//!   two roads per [`f64x2`] lane pair, agreeing with [`crate::Road::mu`] to a relative
//!   1e-15 (a test sweeps the paper's table, and an extra road, over the slip range).
//! - It is the recognition window's inner loop: one curve value per road per sample.
//!   The roads go through `wide`'s portable SIMD (SSE2 natively, simd128 in wasm when
//!   the build enables it, plain arrays otherwise) instead of one libm `exp` per road.
//!   `wide`'s `exp` is within two ulp of libm on the curves' domain, x = −c2·s ≤ 0 (a
//!   test checks it); it returns 0 below x ≈ −708, where the true value is under 3e-308.
//! - Padding lanes (an odd number of roads, or the one vector of an empty table) have
//!   c1 = c2 = c3 = 0, so their curve is 0.

use wide::f64x2;

use crate::road::Road;

/// Roads per SIMD vector.
pub const LANES: usize = 2;

/// Two roads' coefficients, one road per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadPair {
    c1: f64x2,
    c2: f64x2,
    c3: f64x2,
}

impl RoadPair {
    /// Two padding lanes: their curve is 0.
    const ZERO: Self = Self {
        c1: f64x2::ZERO,
        c2: f64x2::ZERO,
        c3: f64x2::ZERO,
    };

    /// Both roads' μ at `slip` (a splat of the slip).
    #[inline]
    pub fn mu(&self, slip: f64x2) -> f64x2 {
        self.c1 * (f64x2::ONE - (-self.c2 * slip).exp()) - self.c3 * slip
    }
}

/// The coefficients of a road table, two roads per vector.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadCurves {
    roads: usize,
    pairs: Vec<RoadPair>,
}

impl RoadCurves {
    pub fn new(roads: &[Road]) -> Self {
        let lane = |pair: &[Road], pick: fn(&Road) -> f64| {
            f64x2::from(std::array::from_fn(|l| pair.get(l).map_or(0.0, pick)))
        };
        let mut pairs: Vec<RoadPair> = roads
            .chunks(LANES)
            .map(|pair| RoadPair {
                c1: lane(pair, |r| r.c1),
                c2: lane(pair, |r| r.c2),
                c3: lane(pair, |r| r.c3),
            })
            .collect();
        if pairs.is_empty() {
            // An empty table still has one (zero) vector, so a sample's values are never
            // an empty slice.
            pairs.push(RoadPair::ZERO);
        }
        Self {
            roads: roads.len(),
            pairs,
        }
    }

    /// How many roads.
    pub fn len(&self) -> usize {
        self.roads
    }

    pub fn is_empty(&self) -> bool {
        self.roads == 0
    }

    /// How many vectors hold one sample's curve values: `len / LANES`, rounded up, and
    /// at least one.
    pub fn vectors(&self) -> usize {
        self.pairs.len()
    }

    /// The roads two by two, road j in lane `j % LANES` of pair `j / LANES`.
    pub fn pairs(&self) -> &[RoadPair] {
        &self.pairs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::paper_road_table;

    /// Road j's value in a vector layout: lane `j % LANES` of vector `j / LANES`.
    fn lane(values: &[f64x2], road: usize) -> f64 {
        values
            .get(road / LANES)
            .map_or(f64::NAN, |v| v.as_array_ref()[road % LANES])
    }
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn simd_exp_is_within_two_ulp_of_libm_on_the_curves_domain() {
        let mut worst = 0.0f64;
        for i in 0..=200_000 {
            let x = -708.0 * i as f64 / 200_000.0;
            let got = f64x2::splat(x).exp().as_array_ref()[0];
            let want = x.exp();
            worst = worst.max(((got - want) / want).abs());
        }
        // One ulp is at most 2^-52 ≈ 2.2e-16 relative. libm (glibc natively, Rust's libm
        // port in wasm) and wide are each within about an ulp of e^x, so they differ by two
        // at most: 4.5e-16 (measured: 2.2e-16 natively, 3.1e-16 in wasm).
        assert!(worst <= 4.5e-16, "worst relative error {worst:e}");
        assert_eq!(f64x2::ZERO.exp(), f64x2::ONE);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn curves_agree_with_each_roads_formula() {
        // Seven roads: three full vectors and a padded one.
        let mut roads = paper_road_table();
        roads.push(Road::new("sticky", 1.5, 4000.0, 0.9));
        let curves = RoadCurves::new(&roads);
        assert_eq!((curves.len(), curves.vectors()), (7, 4));
        // The window's path: each pair's curves at a splat of the slip.
        let pairs = curves.pairs();
        assert_eq!(pairs.len(), 4);
        for i in 0..=1000 {
            let s = i as f64 / 1000.0;
            let out: Vec<f64x2> = pairs.iter().map(|p| p.mu(f64x2::splat(s))).collect();
            for (j, road) in roads.iter().enumerate() {
                let want = road.mu(s);
                let tolerance = 1e-15 * want.abs().max(road.c1);
                assert!(
                    (lane(&out, j) - want).abs() <= tolerance,
                    "{} at s = {s}",
                    road.name
                );
            }
            // The padding lane is 0, and there is nothing past the table.
            assert_eq!(lane(&out, 7), 0.0);
            assert!(lane(&out, 8).is_nan());
        }
    }
}
