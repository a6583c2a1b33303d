//! The road table's Burckhardt curves (Eq. 13), evaluated for all roads at once.
//!
//! Contract:
//! - [`RoadVector::mu`], over [`RoadCurves::vectors`], gives `μʲ(s) = c1ʲ·(1 − e^(−c2ʲ·s)) − c3ʲ·s`
//!   for every road j, [`LANES`] roads per [`Lanes`] vector, agreeing with [`crate::Road::mu`]
//!   to a relative 1e-15 (a test sweeps the paper's table, and an extra road, over the slip
//!   range).
//! - It is the recognition window's inner loop: one curve value per road per sample.
//!   The roads go through `wide`'s portable SIMD instead of one libm `exp` per road. The
//!   vector's width is the build's: four roads per vector where the build enables AVX (the
//!   native builds, `.cargo/config.toml`), two with SSE2 or wasm simd128, plain arrays
//!   otherwise. Each road's value is computed by the same operations in two and four
//!   lanes, so the width changes the speed, not a single bit of the result (a test checks
//!   the bits; the end-to-end test checks the CLI's report against the browser's). No
//!   fused multiply-add is enabled anywhere, for the same reason.
//! - The exponential is [`VectorExp`]: `wide`'s `exp`, operation for operation, so the same
//!   bits on the curves' domain x = −c2·s ≤ 0 (a test checks it bit for bit, and within two
//!   ulp of libm), without the range checks that domain does not need, and with its
//!   constants read from memory: V8 rebuilds every vector constant inside the loop with
//!   three instructions, where a load is one (see `docs/benchmarks.md`).
//! - Padding lanes (a table that does not fill its last vector, or the one vector of an
//!   empty table) have c1 = c2 = c3 = 0, so their curve is 0.

#[cfg(target_feature = "avx")]
mod width {
    /// One SIMD vector of road values: four roads with AVX.
    pub type Lanes = wide::f64x4;
    /// The same lanes as integers, for the exponent's bits.
    pub type IntLanes = wide::i64x4;
    pub const LANES: usize = 4;
}
#[cfg(not(target_feature = "avx"))]
mod width {
    /// One SIMD vector of road values: two roads with SSE2 or wasm simd128.
    pub type Lanes = wide::f64x2;
    /// The same lanes as integers, for the exponent's bits.
    pub type IntLanes = wide::i64x2;
    pub const LANES: usize = 2;
}
use width::IntLanes;
pub use width::{Lanes, LANES};

use crate::road::Road;

/// [`LANES`] roads' coefficients, one road per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadVector {
    c1: Lanes,
    c2: Lanes,
    c3: Lanes,
}

impl RoadVector {
    /// Padding lanes only: their curve is 0.
    const ZERO: Self = Self {
        c1: Lanes::ZERO,
        c2: Lanes::ZERO,
        c3: Lanes::ZERO,
    };

    /// The vector's roads' μ at `slip` (a splat of the slip), with the table's `exp`.
    #[inline]
    pub fn mu(&self, slip: Lanes, exp: &VectorExp) -> Lanes {
        self.c1 * (Lanes::ONE - exp.at(-self.c2 * slip)) - self.c3 * slip
    }
}

/// `e^x` for x ≤ 0, [`LANES`] at a time.
///
/// The operations of `wide`'s `exp` (Cody–Waite reduction by ln 2, a degree-13 polynomial
/// in Estrin's form, the power of two built in the exponent's bits), so for
/// −708.39 < x ≤ 0 the same bits. Below, where `wide` returns 0, this returns e^−708.39
/// (under 3e-308): a curve's `1 − e^x` is then 1 either way. The constants are held here,
/// built at run time, because a compile-time vector constant is rebuilt by V8 inside the
/// loop at each use.
#[derive(Debug, Clone, PartialEq)]
pub struct VectorExp {
    k: [Lanes; 17],
}

impl VectorExp {
    /// Where the argument is clamped: `wide`'s bound of its range.
    pub const LOWEST: f64 = -708.39;

    pub fn new() -> Self {
        let k = [
            Self::LOWEST,
            std::f64::consts::LOG2_E,
            0.693145751953125,          // ln 2, high part
            1.428_606_820_309_417_3e-6, // ln 2, low part
            1.0 / 6227020800.0,         // 1/13!
            1.0 / 479001600.0,
            1.0 / 39916800.0,
            1.0 / 3628800.0,
            1.0 / 362880.0,
            1.0 / 40320.0,
            1.0 / 5040.0,
            1.0 / 720.0,
            1.0 / 120.0,
            1.0 / 24.0,
            1.0 / 6.0,
            1.0 / 2.0,                   // 1/2!
            1023.0 + 4503599627370496.0, // the exponent's bias, plus 2^52
        ]
        .map(Lanes::splat);
        Self { k }
    }

    #[inline]
    pub fn at(&self, x: Lanes) -> Lanes {
        let k = &self.k;
        let x = x.fast_max(k[0]);
        let n = (x * k[1]).round();
        let r = n.mul_neg_add(k[2], x);
        let r = n.mul_neg_add(k[3], r);
        let r2 = r * r;
        let r4 = r2 * r2;
        let r8 = r4 * r4;
        let p = r8.mul_add(
            r4.mul_add(
                r.mul_add(k[4], k[5]),
                r2.mul_add(r.mul_add(k[6], k[7]), r.mul_add(k[8], k[9])),
            ),
            r4.mul_add(
                r2.mul_add(r.mul_add(k[10], k[11]), r.mul_add(k[12], k[13])),
                r2.mul_add(r.mul_add(k[14], k[15]), r),
            ),
        );
        // 2^n: n + bias sits in the low bits of n + bias + 2^52; shifted into the exponent.
        let bits = bytemuck::cast::<Lanes, IntLanes>(n + k[16]) << 52;
        (p + Lanes::ONE) * bytemuck::cast::<IntLanes, Lanes>(bits)
    }
}

impl Default for VectorExp {
    fn default() -> Self {
        Self::new()
    }
}

/// The coefficients of a road table, [`LANES`] roads per vector.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadCurves {
    roads: usize,
    vectors: Vec<RoadVector>,
    exp: VectorExp,
}

impl RoadCurves {
    pub fn new(roads: &[Road]) -> Self {
        let lane = |group: &[Road], pick: fn(&Road) -> f64| {
            Lanes::from(std::array::from_fn(|l| group.get(l).map_or(0.0, pick)))
        };
        let mut vectors: Vec<RoadVector> = roads
            .chunks(LANES)
            .map(|group| RoadVector {
                c1: lane(group, |r| r.c1),
                c2: lane(group, |r| r.c2),
                c3: lane(group, |r| r.c3),
            })
            .collect();
        if vectors.is_empty() {
            // An empty table still has one (zero) vector, so a sample's values are never
            // an empty slice.
            vectors.push(RoadVector::ZERO);
        }
        Self {
            roads: roads.len(),
            vectors,
            exp: VectorExp::new(),
        }
    }

    /// How many roads.
    pub fn len(&self) -> usize {
        self.roads
    }

    pub fn is_empty(&self) -> bool {
        self.roads == 0
    }

    /// The roads [`LANES`] at a time, road j in lane `j % LANES` of vector `j / LANES`; at
    /// least one vector.
    pub fn vectors(&self) -> &[RoadVector] {
        &self.vectors
    }

    /// The exponential the curves are evaluated with.
    pub fn exp(&self) -> &VectorExp {
        &self.exp
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::paper_road_table;

    /// Road j's value in a vector layout: lane `j % LANES` of vector `j / LANES`.
    fn lane(values: &[Lanes], road: usize) -> f64 {
        values
            .get(road / LANES)
            .map_or(f64::NAN, |v| v.as_array_ref()[road % LANES])
    }
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test;

    /// The curves' arguments: x = −c2·s for the paper's c2 (up to 306, ice) and slips in
    /// [0, 1], a sweep down to wide's bound, and the bound's neighbours.
    fn exp_arguments() -> impl Iterator<Item = f64> {
        let sweep = (0..=200_000).map(|i| VectorExp::LOWEST * i as f64 / 200_000.0);
        let curves = paper_road_table()
            .into_iter()
            .flat_map(|road| (0..=1000).map(move |i| -road.c2 * (i as f64 / 1000.0)));
        let edges = [-0.0, -1e-300, -5e-324, VectorExp::LOWEST + 1e-9, -708.0];
        sweep.chain(curves).chain(edges)
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn vector_exp_gives_wides_bits_on_the_curves_domain() {
        let exp = VectorExp::new();
        for x in exp_arguments().filter(|&x| x > VectorExp::LOWEST) {
            let got = exp.at(Lanes::splat(x)).as_array_ref()[0];
            let want = Lanes::splat(x).exp().as_array_ref()[0];
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "x = {x:e}: {got:e} against {want:e}"
            );
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn vector_exp_is_within_two_ulp_of_libm_on_the_curves_domain() {
        let exp = VectorExp::new();
        let mut worst = 0.0f64;
        for x in exp_arguments().filter(|&x| x > VectorExp::LOWEST) {
            let got = exp.at(Lanes::splat(x)).as_array_ref()[0];
            let want = x.exp();
            worst = worst.max(((got - want) / want).abs());
        }
        // One ulp is at most 2^-52 ≈ 2.2e-16 relative. libm (glibc natively, Rust's libm
        // port in wasm) and wide are each within about an ulp of e^x, so they differ by two
        // at most: 4.5e-16 (measured: 2.2e-16 natively, 3.1e-16 in wasm).
        assert!(worst <= 4.5e-16, "worst relative error {worst:e}");
        assert_eq!(exp.at(Lanes::ZERO), Lanes::ONE);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn below_its_bound_vector_exp_is_negligible_where_wide_gives_zero() {
        let exp = VectorExp::new();
        for x in [VectorExp::LOWEST, -709.0, -1000.0, -306.39 * 10.0, -1e300] {
            let got = exp.at(Lanes::splat(x)).as_array_ref()[0];
            assert_eq!(Lanes::splat(x).exp().as_array_ref()[0], 0.0, "wide at {x}");
            // e^−708.39 ≈ 2.5e-308: positive, and too small to change a curve's 1 − e^x.
            assert!(got > 0.0 && got < 3e-308, "x = {x}: {got:e}");
            assert_eq!(1.0 - got, 1.0);
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn curves_agree_with_each_roads_formula() {
        // Seven roads: three full vectors and a padded one.
        let mut roads = paper_road_table();
        roads.push(Road::new("sticky", 1.5, 4000.0, 0.9));
        let curves = RoadCurves::new(&roads);
        assert_eq!(
            (curves.len(), curves.vectors().len()),
            (7, 7usize.div_ceil(LANES))
        );
        // The window's path: each vector's curves at a splat of the slip.
        for i in 0..=1000 {
            let s = i as f64 / 1000.0;
            let out: Vec<Lanes> = curves
                .vectors()
                .iter()
                .map(|v| v.mu(Lanes::splat(s), curves.exp()))
                .collect();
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

    /// The vector width must not change a bit of any road's value: the native build
    /// (four lanes with AVX) and the browser's (two) then identify alike. This checks
    /// `wide`'s formula in both widths; [`VectorExp`] gives `wide`'s bits in the build's
    /// width (four natively, two in the wasm tests), so it is the same in both too.
    #[cfg_attr(not(target_arch = "wasm32"), test)]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn two_and_four_lanes_give_the_same_bits() {
        use wide::{f64x2, f64x4};
        let mut roads = paper_road_table();
        roads.push(Road::new("sticky", 1.5, 4000.0, 0.9));
        let mu2 = |r: &[Road], s: f64| {
            let c = |f: fn(&Road) -> f64| f64x2::from([f(&r[0]), f(&r[1])]);
            let (c1, c2, c3, s) = (c(|r| r.c1), c(|r| r.c2), c(|r| r.c3), f64x2::splat(s));
            (c1 * (f64x2::ONE - (-c2 * s).exp()) - c3 * s).to_array()
        };
        let mu4 = |r: &[Road], s: f64| {
            let c = |f: fn(&Road) -> f64| f64x4::from([f(&r[0]), f(&r[1]), f(&r[2]), f(&r[3])]);
            let (c1, c2, c3, s) = (c(|r| r.c1), c(|r| r.c2), c(|r| r.c3), f64x4::splat(s));
            (c1 * (f64x4::ONE - (-c2 * s).exp()) - c3 * s).to_array()
        };
        for i in 0..=2000 {
            let s = i as f64 / 2000.0;
            let two: Vec<u64> = roads
                .chunks(2)
                .take(3)
                .flat_map(|r| mu2(r, s))
                .map(f64::to_bits)
                .collect();
            let four: Vec<u64> = [&roads[0..4], &roads[2..6]]
                .iter()
                .flat_map(|r| mu4(r, s))
                .map(f64::to_bits)
                .collect();
            // Lanes 0-3 of the first four-lane vector and lanes 2-3 of the second are roads 0-5.
            let four_in_road_order: Vec<u64> =
                four[..4].iter().chain(&four[6..8]).copied().collect();
            assert_eq!(two, four_in_road_order, "s = {s}");
        }
    }
}
