//! Scalar helpers of the per-sample loops, written for how they compile to wasm.
//!
//! Contract: each returns what the `std` call it replaces returns, for every input, and
//! says where it differs in cost; [`Decay`] is `libm::exp(−Δt/τ)`, kept while Δt holds.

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

/// `exp(−Δt/τ)`, by `libm` (the same bits natively and in wasm), computed again only
/// when τ changes or Δt moves by more than 1 ppm of it: a log's interval is nearly always
/// the same (to the rounding of its time stamps), and 1 ppm of Δt moves λ by 1e-6·Δt/τ.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Decay {
    dt_s: f64,
    tau_s: f64,
    value: f64,
}

impl Decay {
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub(crate) fn at(&mut self, dt_s: f64, tau_s: f64) -> f64 {
        let same_dt = (dt_s - self.dt_s).abs() <= 1e-6 * self.dt_s;
        if tau_s != self.tau_s || !same_dt {
            *self = Self {
                dt_s,
                tau_s,
                value: libm::exp(-dt_s / tau_s),
            };
        }
        self.value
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
