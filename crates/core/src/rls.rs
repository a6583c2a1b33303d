//! Tyre longitudinal force by scalar recursive least squares with forgetting, Eqs. (4)–(9).
//!
//! Contract:
//! - The single-wheel model `J·ω̇ = T − Fx·R − T_f` (Eq. 3) is discretised as in Eq. (4):
//!   `y(k) = (ω(k+1) − ω(k))/Δt(k) − T(k)/J + T_f(k)/J = φ·Fx(k)`, with `φ = −R/J`.
//!   Δt is each interval's own; torque and rolling resistance are held over the interval.
//! - The update is the paper's, Eqs. (7)–(9): `Ψ = 1/(1 + φ·Γ·φ)`,
//!   `F̂ += Ψ·Γ·φ·(y − φ·F̂)`, `Γ ← (Γ − Ψ·Γ·φ·φ·Γ)/λ`, with Eq. (9) computed in the
//!   algebraically equal form `Γ ← Γ/(λ·(1 + φ²Γ))`: one division on the gain's
//!   serial recursion instead of two, and no cancellation in `Γ − …` (a test checks the
//!   two forms agree to rounding). This is standard RLS with
//!   exponential forgetting written for Γ = P/λ; with a constant φ it is exactly the
//!   exponentially weighted mean of `y/φ` with a prior of weight `λ^(k−1)/Γ(0)` on F̂(0).
//! - Γ is bounded by `max_gain`, so it cannot wind up when there is no excitation.
//! - Non-finite `y` or `φ` leave the state untouched.

/// State of one wheel's force estimator.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceRls {
    force_n: f64,
    gain: f64,
    forgetting_factor: f64,
    max_gain: f64,
}

impl ForceRls {
    pub fn new(
        initial_force_n: f64,
        initial_gain: f64,
        forgetting_factor: f64,
        max_gain: f64,
    ) -> Self {
        Self {
            force_n: initial_force_n,
            gain: initial_gain,
            forgetting_factor,
            max_gain,
        }
    }

    /// The current estimate F̂x \[N\].
    pub fn force_n(&self) -> f64 {
        self.force_n
    }

    /// The current gain Γ.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// One RLS step with regressor `phi` and output `y`; returns the new F̂x.
    pub fn update(&mut self, phi: f64, y: f64) -> f64 {
        self.update_forgetting(phi, y, self.forgetting_factor)
    }

    /// [`ForceRls::update`] with this step's forgetting factor `lambda` in (0, 1]: a
    /// forgetting time constant τ gives `λ = exp(−Δt/τ)` for each interval's own Δt (the
    /// caller computes it with `libm::exp`, the same bits natively and in wasm).
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn update_forgetting(&mut self, phi: f64, y: f64, lambda: f64) -> f64 {
        if !(phi.is_finite() && y.is_finite()) {
            return self.force_n;
        }
        let (gain, phi2) = (self.gain, phi * phi);
        // Ψ·Γ·φ, with Ψ = 1/(1 + φ²Γ): it depends on Γ alone, so the force's own
        // recursion is a multiply and two adds.
        let force_gain = gain * phi / (1.0 + phi2 * gain);
        self.force_n += force_gain * (y - phi * self.force_n);
        // (Γ − Ψ·Γ·φ²·Γ)/λ = Γ·Ψ/λ = Γ/(λ + λφ²·Γ): one division on Γ's recursion
        // instead of two in a row.
        let next = gain / (lambda + lambda * phi2 * gain);
        // `min` without its NaN branch (a NaN Γ, which finite inputs cannot make, would
        // give the bound, as `f64::min` does).
        self.gain = if next < self.max_gain {
            next
        } else {
            self.max_gain
        };
        self.force_n
    }
}

/// Inputs of Eq. (4) for one interval from sample k to k+1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelInterval {
    pub wheel_speed_start_rad_s: f64,
    pub wheel_speed_end_rad_s: f64,
    pub dt_s: f64,
    /// T(k): drive torque, traction positive, braking negative.
    pub torque_nm: f64,
    /// T_f(k): rolling-resistance torque, opposing the wheel's rotation.
    pub rolling_torque_nm: f64,
}

/// The single-wheel model's constants: the regressor φ = −R/J and 1/J, divided once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelModel {
    phi: f64,
    inverse_inertia: f64,
}

impl WheelModel {
    pub fn new(wheel_radius_m: f64, inertia_kg_m2: f64) -> Self {
        Self {
            phi: -wheel_radius_m / inertia_kg_m2,
            inverse_inertia: 1.0 / inertia_kg_m2,
        }
    }

    /// The regressor φ and output y of Eqs. (5)–(6) over one interval:
    /// `y = ω̇ − (T − T_f)/J`.
    #[inline]
    pub fn regression(&self, interval: &WheelInterval) -> (f64, f64) {
        let accel =
            (interval.wheel_speed_end_rad_s - interval.wheel_speed_start_rad_s) / interval.dt_s;
        let y = accel - (interval.torque_nm - interval.rolling_torque_nm) * self.inverse_inertia;
        (self.phi, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// The closed form the recursion must equal (module docs).
    fn weighted_mean(y: &[f64], phi: f64, force0: f64, gain0: f64, lambda: f64) -> f64 {
        let k = y.len() as i32;
        let prior = lambda.powi(k - 1) / gain0;
        let mut num = prior * force0;
        let mut den = prior;
        for (i, yi) in y.iter().enumerate() {
            let w = lambda.powi(k - 1 - i as i32);
            num += w * phi * yi;
            den += w * phi * phi;
        }
        num / den
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn constant_excitation_converges_to_the_true_force() {
        // A wheel of R = 0.3 m, J = 1 kg·m², braking torque −900 N·m, Fx = −2500 N, no rolling resistance:
        // ω̇ = (T − Fx·R)/J = −900 + 750 = −150 rad/s².
        let interval = WheelInterval {
            wheel_speed_start_rad_s: 100.0,
            wheel_speed_end_rad_s: 100.0 - 150.0 * 1e-3,
            dt_s: 1e-3,
            torque_nm: -900.0,
            rolling_torque_nm: 0.0,
        };
        let (phi, y) = WheelModel::new(0.3, 1.0).regression(&interval);
        assert!((phi + 0.3).abs() < 1e-15);
        let mut rls = ForceRls::new(0.0, 1e3, 0.95, 1e12);
        for _ in 0..1000 {
            rls.update(phi, y);
        }
        assert!((rls.force_n() + 2500.0).abs() < 1e-6, "{}", rls.force_n());
        // Γ settles at (1 − λ)/(λ·φ²) for a constant regressor: 1/Γ approaches it as λ^k.
        let steady = (1.0 - 0.95) / (0.95 * phi * phi);
        assert!(
            (rls.gain() - steady).abs() < 1e-9 * steady,
            "{} vs {steady}",
            rls.gain()
        );
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn recursion_equals_exponentially_weighted_mean() {
        let phi = -0.3 / 0.9;
        let y: Vec<f64> = (0..300)
            .map(|i| ((i * 37 % 101) as f64 - 50.0) * 3.0 + (i as f64 * 0.05).sin() * 40.0)
            .collect();
        for &(lambda, gain0, force0) in &[(0.9, 10.0, 100.0), (0.98, 1e3, -50.0), (1.0, 0.5, 10.0)]
        {
            let mut rls = ForceRls::new(force0, gain0, lambda, 1e12);
            for k in 1..=y.len() {
                let got = rls.update(phi, y[k - 1]);
                let want = weighted_mean(&y[..k], phi, force0, gain0, lambda);
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "λ={lambda} k={k}: {got} vs {want}"
                );
            }
        }
    }

    /// Eqs. (7)–(9) exactly as the paper writes them, one step.
    fn paper_step(force: f64, gain: f64, phi: f64, y: f64, lambda: f64) -> (f64, f64) {
        let psi = 1.0 / (1.0 + phi * gain * phi);
        let force = force + psi * gain * phi * (y - phi * force);
        (force, (gain - psi * gain * phi * phi * gain) / lambda)
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn the_update_is_the_papers_to_rounding() {
        // Over φ = −R/J of real wheels and Γ from the initial value down to converged,
        // each step agrees with the paper's literal form. Γ − ΨΓφ²Γ cancels when φ²Γ is
        // large, so the literal Γ carries a relative error of about φ²Γ·ε: the tolerance
        // is 4ε·(1 + φ²Γ).
        for &phi in &[-0.25, -0.3 / 1.2, -1.0, -3.0] {
            for &gain in &[1e-6, 1e-3, 0.1, 1.0, 10.0, 1e3] {
                for &lambda in &[0.9, 0.99, 0.999, 1.0] {
                    let (force, y) = (1500.0, -0.3 * 2000.0);
                    let (want_force, want_gain) = paper_step(force, gain, phi, y, lambda);
                    let mut rls = ForceRls::new(force, gain, lambda, f64::INFINITY);
                    let got_force = rls.update(phi, y);
                    let eps = f64::EPSILON * (1.0 + phi * phi * gain);
                    let case = format!("φ={phi} Γ={gain} λ={lambda}");
                    assert!(
                        (rls.gain() - want_gain).abs() <= 4.0 * eps * want_gain,
                        "{case}: Γ {} vs {want_gain}",
                        rls.gain()
                    );
                    assert!(
                        (got_force - want_force).abs() <= 4.0 * eps * want_force.abs(),
                        "{case}: F {got_force} vs {want_force}"
                    );
                }
            }
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn gain_is_bounded_and_nan_is_ignored() {
        let mut rls = ForceRls::new(0.0, 1.0, 0.5, 2.0);
        for _ in 0..10 {
            rls.update(1e-9, 0.0); // almost no excitation: Γ would double each step
        }
        assert_eq!(rls.gain(), 2.0);
        let before = rls.clone();
        rls.update(-0.3, f64::NAN);
        rls.update(f64::INFINITY, 1.0);
        assert_eq!(rls, before);
    }
}
