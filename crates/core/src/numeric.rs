//! Scalar helpers of the per-sample loops, written for how they compile to wasm.
//!
//! Contract: each returns what the `std` call it replaces returns, for every input, and
//! says where it differs in cost.

/// `x.max(0.0)`, as a comparison: NaN gives 0, −0 stays −0, everything else as `max`.
///
/// In wasm `f64::max` cannot be the `f64.max` instruction, which propagates NaN where
/// Rust's `max` returns the other argument, so it is a call to compiler-builtins' `fmax`.
/// V8 does not inline that call, and the pipeline makes it on every sample; this
/// comparison compiles to a compare and a select.
#[inline]
pub fn non_negative(x: f64) -> f64 {
    if x >= 0.0 {
        x
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn non_negative_is_max_with_zero() {
        for x in [
            3.5,
            1e-300,
            0.0,
            -1e-300,
            -2.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(non_negative(x), x.max(0.0), "{x}");
        }
        assert_eq!(non_negative(f64::NAN), 0.0);
        assert_eq!(f64::NAN.max(0.0), 0.0);
        assert_eq!(non_negative(-0.0).to_bits(), (-0.0f64).to_bits());
    }
}
