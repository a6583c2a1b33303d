//! Tyre-road friction truth: the μ(s) curve the simulated tyre really has.
//!
//! Contract:
//! - [`TyreModel::mu`] takes slip ≥ 0 and returns the friction magnitude ≥ 0 (up to the
//!   Burckhardt curve's own fall past its peak).
//! - The Magic Formula variant (`D·sin(C·atan(B·s))`, E = 0) has its peak at exactly
//!   `mu_max` and `optimal_slip`: `B = tan(π/(2C))/optimal_slip`. So truth need not be
//!   one of the table's six curves (the paper's CarSim road was μmax = 1.074).
//! - The brush model (parabolic contact pressure, one friction coefficient, Pacejka's
//!   *Tyre and Vehicle Dynamics* §3.2) with normalised slip stiffness C_s:
//!   `μ(s) = μmax·(3θs − 3(θs)² + (θs)³)` with θ = C_s/(3·μmax), up to full sliding at
//!   `s = 1/θ`, then μmax. Its slope at zero slip, C_s, is free: a tyre whose low-slip
//!   slope is unlike the table's.

use roadid_core::{Road, RoadPeak};

#[derive(Debug, Clone, PartialEq)]
pub enum TyreModel {
    Burckhardt(Road),
    MagicFormula {
        mu_max: f64,
        optimal_slip: f64,
        shape: f64,
    },
    Brush {
        mu_max: f64,
        slip_stiffness: f64,
    },
}

impl TyreModel {
    /// A Magic Formula tyre with the usual longitudinal shape factor C = 1.65.
    pub fn magic_formula(mu_max: f64, optimal_slip: f64) -> Self {
        TyreModel::MagicFormula {
            mu_max,
            optimal_slip,
            shape: 1.65,
        }
    }

    /// A Magic Formula tyre of shape factor `shape` (1 < C < 2; 1.65 is usual).
    pub fn magic_formula_shaped(mu_max: f64, optimal_slip: f64, shape: f64) -> Self {
        TyreModel::MagicFormula {
            mu_max,
            optimal_slip,
            shape,
        }
    }

    pub fn mu(&self, slip: f64) -> f64 {
        match self {
            TyreModel::Burckhardt(road) => road.mu(slip),
            TyreModel::MagicFormula {
                mu_max,
                optimal_slip,
                shape,
            } => {
                let b = (std::f64::consts::FRAC_PI_2 / shape).tan() / optimal_slip;
                mu_max * (shape * (b * slip).atan()).sin()
            }
            TyreModel::Brush {
                mu_max,
                slip_stiffness,
            } => {
                let x = (slip_stiffness * slip / (3.0 * mu_max)).min(1.0);
                mu_max * (3.0 * x - 3.0 * x * x + x * x * x)
            }
        }
    }

    pub fn peak(&self) -> RoadPeak {
        match self {
            TyreModel::Burckhardt(road) => road.peak(),
            TyreModel::MagicFormula {
                mu_max,
                optimal_slip,
                ..
            } => RoadPeak {
                mu_max: *mu_max,
                optimal_slip: *optimal_slip,
                interior: true,
            },
            TyreModel::Brush {
                mu_max,
                slip_stiffness,
            } => RoadPeak {
                mu_max: *mu_max,
                optimal_slip: 3.0 * mu_max / slip_stiffness,
                interior: true,
            },
        }
    }
}

/// A named road surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    pub name: String,
    pub tyre: TyreModel,
}

impl Surface {
    pub fn new(name: impl Into<String>, tyre: TyreModel) -> Self {
        Self {
            name: name.into(),
            tyre,
        }
    }

    /// One of the paper's table roads, as a Burckhardt surface.
    pub fn table(road: &Road) -> Self {
        Self::new(road.name.clone(), TyreModel::Burckhardt(road.clone()))
    }
}

/// Surfaces along the path: `segments[i] = (start_m, surface)` for each side, sorted by
/// start; and the road's grade.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub left: Vec<(f64, Surface)>,
    pub right: Vec<(f64, Surface)>,
    /// Rise over run, uphill positive (0.05 is a 5 % climb).
    pub grade: f64,
}

impl Track {
    pub fn uniform(surface: Surface) -> Self {
        Self {
            left: vec![(f64::NEG_INFINITY, surface.clone())],
            right: vec![(f64::NEG_INFINITY, surface)],
            grade: 0.0,
        }
    }

    /// The same segments on both sides.
    pub fn joint(segments: Vec<(f64, Surface)>) -> Self {
        Self {
            left: segments.clone(),
            right: segments,
            grade: 0.0,
        }
    }

    /// The surface under a wheel at `position_m` on the given side.
    pub fn surface_at(&self, left_side: bool, position_m: f64) -> (usize, &Surface) {
        let segments = if left_side { &self.left } else { &self.right };
        let index = segments
            .iter()
            .rposition(|(start, _)| *start <= position_m)
            .unwrap_or(0);
        (index, &segments[index].1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magic_formula_peaks_where_asked() {
        let tyre = TyreModel::magic_formula(1.074, 0.12);
        assert!((tyre.mu(0.12) - 1.074).abs() < 1e-12);
        for s in [0.05, 0.1, 0.119, 0.121, 0.2, 0.5] {
            assert!(tyre.mu(s) < 1.074, "s={s}");
        }
        assert_eq!(tyre.mu(0.0), 0.0);
    }

    #[test]
    fn the_brush_model_has_its_slope_and_slides_at_its_peak() {
        let tyre = TyreModel::Brush {
            mu_max: 0.9,
            slip_stiffness: 20.0,
        };
        // Slope C_s at zero slip: μ(1e-6)/1e-6 within the curvature's 2·C_s²/(3μ)·1e-6.
        assert!((tyre.mu(1e-6) / 1e-6 - 20.0).abs() < 1e-3);
        let peak = tyre.peak();
        assert!((peak.optimal_slip - 0.135).abs() < 1e-12);
        assert!((tyre.mu(peak.optimal_slip) - 0.9).abs() < 1e-12);
        assert_eq!(tyre.mu(0.5), 0.9);
        // Half way to sliding, θs = 1/2: μmax·(3/2 − 3/4 + 1/8) = 0.875·μmax.
        assert!((tyre.mu(0.0675) - 0.875 * 0.9).abs() < 1e-12);
    }

    #[test]
    fn track_segments_are_found_by_position() {
        let ice = Surface::table(&roadid_core::paper_road_table()[0]);
        let dry = Surface::table(&roadid_core::paper_road_table()[5]);
        let track = Track::joint(vec![(f64::NEG_INFINITY, dry.clone()), (50.0, ice.clone())]);
        assert_eq!(track.surface_at(true, 10.0).1.name, "dry asphalt");
        assert_eq!(track.surface_at(false, 50.0).1.name, "ice");
    }
}
