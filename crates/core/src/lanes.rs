//! The road curves' vectors in native builds: four `f64` and eight `f32` lanes as plain
//! arrays, whose lane-wise operations the compiler turns into the widest vector
//! instructions the surrounding code is compiled for.
//!
//! Contract:
//! - Every operation is lane-wise IEEE arithmetic in the order written: `mul_add(a, b)` is
//!   `self·a + b` and `mul_neg_add(a, b)` is `b − self·a`, two roundings each (no fused
//!   multiply-add), `round` is to the nearest integer, ties to even, for |x| < 2²², and
//!   `fast_max(x, y)` is `x` where `x > y`, else `y`. So each lane's bits are the same
//!   whatever instructions run them, and the same as `wide`'s in the browser build (the
//!   tests in `curves` compare them bit for bit).
//! - The batch loops ([`crate::batch`]) are compiled once for AVX2 (whose 256-bit
//!   integer shift keeps the exponential's eight lanes in one vector) and once for the
//!   baseline x86-64 (SSE2), and pick at run time ([`has_avx2`]): the same bits, at the
//!   machine's speed, in one portable binary. Not FMA: it rounds once where the browser
//!   rounds twice.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// Four `f64` lanes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F64x4([f64; 4]);

/// Eight `f32` lanes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F32x8([f32; 8]);

macro_rules! lanes {
    ($name:ident, $t:ty, $n:literal) => {
        impl $name {
            pub const ZERO: Self = Self([0.0; $n]);
            pub const ONE: Self = Self([1.0; $n]);

            #[inline(always)]
            pub fn splat(x: $t) -> Self {
                Self([x; $n])
            }

            #[inline(always)]
            pub fn to_array(self) -> [$t; $n] {
                self.0
            }

            #[inline(always)]
            pub fn as_array_ref(&self) -> &[$t; $n] {
                &self.0
            }

            #[inline(always)]
            fn zip(self, other: Self, f: impl Fn($t, $t) -> $t) -> Self {
                Self(std::array::from_fn(|l| f(self.0[l], other.0[l])))
            }

            /// `self·a + b`, rounded twice.
            #[inline(always)]
            pub fn mul_add(self, a: Self, b: Self) -> Self {
                self * a + b
            }

            /// `b − self·a`, rounded twice.
            #[inline(always)]
            pub fn mul_neg_add(self, a: Self, b: Self) -> Self {
                b - self * a
            }
        }

        impl From<[$t; $n]> for $name {
            #[inline(always)]
            fn from(lanes: [$t; $n]) -> Self {
                Self(lanes)
            }
        }

        impl Add for $name {
            type Output = Self;
            #[inline(always)]
            fn add(self, rhs: Self) -> Self {
                self.zip(rhs, |a, b| a + b)
            }
        }

        impl Sub for $name {
            type Output = Self;
            #[inline(always)]
            fn sub(self, rhs: Self) -> Self {
                self.zip(rhs, |a, b| a - b)
            }
        }

        impl Mul for $name {
            type Output = Self;
            #[inline(always)]
            fn mul(self, rhs: Self) -> Self {
                self.zip(rhs, |a, b| a * b)
            }
        }

        impl Div for $name {
            type Output = Self;
            #[inline(always)]
            fn div(self, rhs: Self) -> Self {
                self.zip(rhs, |a, b| a / b)
            }
        }

        impl Neg for $name {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                Self(self.0.map(|a| -a))
            }
        }

        impl AddAssign for $name {
            #[inline(always)]
            fn add_assign(&mut self, rhs: Self) {
                *self = *self + rhs;
            }
        }

        impl SubAssign for $name {
            #[inline(always)]
            fn sub_assign(&mut self, rhs: Self) {
                *self = *self - rhs;
            }
        }
    };
}

lanes!(F64x4, f64, 4);
lanes!(F32x8, f32, 8);

/// 1.5·2²³: adding and subtracting it rounds an `f32` of magnitude below 2²² to the
/// nearest integer, ties to even (the default rounding of the addition does it).
const ROUNDER: f32 = 12_582_912.0;

impl F32x8 {
    /// `self` where it is greater than `floor`, else `floor`.
    #[inline(always)]
    pub fn fast_max(self, floor: Self) -> Self {
        self.zip(floor, |x, y| if x > y { x } else { y })
    }

    /// The nearest integer, ties to even, for |x| < 2²².
    #[inline(always)]
    pub fn round(self) -> Self {
        Self(self.0.map(|x| (x + ROUNDER) - ROUNDER))
    }

    /// The lanes' bits as integers shifted left by 23 and read back as `f32`: a whole
    /// number n + 127 + 2²³ becomes 2ⁿ (the exponential's power of two).
    #[inline(always)]
    pub fn shifted_exponent(self) -> Self {
        Self(self.0.map(|x| f32::from_bits(x.to_bits() << 23)))
    }
}

/// Whether this CPU runs AVX2 (checked once, then cached by the standard library).
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}
