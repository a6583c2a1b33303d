//! The simulated vehicle: body, wheels, driveline and brakes of a B-class hatchback.
//!
//! Contract: SI units; the body and wheel parameters are a [`VehicleParams`], the very
//! struct the estimator is configured with, so a scenario can hand its true vehicle
//! to the estimator. Figures are typical of a 1.2–1.4 t front-driven B-class car with a
//! 4-speed automatic (the paper's CarSim vehicle); they are documented, not measured.

pub use roadid_core::input::DrivenAxle;
use roadid_core::VehicleParams;

#[derive(Debug, Clone, PartialEq)]
pub struct Driveline {
    /// Driven axle, gear ratios i_g (first to fourth), final drive i_0 and η_g·η_0·η_d:
    /// the very struct the log reader derives wheel torque with.
    pub ratios: roadid_core::input::Driveline,
    /// Full-load engine torque [N·m] at `engine_map_rpm`.
    pub full_load_torque_nm: Vec<f64>,
    pub engine_map_rpm: Vec<f64>,
    pub idle_rpm: f64,
    pub upshift_rpm: f64,
    pub downshift_rpm: f64,
    /// Torque converter: stall torque ratio, falling linearly to 1 at `coupling_speed_ratio`.
    pub stall_torque_ratio: f64,
    pub coupling_speed_ratio: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Brakes {
    /// Brake torque per bar of wheel-cylinder pressure [N·m/bar], front and rear.
    pub gain_front_nm_per_bar: f64,
    pub gain_rear_nm_per_bar: f64,
    /// How fast the modulator can raise and lower pressure [bar/s].
    pub pressure_rate_bar_s: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SimVehicle {
    pub body: VehicleParams,
    /// Drag area C_d·A \[m²\].
    pub drag_area_m2: f64,
    pub air_density_kg_m3: f64,
    pub driveline: Driveline,
    pub brakes: Brakes,
}

impl Default for SimVehicle {
    fn default() -> Self {
        Self {
            body: VehicleParams::default(),
            drag_area_m2: 0.32 * 2.05,
            air_density_kg_m3: 1.2,
            driveline: Driveline {
                ratios: roadid_core::input::Driveline::default(),
                full_load_torque_nm: vec![95.0, 120.0, 135.0, 140.0, 132.0, 110.0],
                engine_map_rpm: vec![1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6200.0],
                idle_rpm: 800.0,
                upshift_rpm: 5200.0,
                downshift_rpm: 1500.0,
                stall_torque_ratio: 2.0,
                coupling_speed_ratio: 0.85,
            },
            brakes: Brakes {
                gain_front_nm_per_bar: 20.0,
                gain_rear_nm_per_bar: 10.0,
                pressure_rate_bar_s: 1500.0,
            },
        }
    }
}

impl Driveline {
    /// Full-load engine torque at `rpm`, linear between map points, held at the ends.
    pub fn full_load_torque(&self, rpm: f64) -> f64 {
        interpolate(&self.engine_map_rpm, &self.full_load_torque_nm, rpm)
    }

    /// The rev limiter: the last engine-map speed.
    pub fn rev_limit_rpm(&self) -> f64 {
        self.engine_map_rpm.last().copied().unwrap_or(f64::INFINITY)
    }

    /// Converter torque ratio τ at turbine/pump speed ratio `ratio`.
    pub fn torque_ratio(&self, speed_ratio: f64) -> f64 {
        let x = (speed_ratio / self.coupling_speed_ratio).clamp(0.0, 1.0);
        self.stall_torque_ratio + (1.0 - self.stall_torque_ratio) * x
    }
}

/// Piecewise-linear interpolation over sorted `xs`, held constant outside.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    if n == 0 {
        return 0.0;
    }
    if x <= xs[0] {
        return ys[0];
    }
    // The first knot at or past x (a binary search: logs call this per sample).
    let i = xs[..n].partition_point(|&k| k < x);
    if i == n {
        return ys[n - 1];
    }
    let f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    ys[i - 1] + f * (ys[i] - ys[i - 1])
}

/// A time profile (throttle 0–1, or brake pedal pressure in bar), linear between points.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub points: Vec<(f64, f64)>,
}

impl Profile {
    pub fn new(points: &[(f64, f64)]) -> Self {
        Self {
            points: points.to_vec(),
        }
    }

    pub fn zero() -> Self {
        Self::new(&[(0.0, 0.0)])
    }

    pub fn at(&self, time_s: f64) -> f64 {
        let (xs, ys): (Vec<f64>, Vec<f64>) = self.points.iter().copied().unzip();
        interpolate(&xs, &ys, time_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolate_is_linear_and_held_at_the_ends() {
        let times = [0.0, 1.0, 3.0];
        let values = [0.0, 10.0, 30.0];
        assert_eq!(interpolate(&times, &values, -1.0), 0.0);
        assert_eq!(interpolate(&times, &values, 0.5), 5.0);
        assert_eq!(interpolate(&times, &values, 1.0), 10.0);
        assert_eq!(interpolate(&times, &values, 2.0), 20.0);
        assert_eq!(interpolate(&times, &values, 9.0), 30.0);
    }

    #[test]
    fn interpolation_by_hand() {
        let p = Profile::new(&[(0.0, 0.0), (1.0, 10.0), (3.0, 10.0), (4.0, 2.0)]);
        assert_eq!(p.at(-1.0), 0.0);
        assert_eq!(p.at(0.5), 5.0);
        assert_eq!(p.at(2.0), 10.0);
        assert_eq!(p.at(3.5), 6.0);
        assert_eq!(p.at(9.0), 2.0);
    }

    #[test]
    fn converter_ratio_falls_to_one_at_coupling() {
        let d = SimVehicle::default().driveline;
        assert_eq!(d.torque_ratio(0.0), 2.0);
        assert_eq!(d.torque_ratio(0.85), 1.0);
        assert_eq!(d.torque_ratio(1.0), 1.0);
    }
}
