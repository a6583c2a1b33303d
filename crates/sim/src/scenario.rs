//! The scenario presets: the paper's CarSim experiments (Section 4) and low-friction cases.
//!
//! Contract: [`scenarios`] lists the paper's presets (the tuning panel's checks),
//! [`realistic_scenarios`] the imperfect-data ones of issue 21 (tyres unlike the table,
//! production sensors, a locked wheel, mild braking, a wrong torque signal), and
//! [`all_scenarios`] both; [`scenario`] finds one of all by name. The
//! paper's road of μmax = 1.074 is dry cement's curve scaled to that peak, so that truth
//! is *not* one of the table's six curves (see `docs/simulator.md`).

use roadid_core::{paper_road_table, Road};

use crate::control::BrakeControl;
use crate::model::Inputs;
use crate::params::{DrivenAxle, Profile, SimVehicle};
use crate::run::{Scenario, SensorNoise};
use crate::sensors::SensorModel;
use crate::tyre::{Surface, Track, TyreModel};

const KMH: f64 = 1.0 / 3.6;

/// The paper's test road: μmax 1.074 (Section 4.1), with dry cement's shape.
///
/// The paper's Fig. 7 shows the measured μ-s points "close to the μ-s curve of dry
/// cement", so the truth is dry cement's Burckhardt curve scaled by 1.074 / 1.0893: the
/// same shape, the preset peak. (A Magic Formula truth of the same peak lies between wet
/// asphalt and dry cement at the slips of a traction run; the defaults' measurement
/// covers such roads separately.)
pub fn paper_road() -> Surface {
    let roads = paper_road_table();
    let cement = roads
        .iter()
        .find(|r| r.name == "dry cement")
        .unwrap_or(&roads[0]);
    let k = PAPER_ROAD_MU_MAX / cement.peak().mu_max;
    let road = Road {
        name: "paper road (mu_max 1.074)".to_string(),
        c1: k * cement.c1,
        c2: cement.c2,
        c3: k * cement.c3,
    };
    Surface::new(road.name.clone(), TyreModel::Burckhardt(road))
}

/// The μmax the paper preset in CarSim.
pub const PAPER_ROAD_MU_MAX: f64 = 1.074;

fn table(name: &str) -> Surface {
    let roads = paper_road_table();
    let road = roads.iter().find(|r| r.name == name).unwrap_or(&roads[0]);
    Surface::table(road)
}

/// Full pedal (150 bar) from `start_s`, reached in 0.15 s.
fn emergency_pedal(start_s: f64) -> Profile {
    Profile::new(&[(0.0, 0.0), (start_s, 0.0), (start_s + 0.15, 150.0)])
}

fn abs(pedal: Profile) -> BrakeControl {
    BrakeControl::ThresholdAbs {
        pedal,
        release_slip: 0.2,
        apply_slip: 0.1,
    }
}

/// The fields every preset shares: the default vehicle and typical sensor noise.
fn preset(
    name: &'static str,
    description: &'static str,
    track: Track,
    inputs: Inputs,
    initial_speed_m_s: f64,
) -> Scenario {
    Scenario {
        name,
        description,
        vehicle: SimVehicle::default(),
        track,
        inputs,
        initial_speed_m_s,
        initial_gear: 0,
        duration_s: 10.0,
        stop_speed_m_s: -1.0,
        noise: SensorNoise::TYPICAL,
        sensors: SensorModel::IDEAL,
        estimator_in_the_loop: false,
    }
}

fn braking(
    name: &'static str,
    description: &'static str,
    track: Track,
    speed_kmh: f64,
    brake: BrakeControl,
) -> Scenario {
    let inputs = Inputs {
        throttle: Profile::zero(),
        brake,
    };
    Scenario {
        initial_gear: 3,
        stop_speed_m_s: 2.0,
        ..preset(name, description, track, inputs, speed_kmh * KMH)
    }
}

fn traction(
    name: &'static str,
    description: &'static str,
    track: Track,
    throttle: Profile,
    duration_s: f64,
) -> Scenario {
    let inputs = Inputs {
        throttle,
        brake: BrakeControl::Pedal(Profile::zero()),
    };
    Scenario {
        duration_s,
        ..preset(name, description, track, inputs, 10.0 * KMH)
    }
}

pub fn scenarios() -> Vec<Scenario> {
    let split = Track {
        left: vec![(f64::NEG_INFINITY, table("dry asphalt"))],
        right: vec![
            (f64::NEG_INFINITY, table("wet asphalt")),
            (25.0, table("snow")),
        ],
        grade: 0.0,
    };
    vec![
        braking(
            "paper-braking",
            "Emergency braking at 0.2 s from 120 km/h with threshold ABS on the paper's road, mu_max 1.074 (Figs. 5-10).",
            Track::uniform(paper_road()),
            120.0,
            abs(emergency_pedal(0.2)),
        ),
        traction(
            "paper-traction",
            "Throttle with a dip to 15 % in a high gear, on the paper's road, mu_max 1.074 (Figs. 11-16).",
            Track::uniform(paper_road()),
            Profile::new(&[(0.0, 0.0), (0.5, 0.9), (7.0, 0.9), (7.5, 0.15), (11.0, 0.15), (11.5, 0.8), (15.0, 0.8)]),
            15.0,
        ),
        Scenario {
            estimator_in_the_loop: true,
            ..braking(
                "paper-joint-braking",
                "Braking from 140 km/h over dry asphalt, wet asphalt and snow, PID slip control at the identified s_op (Figs. 17-21).",
                Track::joint(vec![
                    (f64::NEG_INFINITY, table("dry asphalt")),
                    (30.0, table("wet asphalt")),
                    (60.0, table("snow")),
                ]),
                140.0,
                BrakeControl::SlipPid { pedal: emergency_pedal(0.2), kp_bar: 600.0, ki_bar_s: 12000.0, kd_bar_s: 0.0 },
            )
        },
        braking("snow-braking", "Braking from 60 km/h on snow with threshold ABS.", Track::uniform(table("snow")), 60.0, abs(emergency_pedal(0.2))),
        braking("ice-braking", "Braking from 40 km/h on ice with threshold ABS.", Track::uniform(table("ice")), 40.0, abs(emergency_pedal(0.2))),
        braking(
            "split-mu-braking",
            "Braking from 80 km/h with the left wheels on dry asphalt and the right on wet asphalt, then snow from 25 m.",
            split,
            80.0,
            abs(emergency_pedal(0.2)),
        ),
        traction(
            "high-to-low-traction",
            "Full throttle from 10 km/h on dry asphalt onto snow at 20 m.",
            Track::joint(vec![(f64::NEG_INFINITY, table("dry asphalt")), (20.0, table("snow"))]),
            Profile::new(&[(0.0, 0.0), (0.3, 1.0)]),
            8.0,
        ),
    ]
}

/// A Magic Formula surface, named by its figures.
fn magic_formula(mu_max: f64, optimal_slip: f64, shape: f64) -> Surface {
    Surface::new(
        format!("Magic Formula {mu_max} at s {optimal_slip}, C {shape}"),
        TyreModel::magic_formula_shaped(mu_max, optimal_slip, shape),
    )
}

/// A brush-model surface, named by its figures.
fn brush(mu_max: f64, slip_stiffness: f64) -> Surface {
    Surface::new(
        format!("brush {mu_max}, C_s {slip_stiffness}"),
        TyreModel::Brush {
            mu_max,
            slip_stiffness,
        },
    )
}

/// The imperfect-data scenarios: what real logs bring (issue 21).
pub fn realistic_scenarios() -> Vec<Scenario> {
    let mut rear_driven = SimVehicle::default();
    rear_driven.driveline.ratios.driven_axle = DrivenAxle::Rear;
    let pulses = |level: f64, period_s: f64, until_s: f64| {
        let mut points = vec![(0.0, 0.0)];
        let mut t = 0.5;
        while t < until_s {
            points.extend([
                (t, 0.0),
                (t + 0.2, level),
                (t + period_s / 2.0, level),
                (t + period_s / 2.0 + 0.2, 0.0),
            ]);
            t += period_s;
        }
        Profile::new(&points)
    };
    vec![
        Scenario {
            sensors: SensorModel::PRODUCTION,
            ..braking(
                "production-abs",
                "ABS stop from 100 km/h on a Magic Formula road of 1.15 at s 0.15, through production sensors: 100 Hz CAN, a 10 Hz GNSS speed 0.1 s late, a_x 0.05 m/s² off, brake torque 15 % high.",
                Track::uniform(magic_formula(1.15, 0.15, 1.65)),
                100.0,
                abs(emergency_pedal(0.2)),
            )
        },
        braking(
            "mild-wet-braking",
            "Mild braking (about 0.33 g) from 80 km/h on a wet road of 0.78 at s 0.11: the slip stays far below the peak.",
            Track::uniform(magic_formula(0.78, 0.11, 1.5)),
            80.0,
            BrakeControl::Pedal(Profile::new(&[(0.0, 0.0), (0.2, 0.0), (0.6, 21.0)])),
        ),
        braking(
            "locked-wheel-stop",
            "Full pedal without ABS from 60 km/h on a road of 0.5: the wheels lock.",
            Track::uniform(magic_formula(0.5, 0.1, 1.65)),
            60.0,
            BrakeControl::Pedal(emergency_pedal(0.2)),
        ),
        traction(
            "slope-traction",
            "Throttle with a dip on a brush-model tyre of 1.0 whose low-slip slope (C_s 14) is half the table's.",
            Track::uniform(brush(1.0, 14.0)),
            Profile::new(&[(0.0, 0.0), (0.5, 0.9), (5.0, 0.9), (5.5, 0.3), (8.0, 0.3), (8.5, 0.9), (12.0, 0.9)]),
            12.0,
        ),
        Scenario {
            vehicle: rear_driven,
            ..traction(
                "rwd-wet-traction",
                "Rear-wheel drive, full throttle from 10 km/h on a wet Magic Formula road of 0.6 at s 0.09 (C 1.4).",
                Track::uniform(magic_formula(0.6, 0.09, 1.4)),
                Profile::new(&[(0.0, 0.0), (0.3, 1.0)]),
                8.0,
            )
        },
        Scenario {
            sensors: SensorModel {
                torque_gain: 4.0,
                ..SensorModel::IDEAL
            },
            initial_speed_m_s: 1.0,
            ..traction(
                "creep-wrong-torque",
                "A parking-lot creep on dry asphalt in throttle pulses, whose torque signal reads four times too high (a wrong engine-torque map).",
                Track::uniform(table("dry asphalt")),
                pulses(0.08, 3.0, 20.0),
                20.0,
            )
        },
    ]
}

/// The paper's presets and the imperfect-data ones.
pub fn all_scenarios() -> Vec<Scenario> {
    let mut all = scenarios();
    all.extend(realistic_scenarios());
    all
}

pub fn scenario(name: &str) -> Option<Scenario> {
    all_scenarios().into_iter().find(|s| s.name == name)
}
