//! The road table's Burckhardt curves (Eq. 13), evaluated for all roads at once.
//!
//! Contract:
//! - [`RoadCurves::mu`] gives `μʲ(s) = c1ʲ·(1 − e^(−c2ʲ·s)) − c3ʲ·s` for every road j,
//!   [`LANES`] roads per [`Lanes`] vector, within about 1.9e-7·c1ʲ of [`crate::Road::mu`]
//!   (a test sweeps the paper's table, and an extra road, over the slip range, against the
//!   bound derived in `curve_error_bound`).
//! - It is the recognition window's inner loop: one curve value per road per sample. The
//!   decay `e^(−c2·s)` is computed in single precision ([`ExpF32`], [`EXP_LANES`] roads at
//!   a time), the rest in `f64`: 2e-7 is far below the few hundredths the measured μ it is
//!   compared with is good to. μmax, s_op and everything derived from the table stay in
//!   `f64`.
//! - The roads run several per vector: four `f64` lanes natively ([`crate::lanes`]: one
//!   AVX vector where the CPU has AVX, chosen at run time by the batch loops, else two
//!   SSE2 ones), two in wasm (`wide`'s simd128). Each road's value is computed by the same
//!   operations in every width, without fused multiply-adds, so the width changes the
//!   speed, not a bit of the result (the tests run the widths side by side; the
//!   end-to-end test checks the CLI's report against the browser's).
//! - The exponential is `wide`'s `f32` `exp`, operation for operation (the same bits on
//!   the curves' domain x = −c2·s ≤ 0, within an ulp of e^x; tests check both), without
//!   the range checks that domain does not need, and with its constants held in memory
//!   (V8 would rebuild a compile-time vector constant inside the loop at each use).
//! - Padding lanes (a table that does not fill its last vector, or the one vector of an
//!   empty table) have c1 = c2 = c3 = 0, so their curve is 0. A c2 beyond `f32`'s range is
//!   taken as `f32::MAX`, whose decay is 0 for any slip > 0, as the `f64` one is.

#[cfg(target_arch = "wasm32")]
mod width {
    /// One SIMD vector of road values: two roads in wasm simd128.
    pub type Lanes = wide::f64x2;
    /// Twice as many roads' exponentials, in single precision.
    pub type ExpLanes = wide::f32x4;
    pub const LANES: usize = 2;
}
#[cfg(not(target_arch = "wasm32"))]
mod width {
    /// Four roads' values: one AVX vector, or two SSE2 ones ([`crate::lanes`]).
    pub type Lanes = crate::lanes::F64x4;
    /// Twice as many roads' exponentials, in single precision.
    pub type ExpLanes = crate::lanes::F32x8;
    pub const LANES: usize = 4;
}
pub use width::{ExpLanes, Lanes, LANES};

use crate::road::Road;

/// How many roads one [`ExpLanes`] vector holds: two [`Lanes`] vectors' worth.
pub const EXP_LANES: usize = 2 * LANES;

/// [`LANES`] roads' coefficients, one road per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadVector {
    c1: Lanes,
    c3: Lanes,
}

impl RoadVector {
    /// Padding lanes only: their curve is 0.
    const ZERO: Self = Self {
        c1: Lanes::ZERO,
        c3: Lanes::ZERO,
    };

    /// The vector's roads' μ at `slip` (a splat of the slip), given their `e^(−c2·s)`.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn mu(&self, slip: Lanes, decay: Lanes) -> Lanes {
        self.c1 * (Lanes::ONE - decay) - self.c3 * slip
    }
}

/// `e^x` for x ≤ 0 in single precision, [`EXP_LANES`] at a time: `wide`'s `f32` `exp`
/// (Cody–Waite reduction by ln 2, a degree-7 polynomial, the power of two built in the
/// exponent's bits), without its range checks, which the curves' domain does not need.
/// Below [`ExpF32::LOWEST`] it returns e^−87.3 (1.4e-38, still a normal `f32`): a
/// curve's `1 − e^x` is then 1, as it is for e^x = 0.
///
/// The constants are held here, built at run time, because a compile-time vector constant
/// is rebuilt by V8 inside the loop at each use. The operations are written once, by
/// the macro `exp_f32_lanes`, for every width, so each lane's bits are the same in all of them.
#[derive(Debug, Clone, PartialEq)]
pub struct ExpF32 {
    k: [ExpLanes; EXP_CONSTANTS],
}

const EXP_CONSTANTS: usize = 12;

/// The constants of `exp_f32_lanes`, in its order; ln 2's parts as `wide` writes them.
#[allow(clippy::excessive_precision)]
const EXP_F32: [f32; EXP_CONSTANTS] = [
    ExpF32::LOWEST,
    std::f32::consts::LOG2_E,
    0.693359375,    // ln 2, high part
    -2.12194440e-4, // ln 2, low part
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    127.0 + 8388608.0, // the exponent's bias, plus 2^23
    1.0,
];

/// The exponential's operations, for one vector type `$v`.
macro_rules! exp_f32_lanes {
    ($name:ident, $v:ty) => {
        /// `e^x` for x ≤ 0 with [`EXP_F32`]'s constants splatted in `k`; see [`ExpF32`].
        #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
        #[cfg_attr(target_arch = "wasm32", inline)]
        #[allow(dead_code)]
        fn $name(k: &[$v; EXP_CONSTANTS], x: $v) -> $v {
            let x = x.fast_max(k[0]);
            let n = (x * k[1]).round();
            let r = n.mul_neg_add(k[2], x);
            let r = n.mul_neg_add(k[3], r);
            let r2 = r * r;
            let r4 = r2 * r2;
            let p = k[7]
                .mul_add(r, k[6])
                .mul_add(r2, k[9].mul_add(r, k[8]).mul_add(r4, k[5].mul_add(r, k[4])));
            let p = p.mul_add(r2, r);
            // 2^n: n + 127 sits in the low bits of n + 127 + 2^23; shifted into the exponent.
            (p + k[11]) * (n + k[10]).shifted_exponent()
        }
    };
}
exp_f32_lanes!(exp_f32x4, wide::f32x4);
exp_f32_lanes!(exp_f32x8, wide::f32x8);
#[cfg(not(target_arch = "wasm32"))]
exp_f32_lanes!(exp_lanes, crate::lanes::F32x8);

/// A vector's lanes' bits shifted left by 23 as integers, read back as floats.
trait ShiftedExponent {
    fn shifted_exponent(self) -> Self;
}

impl ShiftedExponent for wide::f32x4 {
    #[inline]
    fn shifted_exponent(self) -> Self {
        bytemuck::cast(bytemuck::cast::<Self, wide::i32x4>(self) << 23)
    }
}

impl ShiftedExponent for wide::f32x8 {
    #[inline]
    fn shifted_exponent(self) -> Self {
        bytemuck::cast(bytemuck::cast::<Self, wide::i32x8>(self) << 23)
    }
}

impl ExpF32 {
    /// Where the argument is clamped: e^x is still a normal `f32` there.
    pub const LOWEST: f32 = -87.3;

    pub fn new() -> Self {
        Self {
            k: EXP_F32.map(ExpLanes::splat),
        }
    }

    #[inline(always)]
    pub fn at(&self, x: ExpLanes) -> ExpLanes {
        #[cfg(not(target_arch = "wasm32"))]
        return exp_lanes(&self.k, x);
        #[cfg(target_arch = "wasm32")]
        return exp_f32x4(&self.k, x);
    }
}

impl Default for ExpF32 {
    fn default() -> Self {
        Self::new()
    }
}

/// One [`ExpLanes`] vector as the two [`Lanes`] vectors of its low and high lanes (exact).
#[cfg_attr(not(target_arch = "wasm32"), inline(always))]
#[cfg_attr(target_arch = "wasm32", inline)]
fn widen(v: ExpLanes) -> [Lanes; 2] {
    let a = v.to_array();
    [
        Lanes::from(std::array::from_fn(|l| f64::from(a[l]))),
        Lanes::from(std::array::from_fn(|l| f64::from(a[LANES + l]))),
    ]
}

/// The coefficients of a road table: c1 and c3 [`LANES`] roads per vector, c2 (in single
/// precision, for the exponential) [`EXP_LANES`] roads per vector.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadCurves {
    roads: usize,
    vectors: Vec<RoadVector>,
    c2: Vec<ExpLanes>,
    exp: ExpF32,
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
                c3: lane(group, |r| r.c3),
            })
            .collect();
        // c2 beyond f32's range is clamped to its largest, so c2·s is never ∞·0.
        let c2 = |r: &Road| r.c2.min(f64::from(f32::MAX)) as f32;
        let mut c2: Vec<ExpLanes> = roads
            .chunks(EXP_LANES)
            .map(|group| ExpLanes::from(std::array::from_fn(|l| group.get(l).map_or(0.0, c2))))
            .collect();
        if vectors.is_empty() {
            // An empty table still has one (zero) vector, so a sample's values are never
            // an empty slice.
            vectors.push(RoadVector::ZERO);
            c2.push(ExpLanes::ZERO);
        }
        Self {
            roads: roads.len(),
            vectors,
            c2,
            exp: ExpF32::new(),
        }
    }

    /// How many roads.
    pub fn len(&self) -> usize {
        self.roads
    }

    pub fn is_empty(&self) -> bool {
        self.roads == 0
    }

    /// How many [`Lanes`] vectors [`RoadCurves::mu`] gives: at least one.
    pub fn vectors(&self) -> usize {
        self.vectors.len()
    }

    /// Every road's μʲ(s), [`LANES`] roads per vector in table order (road j in lane
    /// `j % LANES` of the `j / LANES`-th call), passed to `each` one vector at a time.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn mu(&self, slip: f64, mut each: impl FnMut(Lanes)) {
        let s = Lanes::splat(slip);
        let x = -ExpLanes::splat(slip as f32);
        for (pair, c2) in self.vectors.chunks(2).zip(&self.c2) {
            let decays = widen(self.exp.at(*c2 * x));
            for (road_vector, decay) in pair.iter().zip(decays) {
                each(road_vector.mu(s, decay));
            }
        }
    }
}

/// How far a road's curve from [`RoadCurves::mu`] may be from its formula in `f64`
/// ([`Road::mu`]): the decay e^(−c2·s) ≤ 1 is within an ulp of f32 (2^-23) of its value at
/// x = −c2·s rounded to f32, and x's three roundings (c2, s, the product: 3·2^-24
/// relative) move e^x by at most |x|·e^x·3·2^-24 ≤ 3·2^-24/e; times c1, and the f64
/// arithmetic's last bits. The tests hold the curves to it.
#[cfg(test)]
pub(crate) fn curve_error_bound(road: &Road) -> f64 {
    const F32_ULP: f64 = 1.0 / 8_388_608.0;
    road.c1 * (F32_ULP + 1.2 * F32_ULP / 2.0) + 1e-15
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::paper_road_table;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// One ulp of an `f32` in [0.5, 1) and the upper end of its relative size: 2^-23.
    const F32_ULP: f64 = 1.0 / 8_388_608.0;

    /// The curves' arguments: x = −c2·s for the paper's c2 (up to 306, ice) and slips in
    /// [0, 1], a sweep down to the bound, and the bound's neighbours.
    fn exp_arguments() -> impl Iterator<Item = f32> {
        let sweep = (0..=200_000).map(|i| ExpF32::LOWEST * i as f32 / 200_000.0);
        let curves = paper_road_table()
            .into_iter()
            .flat_map(|road| (0..=1000).map(move |i| (-road.c2 * (i as f64 / 1000.0)) as f32));
        let edges = [-0.0, -1e-30, -1e-45, ExpF32::LOWEST + 1e-5, -87.0];
        sweep.chain(curves).chain(edges)
    }

    fn in_range() -> impl Iterator<Item = f32> {
        exp_arguments().filter(|&x| x > ExpF32::LOWEST)
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn exp_f32_gives_wides_bits_on_the_curves_domain() {
        let exp = ExpF32::new();
        for x in in_range() {
            let got = exp.at(ExpLanes::splat(x)).as_array_ref()[0];
            let want = wide::f32x4::splat(x).exp().as_array_ref()[0];
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "x = {x:e}: {got:e} against {want:e}"
            );
        }
    }

    /// The widths' code side by side: `wide`'s four lanes (the browser's), its eight, and
    /// natively the plain arrays' eight ([`crate::lanes`]) give every lane the same bits,
    /// so the native build and the browser's identify alike.
    #[wasm_bindgen_test(unsupported = test)]
    fn every_width_gives_the_same_bits() {
        use wide::{f32x4, f32x8};
        let (k4, k8) = (EXP_F32.map(f32x4::splat), EXP_F32.map(f32x8::splat));
        let xs: Vec<f32> = exp_arguments().chain([-1000.0, f32::MIN]).collect();
        let bits = |v: &mut dyn Iterator<Item = f32>| v.map(f32::to_bits).collect::<Vec<_>>();
        for chunk in xs.chunks_exact(8) {
            let lanes = <[f32; 8]>::try_from(chunk).unwrap();
            let eight = exp_f32x8(&k8, f32x8::from(lanes));
            let four = chunk.chunks_exact(4).flat_map(|c| {
                exp_f32x4(&k4, f32x4::from(<[f32; 4]>::try_from(c).unwrap())).to_array()
            });
            let four = bits(&mut four.into_iter());
            assert_eq!(bits(&mut eight.to_array().into_iter()), four, "{chunk:?}");
            #[cfg(not(target_arch = "wasm32"))]
            {
                let k = EXP_F32.map(crate::lanes::F32x8::splat);
                let arrays = exp_lanes(&k, crate::lanes::F32x8::from(lanes));
                assert_eq!(bits(&mut arrays.to_array().into_iter()), four, "{chunk:?}");
            }
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn exp_f32_is_within_an_ulp_of_the_exact_value_on_the_curves_domain() {
        let exp = ExpF32::new();
        let mut worst = 0.0f64;
        for x in in_range() {
            let got = f64::from(exp.at(ExpLanes::splat(x)).as_array_ref()[0]);
            let want = f64::from(x).exp(); // within 1e-16 of e^x: exact at this scale
            worst = worst.max(((got - want) / want).abs());
        }
        // An f32 is within half an ulp (≤ 2^-24 relative) of any value when rounded
        // correctly; the polynomial's truncation (r^8/8! ≤ 5e-9) and the reduction's
        // roundings add less than another half (measured: 8.3e-8, the same natively and in wasm).
        assert!(worst <= F32_ULP, "worst relative error {worst:e}");
        assert_eq!(exp.at(ExpLanes::ZERO), ExpLanes::ONE);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn below_its_bound_exp_f32_is_negligible() {
        let exp = ExpF32::new();
        for x in [
            ExpF32::LOWEST,
            -88.0,
            -1000.0,
            -306.39 * 10.0,
            f32::MIN,
            f32::NEG_INFINITY,
        ] {
            let got = exp.at(ExpLanes::splat(x)).as_array_ref()[0];
            // e^−87.3 ≈ 1.4e-38: a normal f32, and too small to change a curve's 1 − e^x.
            assert!(
                got > 0.0 && got < 1.5e-38 && got.is_normal(),
                "x = {x}: {got:e}"
            );
            assert_eq!(1.0 - f64::from(got), 1.0);
        }
    }

    /// Road j's value in the curves' order: lane `j % LANES` of vector `j / LANES`.
    fn lane(values: &[Lanes], road: usize) -> f64 {
        values
            .get(road / LANES)
            .map_or(f64::NAN, |v| v.as_array_ref()[road % LANES])
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn curves_agree_with_each_roads_formula() {
        // Seven roads: three full vectors and a padded one, in both widths.
        let mut roads = paper_road_table();
        roads.push(Road::new("sticky", 1.5, 4000.0, 0.9));
        let curves = RoadCurves::new(&roads);
        assert_eq!(
            (curves.len(), curves.vectors()),
            (7, 7usize.div_ceil(LANES))
        );
        for i in 0..=1000 {
            let s = i as f64 / 1000.0;
            let mut out = Vec::new();
            curves.mu(s, |v| out.push(v));
            assert_eq!(out.len(), curves.vectors());
            for (j, road) in roads.iter().enumerate() {
                // About 1.9e-7·c1 (measured: at most 0.27 of it).
                let tolerance = curve_error_bound(road);
                let (got, want) = (lane(&out, j), road.mu(s));
                assert!(
                    (got - want).abs() <= tolerance,
                    "{} at s = {s}: {got} against {want}",
                    road.name
                );
            }
            // The padding lane is 0, and there is nothing past the table.
            assert_eq!(lane(&out, 7), 0.0);
            assert!(lane(&out, 8).is_nan());
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn an_empty_table_gives_one_zero_vector_and_a_huge_c2_no_nan() {
        let curves = RoadCurves::new(&[]);
        let mut out = Vec::new();
        curves.mu(0.1, |v| out.push(v));
        assert_eq!(out, vec![Lanes::ZERO]);
        // c2 beyond f32's range: its f32 is clamped, so s = 0 gives 0, not ∞·0 = NaN.
        let curves = RoadCurves::new(&[Road::new("wall", 1.0, 1e300, 0.0)]);
        for (s, want) in [(0.0, 0.0), (1e-3, 1.0)] {
            let mut out = Vec::new();
            curves.mu(s, |v| out.push(v));
            assert_eq!(out[0].as_array_ref()[0], want, "s = {s}");
        }
    }
}
