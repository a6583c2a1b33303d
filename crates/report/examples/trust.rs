//! Whether an identification can be trusted: the measurement behind issue 21's figures
//! in `docs/method.md` ("Knowing when it does not know").
//!
//! `cargo run --release -p roadid-report --example trust [held-out | held-out-b | held-out-v3 | held-out-v2 | held-out-v1]`
//!
//! Runs every simulator scenario (the paper's and the imperfect-data ones) at 1 kHz and
//! at 100 Hz, over seeds 1–3, each log read as a file of it would be (its channels mapped
//! by name, a slow or late speed fused with a_x: `roadid_core::fusion`), or a held-out
//! set: with `held-out` seven scenarios on tyres and sensors no default was tuned on,
//! seeds 4001–4003; with `held-out-b` seven more of other tyres and sensors, seeds
//! 5001–5003, defined before their first run. The first set's scenarios with seeds
//! 3001–3003 (`held-out-v3`) were the held-out set until a rule (a `force_lag` flag) was
//! dropped after a look at them, and with seeds 2001–2003 (`held-out-v2`) until the
//! `force_outlier` bound's update interval was chosen after a look at them;
//! `held-out-v1` (other scenarios, seeds 1001–1003) was looked at once while the first
//! rules were made: all are development data now (see `docs/method.md`). For the
//! default configuration and the paper's plain method, side by side on the same logs, it
//! prints per scenario and over all four wheels:
//! - `shown`: the share of samples that carry an identification (held or new);
//! - `wrong`: of those, the share more than 0.1 off the true μmax (confident-wrong);
//! - `band`: of those, the share whose [mu_max_lo, mu_max_hi] holds the true μmax;
//! - `hit`: where the true slip over the last T reached half the true s_op, the share
//!   identified within 0.1 of the truth (`-` where it never did); `rolling` the same
//!   over those samples whose wheel is not truly locked (braked at a true slip of
//!   `LOCK_SLIP` or more), since a locked wheel's torque is the brake's and no μmax can
//!   be identified from it;
//! - `missed`: the excited samples not identified right, as shares of them, by why:
//!   shown but wrong, or the first flag of `MISS_REASONS` they carry;
//! - `lock`, `fbal`, `outl`: the shares of samples flagged `wheel_locked`,
//!   `force_balance` and `force_outlier`;
//! - `cal`: the calibration curve, over the whole set: for confidence in [0.3, 0.5),
//!   [0.5, 0.7), [0.7, 0.9) and [0.9, 1], the share of shown identifications within 0.1;
//! - `lat`: the worst latency after a road change [s], from the change under a wheel to
//!   its first identification within 0.1 of the new road (`-` without a change; `never`
//!   counts the changes after which the wheel was excited but never right).

use roadid_core::sliding::LOCK_SLIP;
use roadid_core::{identify_log, Config, SampleFlags, WheelEstimate};
use roadid_io::log::log_from_table;
use roadid_sim::tyre::{Surface, Track, TyreModel};
use roadid_sim::{all_scenarios, scenario, simulate, Scenario, SensorModel, SimLog, SimOptions};

const TOLERANCE: f64 = 0.1;

#[derive(Default)]
struct Tally {
    samples: usize,
    shown: usize,
    wrong: usize,
    in_band: usize,
    excited: usize,
    hits: usize,
    /// The excited samples whose wheel is not truly locked (braked at a true slip of
    /// [`LOCK_SLIP`] or more), and of those the hits: a locked wheel's torque is the
    /// brake's, so no μmax can come of it.
    excited_rolling: usize,
    hits_rolling: usize,
    locked: usize,
    balance: usize,
    outliers: usize,
    latency: Option<f64>,
    changes: usize,
    missed: usize,
    /// Per confidence bin of [`CONFIDENCE_BINS`]: (shown, right).
    calibration: [(usize, usize); 4],
    /// The excited samples not identified right, by why: [`MISS_REASONS`].
    misses: [usize; MISS_REASONS.len()],
}

/// Why an excited sample was not identified right: shown but wrong, or the first of
/// these flags it carries, or `other` (another flag, or none: not yet identified, or
/// the held identification dropped).
const MISS_REASONS: [(SampleFlags, &str); 10] = [
    (SampleFlags::empty(), "wrong"),
    (SampleFlags::WHEEL_LOCKED, "locked"),
    (SampleFlags::LOW_SPEED, "slow"),
    (SampleFlags::LOW_EXCITATION, "lowexc"),
    (SampleFlags::FORCE_BALANCE, "balance"),
    (SampleFlags::STALE_INPUT, "stale"),
    (SampleFlags::LOW_RATE, "rate"),
    (SampleFlags::AMBIGUOUS, "ambiguous"),
    (SampleFlags::TORQUE_SCALED, "scaled"),
    (SampleFlags::empty(), "other"),
];

/// The calibration curve's confidence bins' lower edges.
const CONFIDENCE_BINS: [f64; 4] = [0.3, 0.5, 0.7, 0.9];

impl Tally {
    fn add(&mut self, sim: &SimLog, out: &[[WheelEstimate; 4]], window_s: f64) {
        for w in 0..4 {
            let truth = &sim.truth[w];
            let mut change: Option<f64> = None;
            let mut excited_since = false;
            let mut recent: std::collections::VecDeque<(f64, f64)> = Default::default();
            for (i, e) in out.iter().map(|e| &e[w]).enumerate() {
                let t = sim.log.time_s[i];
                let (mu_true, s_op) = (truth.mu_max[i], truth.optimal_slip[i]);
                recent.push_back((t, truth.slip[i].abs()));
                while recent.front().is_some_and(|&(t0, _)| t0 < t - window_s) {
                    recent.pop_front();
                }
                if i > 0 && truth.surface[i] != truth.surface[i - 1] {
                    self.missed += usize::from(change.is_some() && excited_since);
                    change = Some(t);
                    excited_since = false;
                    self.changes += 1;
                }
                self.samples += 1;
                self.locked += usize::from(e.flags.contains(SampleFlags::WHEEL_LOCKED));
                self.balance += usize::from(e.flags.contains(SampleFlags::FORCE_BALANCE));
                self.outliers += usize::from(e.flags.contains(SampleFlags::FORCE_OUTLIER));
                let right = e
                    .identification
                    .is_some_and(|id| (id.mu_max - mu_true).abs() <= TOLERANCE);
                if let Some(id) = e.identification {
                    if let Some(bin) = CONFIDENCE_BINS.iter().rposition(|&b| id.confidence >= b) {
                        self.calibration[bin].0 += 1;
                        self.calibration[bin].1 += usize::from(right);
                    }
                    self.shown += 1;
                    self.wrong += usize::from(!right);
                    self.in_band += usize::from(id.mu_max_lo <= mu_true && mu_true <= id.mu_max_hi);
                }
                let max_slip = recent.iter().map(|&(_, s)| s).fold(0.0, f64::max);
                if max_slip >= 0.5 * s_op {
                    excited_since = true;
                    self.excited += 1;
                    self.hits += usize::from(right);
                    let locked = truth.fx_n[i] < 0.0 && truth.slip[i] >= LOCK_SLIP;
                    if !locked {
                        self.excited_rolling += 1;
                        self.hits_rolling += usize::from(right);
                    }
                    if !right {
                        self.misses[miss_reason(e)] += 1;
                    }
                }
                if let Some(since) = change.filter(|_| right && e.updated) {
                    let lat = t - since;
                    self.latency = Some(self.latency.map_or(lat, |l: f64| l.max(lat)));
                    change = None;
                }
            }
            self.missed += usize::from(change.is_some() && excited_since);
        }
    }

    /// Adds `other`'s sample counts and calibration bins; latencies stay per scenario.
    fn add_counts(&mut self, other: &Tally) {
        for (a, b) in [
            (&mut self.samples, other.samples),
            (&mut self.shown, other.shown),
            (&mut self.wrong, other.wrong),
            (&mut self.in_band, other.in_band),
            (&mut self.excited, other.excited),
            (&mut self.hits, other.hits),
            (&mut self.excited_rolling, other.excited_rolling),
            (&mut self.hits_rolling, other.hits_rolling),
            (&mut self.locked, other.locked),
            (&mut self.balance, other.balance),
            (&mut self.outliers, other.outliers),
        ] {
            *a += b;
        }
        for (t, c) in self.misses.iter_mut().zip(other.misses) {
            *t += c;
        }
        for (t, c) in self.calibration.iter_mut().zip(other.calibration) {
            t.0 += c.0;
            t.1 += c.1;
        }
    }

    /// The excited samples' misses by reason, as shares of the excited samples.
    fn miss_line(&self) -> String {
        let parts: Vec<String> = MISS_REASONS
            .iter()
            .zip(&self.misses)
            .filter(|(_, &n)| n > 0)
            .map(|((_, name), &n)| format!("{name} {:.0}%", 100.0 * n as f64 / self.excited as f64))
            .collect();
        format!("missed {}", parts.join(", "))
    }

    /// The calibration curve: each bin's share right, and its count.
    fn calibration_line(&self) -> String {
        let bins: Vec<String> = CONFIDENCE_BINS
            .iter()
            .zip(&self.calibration)
            .map(|(b, &(n, right))| {
                if n == 0 {
                    format!("≥{b}: -")
                } else {
                    format!("≥{b}: {:.0}% of {n}", 100.0 * right as f64 / n as f64)
                }
            })
            .collect();
        format!("cal {}", bins.join(", "))
    }

    fn line(&self) -> String {
        let share = |n: usize, of: usize| {
            if of == 0 {
                "   -".to_string()
            } else {
                format!("{:3.0}%", 100.0 * n as f64 / of as f64)
            }
        };
        let latency = match (self.changes, self.missed, self.latency) {
            (0, _, _) => "-".to_string(),
            (_, m, _) if m > 0 => format!("never ({m} of {})", self.changes),
            (_, _, Some(l)) => format!("{l:.2}"),
            _ => "never".to_string(),
        };
        format!(
            "shown {} wrong {} band {} hit {} rolling {} lock {} fbal {} outl {} lat {latency}",
            share(self.shown, self.samples),
            share(self.wrong, self.shown),
            share(self.in_band, self.shown),
            share(self.hits, self.excited),
            share(self.hits_rolling, self.excited_rolling),
            share(self.locked, self.samples),
            share(self.balance, self.samples),
            share(self.outliers, self.samples),
        )
    }
}

/// The index in [`MISS_REASONS`] of why `e`, excited, was not identified right.
fn miss_reason(e: &WheelEstimate) -> usize {
    if e.identification.is_some() {
        return 0;
    }
    MISS_REASONS[1..]
        .iter()
        .position(|&(flag, _)| e.flags.intersects(flag))
        .map_or(MISS_REASONS.len() - 1, |i| i + 1)
}

fn mf(mu_max: f64, optimal_slip: f64, shape: f64) -> Surface {
    Surface::new(
        format!("MF {mu_max}"),
        TyreModel::magic_formula_shaped(mu_max, optimal_slip, shape),
    )
}

/// A brush-model surface.
fn brush(mu_max: f64, slip_stiffness: f64) -> Surface {
    Surface::new(
        format!("brush {mu_max}"),
        TyreModel::Brush {
            mu_max,
            slip_stiffness,
        },
    )
}

/// The preset `from` as `name`, on `track` through `sensors`.
fn with(name: &'static str, from: &str, track: Track, sensors: SensorModel) -> Scenario {
    Scenario {
        name,
        track,
        sensors,
        ..scenario(from).expect("a preset")
    }
}

/// The held-out set: tyres and sensors no rule or default was made on, defined before
/// its first run.
fn held_out() -> Vec<Scenario> {
    let can = SensorModel {
        can_rate_hz: Some(100.0),
        torque_gain: 0.92,
        ..SensorModel::IDEAL
    };
    vec![
        with(
            "held2-abs-mf-c1.45",
            "paper-braking",
            Track::uniform(mf(0.85, 0.11, 1.45)),
            can,
        ),
        with(
            "held2-abs-brush",
            "snow-braking",
            Track::uniform(brush(0.45, 12.0)),
            SensorModel::IDEAL,
        ),
        with(
            "held2-wet-to-dry",
            "paper-joint-braking",
            Track::joint(vec![
                (f64::NEG_INFINITY, mf(0.6, 0.1, 1.6)),
                (30.0, mf(1.05, 0.15, 1.7)),
            ]),
            SensorModel::IDEAL,
        ),
        with(
            "held2-rwd-brush",
            "rwd-wet-traction",
            Track::uniform(brush(0.8, 30.0)),
            SensorModel::IDEAL,
        ),
        with(
            "held2-locked-dry",
            "locked-wheel-stop",
            Track::uniform(mf(0.95, 0.14, 1.7)),
            SensorModel::IDEAL,
        ),
        with(
            "held2-gnss",
            "production-abs",
            Track::uniform(mf(0.7, 0.1, 1.5)),
            SensorModel::PRODUCTION,
        ),
        with(
            "held2-mild-low",
            "mild-wet-braking",
            Track::uniform(mf(0.3, 0.07, 1.4)),
            SensorModel::IDEAL,
        ),
    ]
}

/// The second held-out set: seven scenarios of new tyres and sensors, defined on
/// 2026-12-21 before their first run (after the forgetting time's choice), seeds
/// 5001–5003. Never tuned on.
fn held_out_b() -> Vec<Scenario> {
    let bus = |rate_hz: f64, gain: f64| SensorModel {
        can_rate_hz: Some(rate_hz),
        torque_gain: gain,
        ..SensorModel::IDEAL
    };
    vec![
        with(
            "heldb-abs-mf-c1.65",
            "paper-braking",
            Track::uniform(mf(1.0, 0.13, 1.65)),
            bus(50.0, 1.07),
        ),
        with(
            "heldb-abs-brush-can",
            "snow-braking",
            Track::uniform(brush(0.6, 18.0)),
            bus(100.0, 1.0),
        ),
        with(
            "heldb-dry-to-wet",
            "paper-joint-braking",
            Track::joint(vec![
                (f64::NEG_INFINITY, mf(1.1, 0.16, 1.8)),
                (25.0, mf(0.55, 0.09, 1.5)),
            ]),
            SensorModel {
                accel_bias_m_s2: -0.08,
                ..SensorModel::IDEAL
            },
        ),
        with(
            "heldb-rwd-mf",
            "rwd-wet-traction",
            Track::uniform(mf(0.5, 0.1, 1.5)),
            SensorModel::IDEAL,
        ),
        with(
            "heldb-locked-brush",
            "locked-wheel-stop",
            Track::uniform(brush(0.7, 20.0)),
            SensorModel::IDEAL,
        ),
        with(
            "heldb-production",
            "production-abs",
            Track::uniform(mf(0.95, 0.12, 1.6)),
            SensorModel {
                torque_gain: 0.88,
                ..SensorModel::PRODUCTION
            },
        ),
        with(
            "heldb-mild-mf",
            "mild-wet-braking",
            Track::uniform(mf(0.7, 0.11, 1.7)),
            SensorModel::IDEAL,
        ),
    ]
}

/// The first held-out set, looked at once while the rules were made.
fn held_out_v1() -> Vec<Scenario> {
    let gain = |g: f64| SensorModel {
        torque_gain: g,
        ..SensorModel::IDEAL
    };
    vec![
        with(
            "held-abs-mf-c1.9",
            "production-abs",
            Track::uniform(mf(0.9, 0.12, 1.9)),
            SensorModel::PRODUCTION,
        ),
        with(
            "held-abs-brush",
            "snow-braking",
            Track::uniform(brush(0.7, 25.0)),
            gain(0.9),
        ),
        with(
            "held-abs-snowy-c1.3",
            "ice-braking",
            Track::uniform(mf(0.35, 0.08, 1.3)),
            SensorModel::IDEAL,
        ),
        with(
            "held-dry-to-wet",
            "paper-braking",
            Track::joint(vec![
                (f64::NEG_INFINITY, mf(1.0, 0.14, 1.6)),
                (60.0, mf(0.5, 0.1, 1.5)),
            ]),
            SensorModel::IDEAL,
        ),
        with(
            "held-locked-c1.5",
            "locked-wheel-stop",
            Track::uniform(mf(0.3, 0.09, 1.5)),
            SensorModel::IDEAL,
        ),
        with(
            "held-mild-braking",
            "mild-wet-braking",
            Track::uniform(mf(0.95, 0.13, 1.8)),
            gain(1.1),
        ),
        with(
            "held-traction-brush",
            "slope-traction",
            Track::uniform(brush(0.9, 40.0)),
            SensorModel::IDEAL,
        ),
    ]
}

fn main() {
    let (set, seeds): (Vec<Scenario>, [u64; 3]) = match std::env::args().nth(1).as_deref() {
        Some("held-out") => (held_out(), [4001, 4002, 4003]),
        Some("held-out-b") => (held_out_b(), [5001, 5002, 5003]),
        Some("held-out-v3") => (held_out(), [3001, 3002, 3003]),
        Some("held-out-v2") => (held_out(), [2001, 2002, 2003]),
        Some("held-out-v1") => (held_out_v1(), [1001, 1002, 1003]),
        _ => (all_scenarios(), [1, 2, 3]),
    };
    let configs = [("default", Config::default()), ("paper", Config::paper())];
    for rate_hz in [1000.0, 100.0] {
        println!("## {rate_hz} Hz, seeds {seeds:?}");
        let mut totals: Vec<Tally> = configs.iter().map(|_| Tally::default()).collect();
        for s in &set {
            let mut tallies: Vec<Tally> = configs.iter().map(|_| Tally::default()).collect();
            for seed in seeds {
                let sim = simulate(s, SimOptions { seed, rate_hz });
                // The log as a user's file of it is read: its channels mapped by name,
                // a slow or late speed fused with a_x.
                let table = sim.to_table();
                for ((_, base), tally) in configs.iter().zip(&mut tallies) {
                    let config = Config {
                        vehicle: sim.vehicle.clone(),
                        ..base.clone()
                    };
                    let Ok(read) = log_from_table(&table, &[], s.name, &config) else {
                        continue;
                    };
                    let mut out = Vec::new();
                    if identify_log(&read.log, &config, |_, e| out.push(*e)).is_ok() {
                        tally.add(&sim, &out, config.estimator.window_s);
                    }
                }
            }
            for ((name, _), (tally, total)) in configs.iter().zip(tallies.iter().zip(&mut totals)) {
                println!("{:22} {name:8} {}", s.name, tally.line());
                if tally.excited > tally.hits {
                    println!("{:22} {name:8} {}", "", tally.miss_line());
                }
                total.add_counts(tally);
            }
        }
        for ((name, _), total) in configs.iter().zip(&totals) {
            println!("{:22} {name:8} {}", "all", total.line());
            println!("{:22} {name:8} {}", "all", total.calibration_line());
        }
    }
}
