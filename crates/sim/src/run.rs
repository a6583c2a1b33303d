//! Running a scenario: integrate, sample the sensors, record the truth.
//!
//! Contract:
//! - Deterministic: the same scenario, seed and rate give the same log, bit for bit.
//! - Sensors are sampled every `round(1/(rate·step))` integration steps (default 1 kHz):
//!   wheel speed with white noise then quantised like an ABS sensor, torque, speed
//!   and acceleration with white noise ([`SensorNoise`]); then the scenario's
//!   [`SensorModel`]: a torque gain, an a_x bias, dropouts and, with a CAN rate, every
//!   signal measured at each integration step and sent as its interval mean, and a
//!   late, slow GNSS speed.
//! - When the scenario asks for it, a roadid [`Estimator`] runs on the measured
//!   samples and its identified s_op is the slip controller's target (Section 4.2).
//! - The run ends at `duration_s`, or when the vehicle has slowed below `stop_speed_m_s`.

use rand::rngs::SmallRng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, Normal};
use roadid_core::road::grippiest_road;
use roadid_core::slip::slip_ratio;
use roadid_core::{Config, Estimator, Log, VehicleSample};

use crate::model::{DrivelineTruth, Inputs, Model, WheelTruth, INTEGRATION_STEP_S};
use crate::params::SimVehicle;
use crate::sensors::{BusSignal, LaggedSpeed, SensorModel};
use crate::tyre::Track;

/// Standard deviations of the sensors' white noise, and the wheel-speed quantum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    pub wheel_speed_rad_s: f64,
    pub wheel_speed_quantum_rad_s: f64,
    pub torque_nm: f64,
    pub vehicle_speed_m_s: f64,
    pub accel_m_s2: f64,
}

impl SensorNoise {
    pub const NONE: SensorNoise = SensorNoise {
        wheel_speed_rad_s: 0.0,
        wheel_speed_quantum_rad_s: 0.0,
        torque_nm: 0.0,
        vehicle_speed_m_s: 0.0,
        accel_m_s2: 0.0,
    };
    pub const TYPICAL: SensorNoise = SensorNoise {
        wheel_speed_rad_s: 0.05,
        wheel_speed_quantum_rad_s: 0.02,
        torque_nm: 10.0,
        vehicle_speed_m_s: 0.02,
        accel_m_s2: 0.05,
    };
}

/// Everything that defines a simulation run but the seed and the rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    pub description: &'static str,
    pub vehicle: SimVehicle,
    pub track: Track,
    pub inputs: Inputs,
    pub initial_speed_m_s: f64,
    pub initial_gear: usize,
    pub duration_s: f64,
    pub stop_speed_m_s: f64,
    pub noise: SensorNoise,
    /// Faults and buses beyond white noise.
    pub sensors: SensorModel,
    /// Feed the estimator's live target slip to the brake controller.
    pub estimator_in_the_loop: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    pub seed: u64,
    pub rate_hz: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            rate_hz: 1000.0,
        }
    }
}

/// Per-wheel truth columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TruthColumns {
    pub slip: Vec<f64>,
    pub fx_n: Vec<f64>,
    pub fz_n: Vec<f64>,
    pub mu_max: Vec<f64>,
    pub optimal_slip: Vec<f64>,
    /// Index into [`SimLog::surface_names`].
    pub surface: Vec<usize>,
}

/// Driveline and brake signals, for derived-torque input.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AuxColumns {
    pub brake_pressure_bar: [Vec<f64>; 4],
    pub engine_torque_nm: Vec<f64>,
    pub engine_speed_rad_s: Vec<f64>,
    pub gear: Vec<f64>,
    pub throttle: Vec<f64>,
}

/// A simulated log: what the sensors measured, and the truth behind it.
#[derive(Debug, Clone, PartialEq)]
pub struct SimLog {
    pub scenario: &'static str,
    pub log: Log,
    pub truth: [TruthColumns; 4],
    pub aux: AuxColumns,
    pub surface_names: Vec<String>,
    /// The simulated vehicle's parameters, for configuring the estimator.
    pub vehicle: roadid_core::VehicleParams,
}

struct Sensors {
    rng: SmallRng,
    noise: SensorNoise,
    model: SensorModel,
    /// With a CAN rate: the eleven signals on the bus, in [`VehicleSample`] order, and
    /// the next frame's time.
    bus: [BusSignal; 11],
    next_frame_s: f64,
    gnss: LaggedSpeed,
}

impl Sensors {
    fn gaussian(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 {
            Normal::new(0.0, sigma).map_or(0.0, |n| n.sample(&mut self.rng))
        } else {
            0.0
        }
    }

    fn wheel_speed(&mut self, omega: f64) -> f64 {
        let measured = omega + self.gaussian(self.noise.wheel_speed_rad_s);
        let q = self.noise.wheel_speed_quantum_rad_s;
        if q > 0.0 {
            (measured / q).round() * q
        } else {
            measured
        }
    }

    fn measure(&mut self, state: &crate::model::State, truth: &[WheelTruth; 4]) -> VehicleSample {
        let n = self.noise;
        let m = self.model;
        VehicleSample {
            time_s: state.time_s,
            vehicle_speed_m_s: state.speed_m_s + self.gaussian(n.vehicle_speed_m_s),
            longitudinal_accel_m_s2: state.specific_force_m_s2
                + m.accel_bias_m_s2
                + self.gaussian(n.accel_m_s2),
            wheel_speed_rad_s: std::array::from_fn(|w| {
                self.wheel_speed(state.wheel_speed_rad_s[w])
            }),
            wheel_torque_nm: std::array::from_fn(|w| {
                m.torque_gain * truth[w].torque_nm + self.gaussian(n.torque_nm)
            }),
        }
    }

    /// With a CAN rate, measures at every integration step: the bus's frames take the
    /// interval's mean. Without one, nothing (the log samples are measured as they fall).
    fn step(&mut self, state: &crate::model::State, truth: &[WheelTruth; 4]) {
        let Some(rate) = self.model.can_rate_hz else {
            return;
        };
        let frame = state.time_s >= self.next_frame_s;
        if frame {
            self.next_frame_s = state.time_s + 1.0 / rate;
        }
        let measured = self.measure(state, truth);
        let values = sample_values(&measured);
        for (signal, value) in self.bus.iter_mut().zip(values) {
            signal.measure(value, frame);
        }
    }

    /// What the log records at a sample: the measurement, or the bus's held frames;
    /// then the GNSS speed and the dropouts.
    fn record(&mut self, state: &crate::model::State, truth: &[WheelTruth; 4]) -> VehicleSample {
        let mut sample = match self.model.can_rate_hz {
            None => self.measure(state, truth),
            Some(_) => {
                let mut values = [0.0; 11];
                for (v, signal) in values.iter_mut().zip(&mut self.bus) {
                    *v = signal.held().unwrap_or(f64::NAN);
                }
                from_values(state.time_s, values)
            }
        };
        if let Some(rate) = self.model.speed_rate_hz {
            let v = state.speed_m_s + self.gaussian(self.noise.vehicle_speed_m_s);
            sample.vehicle_speed_m_s =
                self.gnss
                    .measure(state.time_s, v, rate, self.model.speed_lag_s);
        }
        if self.model.dropout_probability > 0.0
            && self.rng.random::<f64>() < self.model.dropout_probability
        {
            let mut values = sample_values(&sample);
            let lost = self.rng.random_range(0..values.len());
            values[lost] = f64::NAN;
            sample = from_values(sample.time_s, values);
        }
        sample
    }
}

/// A sample's eleven signals: vx, a_x, the wheel speeds, the torques.
fn sample_values(s: &VehicleSample) -> [f64; 11] {
    let mut v = [0.0; 11];
    v[0] = s.vehicle_speed_m_s;
    v[1] = s.longitudinal_accel_m_s2;
    v[2..6].copy_from_slice(&s.wheel_speed_rad_s);
    v[6..10].copy_from_slice(&s.wheel_torque_nm);
    v
}

/// [`sample_values`]' inverse; the eleventh value is unused.
fn from_values(time_s: f64, v: [f64; 11]) -> VehicleSample {
    VehicleSample {
        time_s,
        vehicle_speed_m_s: v[0],
        longitudinal_accel_m_s2: v[1],
        wheel_speed_rad_s: [v[2], v[3], v[4], v[5]],
        wheel_torque_nm: [v[6], v[7], v[8], v[9]],
    }
}

fn surface_names(track: &Track) -> (Vec<String>, Vec<usize>, Vec<usize>) {
    let mut names: Vec<String> = Vec::new();
    let mut index_of = |name: &str| match names.iter().position(|n| n == name) {
        Some(i) => i,
        None => {
            names.push(name.to_string());
            names.len() - 1
        }
    };
    let left = track.left.iter().map(|(_, s)| index_of(&s.name)).collect();
    let right = track.right.iter().map(|(_, s)| index_of(&s.name)).collect();
    (names, left, right)
}

/// Runs `scenario`; the result is a pure function of its arguments.
pub fn simulate(scenario: &Scenario, options: SimOptions) -> SimLog {
    let steps_per_sample = (1.0 / (options.rate_hz.max(1.0) * INTEGRATION_STEP_S))
        .round()
        .max(1.0) as usize;
    let sample_dt = steps_per_sample as f64 * INTEGRATION_STEP_S;
    let mut model = Model::new(
        &scenario.vehicle,
        &scenario.track,
        &scenario.inputs,
        scenario.initial_speed_m_s,
        scenario.initial_gear,
    );
    let mut sensors = Sensors {
        rng: SmallRng::seed_from_u64(options.seed),
        noise: scenario.noise,
        model: scenario.sensors,
        bus: [BusSignal::default(); 11],
        next_frame_s: f64::NEG_INFINITY,
        gnss: LaggedSpeed::default(),
    };
    let config = Config {
        vehicle: scenario.vehicle.body.clone(),
        ..Config::default()
    };
    let mut estimator = scenario
        .estimator_in_the_loop
        .then(|| Estimator::new(&config).ok())
        .flatten();
    let (surface_names, left, right) = surface_names(&scenario.track);
    let mut out = SimLog {
        scenario: scenario.name,
        log: Log::default(),
        truth: Default::default(),
        aux: AuxColumns::default(),
        surface_names,
        vehicle: scenario.vehicle.body.clone(),
    };
    let default_target =
        grippiest_road(&config.roads).map_or(0.0, |j| config.roads[j].peak().optimal_slip);
    let mut targets = [default_target; 4];
    let mut last: Option<([WheelTruth; 4], DrivelineTruth)> = None;
    let max_steps = (scenario.duration_s / INTEGRATION_STEP_S).round() as usize;
    for step in 0..=max_steps {
        if let Some((truth, _)) = &last {
            sensors.step(&model.state, truth);
        }
        if step % steps_per_sample == 0 {
            if let Some((truth, driveline)) = last {
                let measured = sensors.record(&model.state, &truth);
                if let Some(est) = estimator.as_mut() {
                    targets = est.push(&measured).map(|e| e.target_slip);
                }
                let radius = scenario.vehicle.body.wheel_radius_m;
                let slips = std::array::from_fn(|w| {
                    slip_ratio(
                        measured.wheel_speed_rad_s[w],
                        measured.vehicle_speed_m_s,
                        radius,
                        1.0,
                    )
                    .map(|s| s.ratio)
                });
                model.control_brakes(sample_dt, slips, targets);
                record(
                    &mut out,
                    &model.state,
                    &measured,
                    &truth,
                    driveline,
                    [&left, &right],
                );
                if model.state.speed_m_s < scenario.stop_speed_m_s {
                    break;
                }
            }
        }
        last = Some(model.step());
    }
    out
}

fn record(
    out: &mut SimLog,
    state: &crate::model::State,
    measured: &VehicleSample,
    truth: &[WheelTruth; 4],
    driveline: DrivelineTruth,
    sides: [&Vec<usize>; 2],
) {
    out.log.push(measured);
    for (w, t) in truth.iter().enumerate() {
        let side = if w % 2 == 0 { sides[0] } else { sides[1] };
        let c = &mut out.truth[w];
        c.slip.push(t.slip);
        c.fx_n.push(t.fx_n);
        c.fz_n.push(t.fz_n);
        c.mu_max.push(t.mu_max);
        c.optimal_slip.push(t.optimal_slip);
        c.surface.push(side.get(t.surface).copied().unwrap_or(0));
        out.aux.brake_pressure_bar[w].push(state.pressure_bar[w]);
    }
    out.aux.engine_torque_nm.push(driveline.engine_torque_nm);
    out.aux
        .engine_speed_rad_s
        .push(driveline.engine_speed_rad_s);
    out.aux.gear.push(state.gear as f64 + 1.0);
    out.aux.throttle.push(driveline.throttle);
}
