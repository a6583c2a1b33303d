//! Brake controllers: open-loop pedal, threshold ABS (Section 4.1) and a PID slip
//! controller that tracks a target slip (Section 4.2).
//!
//! Contract: a controller maps (time, measured slip, target slip, current pressure,
//! time step) to the commanded wheel-cylinder pressure \[bar\], never above the pedal
//! demand and never below zero. Measured slip is `None` at low speed: the pedal rules.

use crate::params::Profile;

#[derive(Debug, Clone, PartialEq)]
pub enum BrakeControl {
    /// The pedal's pressure, no modulation.
    Pedal(Profile),
    /// Lower the pressure above `release_slip`, raise it below `apply_slip`, hold between.
    ThresholdAbs {
        pedal: Profile,
        release_slip: f64,
        apply_slip: f64,
    },
    /// PID on slip error, the target coming from the estimator's identified s_op.
    SlipPid {
        pedal: Profile,
        kp_bar: f64,
        ki_bar_s: f64,
        kd_bar_s: f64,
    },
}

/// Per-wheel controller memory.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PidState {
    integral: f64,
    last_error: Option<f64>,
}

impl BrakeControl {
    pub fn pedal(&self) -> &Profile {
        match self {
            BrakeControl::Pedal(p)
            | BrakeControl::ThresholdAbs { pedal: p, .. }
            | BrakeControl::SlipPid { pedal: p, .. } => p,
        }
    }

    /// The commanded pressure for one wheel.
    pub fn command(&self, input: ControlInput, state: &mut PidState) -> f64 {
        let demand = self.pedal().at(input.time_s).max(0.0);
        let Some(slip) = input.slip else {
            return demand;
        };
        let rate = input.pressure_rate_bar_s * input.dt_s;
        let command = match self {
            BrakeControl::Pedal(_) => demand,
            BrakeControl::ThresholdAbs {
                release_slip,
                apply_slip,
                ..
            } => {
                if slip > *release_slip {
                    input.pressure_bar - rate
                } else if slip < *apply_slip {
                    input.pressure_bar + rate
                } else {
                    input.pressure_bar
                }
            }
            BrakeControl::SlipPid {
                kp_bar,
                ki_bar_s,
                kd_bar_s,
                ..
            } => {
                let error = input.target_slip - slip;
                let derivative = state.last_error.map_or(0.0, |e| (error - e) / input.dt_s);
                state.last_error = Some(error);
                let unclamped = kp_bar * error
                    + ki_bar_s * (state.integral + error * input.dt_s)
                    + kd_bar_s * derivative;
                // Anti-windup: integrate only while the command is not saturated.
                if unclamped > 0.0 && unclamped < demand {
                    state.integral += error * input.dt_s;
                }
                unclamped
            }
        };
        command.clamp(0.0, demand)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    pub time_s: f64,
    pub dt_s: f64,
    pub slip: Option<f64>,
    pub target_slip: f64,
    pub pressure_bar: f64,
    pub pressure_rate_bar_s: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(slip: f64, pressure_bar: f64) -> ControlInput {
        ControlInput {
            time_s: 1.0,
            dt_s: 1e-3,
            slip: Some(slip),
            target_slip: 0.1,
            pressure_bar,
            pressure_rate_bar_s: 1000.0,
        }
    }

    #[test]
    fn threshold_abs_releases_applies_and_holds() {
        let abs = BrakeControl::ThresholdAbs {
            pedal: Profile::new(&[(0.0, 100.0)]),
            release_slip: 0.2,
            apply_slip: 0.1,
        };
        let mut st = PidState::default();
        assert_eq!(abs.command(input(0.3, 50.0), &mut st), 49.0);
        assert_eq!(abs.command(input(0.05, 50.0), &mut st), 51.0);
        assert_eq!(abs.command(input(0.15, 50.0), &mut st), 50.0);
        assert_eq!(
            abs.command(input(0.05, 100.0), &mut st),
            100.0,
            "never above the pedal"
        );
    }

    #[test]
    fn pid_pushes_towards_the_target() {
        let pid = BrakeControl::SlipPid {
            pedal: Profile::new(&[(0.0, 150.0)]),
            kp_bar: 500.0,
            ki_bar_s: 0.0,
            kd_bar_s: 0.0,
        };
        let mut st = PidState::default();
        assert!((pid.command(input(0.05, 0.0), &mut st) - 25.0).abs() < 1e-9);
        assert_eq!(pid.command(input(0.3, 0.0), &mut st), 0.0);
    }
}
