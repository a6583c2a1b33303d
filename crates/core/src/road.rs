//! Burckhardt μ-s curves and the road table.
//!
//! Contract:
//! - A road's curve is Eq. (13): `μ(s) = c1·(1 − exp(−c2·s)) − c3·s`, for slip `s ≥ 0`.
//! - Its peak (`mu_max`, `optimal_slip`) is derived in closed form, never typed in.
//!   The curve is concave (μ'' = −c1·c2²·exp(−c2·s) < 0), so the peak on the physical
//!   slip domain [0, 1] is the stationary point `s* = ln(c1·c2/c3)/c2` clamped to [0, 1].
//!   That single rule covers the degenerate cases:
//!   - `c3 = 0`: the curve rises for ever, `s*` is +∞, so `optimal_slip = 1` and
//!     `mu_max = μ(1)`;
//!   - `c1·c2 ≤ c3`: the curve falls from the origin, so `optimal_slip = 0` and `mu_max = 0`.
//!
//!   [`RoadPeak::interior`] says whether the peak is a true interior maximum.
//! - A road is valid when it has a name and its `c1 ∈ (0, 5]`, `c2 ∈ (0, 10000]` and
//!   `c3 ∈ [0, 10]` ([`crate::bounds::PARAMETERS`]).
//! - The default table is the paper's Table 1, with the ice misprint corrected
//!   (`c3 = 0.001`, not 0: Table 2's ice `s_op = 0.031` needs it).

use serde::{Deserialize, Serialize};

use crate::bounds::within;
use crate::error::ConfigError;

/// One typical road: a name and its Burckhardt coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    pub name: String,
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
}

/// The maximum of a road's μ-s curve on slip ∈ [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadPeak {
    pub mu_max: f64,
    pub optimal_slip: f64,
    /// True when the maximum is a stationary point strictly inside (0, 1).
    pub interior: bool,
}

impl Road {
    pub fn new(name: impl Into<String>, c1: f64, c2: f64, c3: f64) -> Self {
        Self {
            name: name.into(),
            c1,
            c2,
            c3,
        }
    }

    /// Friction coefficient of this road's curve at slip `s` (Eq. 13).
    #[inline]
    pub fn mu(&self, slip: f64) -> f64 {
        self.c1 * (1.0 - (-self.c2 * slip).exp()) - self.c3 * slip
    }

    /// The curve's peak on [0, 1]; see the module docs for the degenerate cases.
    pub fn peak(&self) -> RoadPeak {
        let stationary = if self.c3 > 0.0 {
            (self.c1 * self.c2 / self.c3).ln() / self.c2
        } else {
            f64::INFINITY
        };
        let optimal_slip = stationary.clamp(0.0, 1.0);
        RoadPeak {
            mu_max: self.mu(optimal_slip),
            optimal_slip,
            interior: stationary > 0.0 && stationary < 1.0,
        }
    }

    /// Checks the coefficients; `index` is the road's position, for the message.
    pub fn validate(&self, index: usize) -> Result<(), ConfigError> {
        if self.name.trim().is_empty() {
            return Err(ConfigError::RoadName { index });
        }
        for (field, value) in [("c1", self.c1), ("c2", self.c2), ("c3", self.c3)] {
            if let Err(rule) = within("road", field, value) {
                return Err(ConfigError::Road {
                    index,
                    name: self.name.clone(),
                    field,
                    value,
                    rule,
                });
            }
        }
        Ok(())
    }
}

/// The paper's Table 1, ice `c3` corrected to 0.001 (see the module docs).
pub fn paper_road_table() -> Vec<Road> {
    vec![
        Road::new("ice", 0.05, 306.39, 0.001),
        Road::new("snow", 0.195, 94.13, 0.0646),
        Road::new("wet cobblestone", 0.400, 33.71, 0.12),
        Road::new("wet asphalt", 0.857, 33.82, 0.35),
        Road::new("dry cement", 1.197, 25.17, 0.54),
        Road::new("dry asphalt", 1.280, 23.99, 0.52),
    ]
}

/// Index of the road with the highest `mu_max`: the paper's default slip target
/// before the first identification is dry asphalt's `s_op`, the grippiest road.
pub fn grippiest_road(roads: &[Road]) -> Option<usize> {
    roads
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.peak().mu_max.total_cmp(&b.1.peak().mu_max))
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// Table 2 of the paper: (mu_max, s_op), printed to two or three figures.
    const TABLE_2: [(&str, f64, f64); 6] = [
        ("ice", 0.05, 0.031),
        ("snow", 0.19, 0.060),
        ("wet cobblestone", 0.38, 0.140),
        ("wet asphalt", 0.8, 0.131),
        ("dry cement", 1.08, 0.16),
        ("dry asphalt", 1.17, 0.17),
    ];

    #[wasm_bindgen_test(unsupported = test)]
    fn table_2_is_reproduced_from_table_1() {
        for (road, (name, mu_max, s_op)) in paper_road_table().iter().zip(TABLE_2) {
            assert_eq!(road.name, name);
            let peak = road.peak();
            assert!(peak.interior, "{name}");
            // Table 2 prints s_op to 3 decimals (2 for the dry roads): half a unit of the last digit.
            let s_tol = if s_op >= 0.16 { 0.005 } else { 0.0005 };
            assert!(
                (peak.optimal_slip - s_op).abs() <= s_tol,
                "{name}: s_op {}",
                peak.optimal_slip
            );
            // Table 2 truncates mu_max to 2 figures: the closed form lies in [printed, printed + 0.01).
            assert!(
                peak.mu_max >= mu_max - 0.005 && peak.mu_max < mu_max + 0.01,
                "{name}: mu_max {}",
                peak.mu_max
            );
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn dry_cement_peak_matches_hand_calculation() {
        // s* = ln(1.197·25.17/0.54)/25.17 = ln(55.7936)/25.17 = 4.02164/25.17 = 0.159779
        // μ(s*) = 1.197·(1 − 0.54/(1.197·25.17)) − 0.54·0.159779 = 1.197 − 0.021454 − 0.086281 = 1.089265
        let peak = Road::new("dry cement", 1.197, 25.17, 0.54).peak();
        assert!((peak.optimal_slip - 0.159779).abs() < 1e-6);
        assert!((peak.mu_max - 1.089265).abs() < 1e-5);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn ice_misprint_c3_zero_has_no_interior_peak() {
        let peak = Road::new("ice as printed", 0.05, 306.39, 0.0).peak();
        assert!(!peak.interior);
        assert_eq!(peak.optimal_slip, 1.0);
        assert!((peak.mu_max - 0.05).abs() < 1e-12);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn falling_curve_peaks_at_zero() {
        let peak = Road::new("falling", 0.1, 1.0, 0.2).peak();
        assert!(!peak.interior);
        assert_eq!(peak.optimal_slip, 0.0);
        assert_eq!(peak.mu_max, 0.0);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn grippiest_default_road_is_dry_asphalt() {
        let roads = paper_road_table();
        assert_eq!(roads[grippiest_road(&roads).unwrap()].name, "dry asphalt");
        assert_eq!(grippiest_road(&[]), None);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn validation_names_the_field() {
        let err = Road::new("x", 1.0, -2.0, 0.1).validate(3).unwrap_err();
        assert!(
            matches!(
                err,
                ConfigError::Road {
                    index: 3,
                    field: "c2",
                    ..
                }
            ),
            "{err}"
        );
        assert!(Road::new("x", f64::NAN, 2.0, 0.1).validate(0).is_err());
        assert!(Road::new(" ", 1.0, 2.0, 0.1).validate(0).is_err());
        assert!(Road::new("x", 1.0, 2.0, -0.1).validate(0).is_err());
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        #[test]
        fn peak_is_the_maximum_on_the_slip_domain(
            c1 in 0.01f64..2.0, c2 in 0.5f64..400.0, c3 in 0.0f64..2.0, s in 0.0f64..=1.0
        ) {
            let road = Road::new("r", c1, c2, c3);
            let peak = road.peak();
            proptest::prop_assert!(road.mu(s) <= peak.mu_max + 1e-12);
        }
    }
}
