//! From a [`Table`] (CSV or MDF4) to the estimator's [`Log`]: mapping, units, derived
//! signals and checks.
//!
//! Contract:
//! - Each roadid signal (`roadid_core::input::SIGNALS`) comes from the channel the
//!   configuration's `input.channels` names, or else the one [`crate::guess`] finds.
//! - Units (the log's, or `input.units`) are converted to SI by [`crate::units`]; an
//!   unknown unit is an error naming the signal, the channel and the accepted units.
//! - `time` and the four wheel speeds are required. Wheel torque, `vx` and `ax` are
//!   measured where the log has them and derived ([`crate::derive`]) where it does not:
//!   torque from `engine_torque` and `gear` and from brake pressures, `vx` from the wheels,
//!   `ax` from `vx`. A required signal with neither is an error saying what it could be
//!   mapped or derived from. [`LoadedLog::signals`] says where each signal came from.
//! - Time must strictly increase (an error names the line), at a rate of at most
//!   [`MAX_RATE_HZ`] (a faster one is a mislabelled unit: an error says so). Irregular
//!   sampling is accepted and reported in [`LogSummary`], and so are NaN and infinite
//!   samples, which the estimator skips.
//! - Each of the estimator's signals passes the plausibility screen ([`crate::screen`]):
//!   sentinels, values outside their physical range and dead channels become missing,
//!   and [`LogSummary::checks`] says what was found where.
//! - Optional truth: `mu_max_true`, `road_true`, or per wheel `mu_max_true_fl` …
//!   (a per-wheel column wins over the shared one).

use roadid_can::Database;
use roadid_core::fusion;
use roadid_core::input::DrivenAxle;
use roadid_core::limits::{SignalKind, SignalLimits};
use roadid_core::{Config, Log, Wheel};

use crate::derive::{self, ACCEL_HALF_WINDOW_S};
use crate::error::LogError;
use crate::guess::guess;
use crate::mdf_select::{Catalogue, Opened};
use crate::screen::{screen, Axis, SignalCheck};
use crate::source::Source;
use crate::table::{Channel, Table, Values};
use crate::units::{to_si, Quantity};

/// The fastest sampling a vehicle log is taken to have: a median interval shorter than
/// 1/this is a time unit mislabelled (seconds read as microseconds), not a log.
pub const MAX_RATE_HZ: f64 = 100_000.0;

/// Per-wheel ground truth, where the log has it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Truth {
    pub mu_max: [Option<Vec<f64>>; 4],
    pub road: [Option<Labels>; 4],
}

/// A text column as its distinct labels and one code per sample: a road truth column
/// holds a handful of names over a whole log, so it is kept, copied, sent to the workers
/// and compared as codes (a 10-minute 1 kHz log: 600 000 `u32`s per wheel, not 600 000
/// `String`s).
///
/// Contract: every code indexes the labels, and the labels are distinct, so two samples
/// have the same text exactly when they have the same code.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Labels {
    labels: Vec<String>,
    codes: Vec<u32>,
}

impl Labels {
    /// The column of `texts`, its labels in order of first appearance. A sample with its
    /// predecessor's text (most of them, in a road column) is coded without a lookup.
    pub fn from_texts<S: AsRef<str>>(texts: &[S]) -> Labels {
        let mut labels: Vec<String> = Vec::new();
        let mut seen = std::collections::HashMap::new();
        let mut last: Option<(&str, u32)> = None;
        let codes = texts
            .iter()
            .map(|t| {
                let t = t.as_ref();
                if let Some((_, code)) = last.filter(|&(text, _)| text == t) {
                    return code;
                }
                let code = *seen.entry(t).or_insert_with(|| {
                    labels.push(t.to_string());
                    labels.len() as u32 - 1
                });
                last = Some((t, code));
                code
            })
            .collect();
        Labels { labels, codes }
    }

    /// The column of `codes` into `labels`, as a message carries it; `None` when a code
    /// has no label or two labels are the same.
    pub fn from_parts(labels: Vec<String>, codes: Vec<u32>) -> Option<Labels> {
        let distinct = labels
            .iter()
            .collect::<std::collections::HashSet<_>>()
            .len();
        let indexed = codes.iter().all(|&k| (k as usize) < labels.len());
        (distinct == labels.len() && indexed).then_some(Labels { labels, codes })
    }

    pub fn len(&self) -> usize {
        self.codes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.codes.is_empty()
    }

    /// The distinct labels.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// Each sample's label, as an index into [`Labels::labels`].
    pub fn codes(&self) -> &[u32] {
        &self.codes
    }

    /// Sample `i`'s text.
    pub fn get(&self, i: usize) -> Option<&str> {
        let code = *self.codes.get(i)?;
        self.labels.get(code as usize).map(String::as_str)
    }

    /// The first `n` samples (the labels kept whole).
    fn first(&self, n: usize) -> Labels {
        Labels {
            labels: self.labels.clone(),
            codes: self.codes[..n.min(self.codes.len())].to_vec(),
        }
    }
}

impl Truth {
    pub fn is_empty(&self) -> bool {
        self.mu_max.iter().all(Option::is_none) && self.road.iter().all(Option::is_none)
    }

    /// The truth of the first `n` samples: `truth` itself when no column is longer, else
    /// a copy cut to `n`.
    pub fn share_first(truth: &std::sync::Arc<Truth>, n: usize) -> std::sync::Arc<Truth> {
        let columns = truth.mu_max.iter().flatten().map(Vec::len);
        let longest = columns
            .chain(truth.road.iter().flatten().map(Labels::len))
            .max();
        if longest.is_none_or(|len| len <= n) {
            truth.clone()
        } else {
            std::sync::Arc::new(truth.cut(n))
        }
    }

    /// The truth of the first `n` samples.
    pub fn cut(&self, n: usize) -> Truth {
        fn first(v: &Option<Vec<f64>>, n: usize) -> Option<Vec<f64>> {
            v.as_ref().map(|v| v[..n.min(v.len())].to_vec())
        }
        Truth {
            mu_max: std::array::from_fn(|w| first(&self.mu_max[w], n)),
            road: std::array::from_fn(|w| self.road[w].as_ref().map(|r| r.first(n))),
        }
    }
}

/// What a calibration engineer wants to know about a log before trusting it.
#[derive(Debug, Clone, PartialEq)]
pub struct LogSummary {
    pub samples: usize,
    pub duration_s: f64,
    /// Median sampling interval.
    pub median_dt_s: f64,
    /// Intervals more than 1.5× the median (gaps), or less than half of it.
    pub irregular_intervals: usize,
    /// Samples with a value missing in one of the estimator's signals: not finite in
    /// the log, or made missing by the plausibility screen ([`LogSummary::checks`]).
    pub non_finite_samples: usize,
    /// The first such sample (0-based), and its line in a CSV file.
    pub first_non_finite_sample: Option<usize>,
    pub first_non_finite_line: Option<u64>,
    pub channels: Vec<String>,
    /// How many of `channels` were not read (a big file is read in the channels its
    /// mapping uses: [`crate::Table::unread`]).
    pub unread_channels: usize,
    /// What the plausibility screen found in each of the estimator's signals
    /// ([`crate::screen`]), in signal order.
    pub checks: Vec<SignalCheck>,
    /// What reading the file did beyond parsing it ([`crate::Table::notes`]).
    pub notes: Vec<String>,
}

impl LogSummary {
    /// What reading the file did, then one line per signal the screen changed: what, how
    /// many, where first.
    pub fn warnings(&self) -> Vec<String> {
        let checks = self.checks.iter().filter(|c| c.has_findings());
        (self.notes.iter().cloned())
            .chain(checks.map(ToString::to_string))
            .collect()
    }
}

/// Where a signal came from.
#[derive(Debug, Clone, PartialEq)]
pub enum Origin {
    /// A log channel, named in the configuration or guessed from its name.
    Measured {
        channel: String,
        unit: String,
        guessed: bool,
    },
    /// Computed from other signals; the text says how.
    Derived(String),
    /// A log channel corrected with other signals ([`roadid_core::fusion`]: a slow or
    /// late vehicle speed with the accelerometer); the text says how.
    Fused { channel: String, how: String },
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Origin::Measured {
                channel,
                unit,
                guessed,
            } => {
                let unit = if unit.is_empty() { "no unit" } else { unit };
                let how = if *guessed { "guessed" } else { "configured" };
                write!(f, "measured: {channel} [{unit}] ({how})")
            }
            Origin::Derived(how) => write!(f, "derived: {how}"),
            Origin::Fused { how, .. } => write!(f, "fused: {how}"),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct SignalOrigin {
    pub signal: &'static str,
    pub origin: Origin,
}

#[derive(Debug, Clone, PartialEq)]
pub struct LoadedLog {
    pub log: Log,
    pub truth: Truth,
    pub summary: LogSummary,
    /// Where each of the estimator's signals came from, in signal order.
    pub signals: Vec<SignalOrigin>,
}

/// A signal's values in SI and where they came from.
type Resolved = (Vec<f64>, Origin);

/// Engine torque, gear and master-cylinder pressure, where the log has them.
struct DriveInputs {
    engine: Option<Resolved>,
    gear: Option<Resolved>,
    master: Option<Resolved>,
}

struct Mapper<'a> {
    table: &'a Table,
    file: &'a str,
    lines: &'a [u64],
    config: &'a Config,
}

impl Mapper<'_> {
    /// The channel for `signal`: configured, else guessed. A configured name the log does
    /// not have is an error.
    fn channel(&self, signal: &str) -> Result<Option<(&Channel, bool)>, LogError> {
        if let Some(name) = self.config.input.channels.get(signal) {
            return match self.table.channel(name) {
                Some(c) => Ok(Some((c, false))),
                None => Err(self.missing(
                    signal,
                    &format!("input.channels maps it to {name:?}, which the log does not have"),
                )),
            };
        }
        // The file's own time base first: an MDF master, whatever its name.
        let master = (signal == "time").then_some(self.table.time_base).flatten();
        let found = master.filter(|&i| i < self.table.channels.len());
        let found = found.or_else(|| guess(self.table, signal));
        Ok(found.map(|i| (&self.table.channels[i], true)))
    }

    /// The signal is missing: what it needs, the channels that might carry it, and all
    /// the log has.
    fn missing(&self, signal: &str, hint: &str) -> LogError {
        let candidates = crate::guess::candidates(self.table, signal);
        let hint = if candidates.is_empty() {
            hint.to_string()
        } else {
            format!(
                "{hint}; perhaps {} (map one in input.channels)",
                candidates.join(" or ")
            )
        };
        LogError::MissingChannel {
            file: self.file.to_string(),
            channel: signal.to_string(),
            hint,
            available: self.table.names().join(", "),
        }
    }

    /// `signal` in SI, if the log has it.
    fn measured(&self, signal: &str, quantity: Quantity) -> Result<Option<Resolved>, LogError> {
        let Some((channel, guessed)) = self.channel(signal)? else {
            return Ok(None);
        };
        let values = self.numeric(channel)?;
        let unit = self
            .config
            .input
            .units
            .get(signal)
            .unwrap_or(&channel.unit)
            .clone();
        let radius = self.config.vehicle.wheel_radius_m;
        let scale = to_si(quantity, &unit, radius).ok_or_else(|| LogError::UnknownUnit {
            file: self.file.to_string(),
            signal: signal.to_string(),
            channel: channel.name.clone(),
            unit: unit.clone(),
            accepted: quantity.accepted().to_string(),
        })?;
        let origin = Origin::Measured {
            channel: channel.name.clone(),
            unit,
            guessed,
        };
        Ok(Some((values.iter().map(|v| v * scale).collect(), origin)))
    }

    fn required(&self, signal: &str, quantity: Quantity, hint: &str) -> Result<Resolved, LogError> {
        self.measured(signal, quantity)?
            .ok_or_else(|| self.missing(signal, hint))
    }

    fn numeric<'c>(&self, channel: &'c Channel) -> Result<&'c [f64], LogError> {
        match &channel.values {
            Values::Number(v) => Ok(v),
            Values::Text(v) => Err(LogError::NotANumber {
                file: self.file.to_string(),
                line: self.lines.first().copied().unwrap_or(0),
                column: self.column_of(&channel.name),
                channel: channel.name.clone(),
                text: v.first().cloned().unwrap_or_default(),
            }),
        }
    }

    fn column_of(&self, name: &str) -> usize {
        self.table
            .channels
            .iter()
            .position(|c| c.name == name)
            .map_or(0, |i| i + 1)
    }

    /// Time must strictly increase, at a rate no faster than [`MAX_RATE_HZ`].
    fn check_time(&self, time: &[f64], origin: &Origin) -> Result<(), LogError> {
        let column = match origin {
            Origin::Measured { channel, .. } | Origin::Fused { channel, .. } => {
                self.column_of(channel)
            }
            Origin::Derived(_) => 0,
        };
        self.check_increasing(time, column)?;
        let median_dt_s = median_interval(time);
        if median_dt_s > 0.0 && median_dt_s < 1.0 / MAX_RATE_HZ {
            let (channel, unit) = match origin {
                Origin::Measured { channel, unit, .. } => (channel.clone(), unit.clone()),
                Origin::Derived(_) | Origin::Fused { .. } => (String::new(), String::new()),
            };
            return Err(LogError::ImplausibleRate {
                file: self.file.to_string(),
                channel,
                unit,
                median_dt_s,
                limit_hz: MAX_RATE_HZ,
            });
        }
        Ok(())
    }

    fn check_increasing(&self, time: &[f64], column: usize) -> Result<(), LogError> {
        for (i, pair) in time.windows(2).enumerate() {
            // Written so that a NaN time fails too.
            if pair[1].partial_cmp(&pair[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(LogError::TimeNotIncreasing {
                    file: self.file.to_string(),
                    line: self.lines.get(i + 1).copied().unwrap_or(i as u64 + 2),
                    column,
                    previous: pair[0],
                    value: pair[1],
                });
            }
        }
        Ok(())
    }

    /// The vehicle-wide inputs wheel torque is derived from, read once for all wheels.
    fn drive_inputs(&self) -> Result<DriveInputs, LogError> {
        Ok(DriveInputs {
            engine: self.measured("engine_torque", Quantity::Torque)?,
            gear: self.measured("gear", Quantity::Count)?,
            master: self.measured("master_pressure", Quantity::Pressure)?,
        })
    }

    /// Wheel torque, measured or derived from the engine and the brakes. `drive` is read
    /// from the log the first time a wheel needs it.
    fn torque(&self, wheel: Wheel, drive: &mut Option<DriveInputs>) -> Result<Resolved, LogError> {
        let signal = format!("torque_{}", wheel.code());
        if let Some(measured) = self.measured(&signal, Quantity::Torque)? {
            return Ok(measured);
        }
        let input = &self.config.input;
        let drive = match drive {
            Some(d) => &*d,
            None => &*drive.insert(self.drive_inputs()?),
        };
        let (engine, gear) = (&drive.engine, &drive.gear);
        let pressure = match self.measured(
            &format!("brake_pressure_{}", wheel.code()),
            Quantity::Pressure,
        )? {
            Some(p) => Some((p, format!("brake_pressure_{}", wheel.code()))),
            None => drive
                .master
                .clone()
                .map(|p| (p, "master_pressure".to_string())),
        };
        let driven = wheel.is_front() == (input.driveline.driven_axle == DrivenAxle::Front);
        let mut parts = Vec::new();
        let mut total: Option<Vec<f64>> = None;
        let mut add = |values: Vec<f64>, how: String| {
            total = Some(match total.take() {
                Some(t) => t.iter().zip(&values).map(|(a, b)| a + b).collect(),
                None => values,
            });
            parts.push(how);
        };
        let engine_known = engine.is_some() && gear.is_some();
        if let (Some((te, _)), Some((g, _)), true) = (engine, gear, driven) {
            add(
                derive::traction_torque(te, g, &input.driveline),
                "engine_torque × i_g(gear) × i_0 × η / 2".to_string(),
            );
        }
        if let Some(((p, _), name)) = pressure {
            let gain = if wheel.is_front() {
                input.brakes.front_nm_per_bar
            } else {
                input.brakes.rear_nm_per_bar
            };
            add(
                derive::brake_torque(&p, gain),
                format!("−{gain} N·m/bar × {name}"),
            );
        }
        match total {
            Some(t) => Ok((t, Origin::Derived(parts.join(" ")))),
            None if engine_known => Ok((
                vec![0.0; self.table.rows()],
                Origin::Derived("0: a non-driven wheel, and the log has no brake pressure".into()),
            )),
            None => Err(self.missing(
                &signal,
                "wheel torque in N·m, traction positive; or engine_torque and gear (traction) \
                 and brake_pressure_* or master_pressure (braking) to derive it from",
            )),
        }
    }
}

/// A measured vehicle speed that comes too slowly or too late, fused with a measured a_x
/// ([`roadid_core::fusion`]); any other as it is.
fn fused_if_slow(time_s: &[f64], vx: Resolved, ax: &Resolved) -> Resolved {
    let (
        Origin::Measured { channel, unit, .. },
        Origin::Measured {
            channel: ax_name, ..
        },
    ) = (&vx.1, &ax.1)
    else {
        return vx;
    };
    let Some((fused, timing)) = fusion::fused_if_needed(time_s, &vx.0, &ax.0) else {
        return vx;
    };
    let period = (timing.update_period_s).map_or(String::new(), |p| {
        format!("updates every {} s, ", round_ms(p))
    });
    let how = format!(
        "{channel} [{unit}] ({period}{} s late) with {ax_name}: its last update, dated back \
         by the lag, plus a_x integrated since (a_x bias {:.3} m/s²)",
        round_ms(timing.lag_s),
        -timing.accel_bias_m_s2,
    );
    let channel = channel.clone();
    (fused, Origin::Fused { channel, how })
}

/// Seconds to the millisecond, as text without trailing zeros.
fn round_ms(s: f64) -> String {
    let ms = (s * 1e3).round() / 1e3;
    format!("{ms}")
}

fn derived_speed(
    m: &Mapper,
    time: &[f64],
    omega: [&[f64]; 4],
    torque: [&[f64]; 4],
    ax: Option<&[f64]>,
) -> Resolved {
    let r = m.config.vehicle.wheel_radius_m;
    let rim: [Vec<f64>; 4] = std::array::from_fn(|w| omega[w].iter().map(|o| o * r).collect());
    let axle = m.config.input.driveline.driven_axle;
    let how = match ax {
        Some(_) => "non-driven wheels' rim speed; under braking the fastest wheel or ax integrated",
        None => "non-driven wheels' rim speed; under braking the fastest wheel",
    };
    (
        derive::vehicle_speed(time, &rim, torque, ax, axle),
        Origin::Derived(how.to_string()),
    )
}

/// The four wheels' columns of a signal, each kept under its name, in wheel order, moved
/// rather than copied.
fn keep_wheels(
    keep: &mut impl FnMut(&'static str, Resolved) -> Vec<f64>,
    names: [&'static str; 4],
    resolved: [Resolved; 4],
) -> [Vec<f64>; 4] {
    let [fl, fr, rl, rr] = resolved;
    [
        keep(names[0], fl),
        keep(names[1], fr),
        keep(names[2], rl),
        keep(names[3], rr),
    ]
}

/// Where each of the estimator's signals would come from in `table`, each found on its
/// own: its channel (configured or guessed) and unit, how it would be derived, or why it
/// cannot be had. A missing signal does not hide the others: `roadid inspect` shows this
/// for a log that does not load.
pub fn signal_sources(
    table: &Table,
    file: &str,
    config: &Config,
) -> Vec<(&'static str, Result<String, LogError>)> {
    let m = Mapper {
        table,
        file,
        lines: &[],
        config,
    };
    let origin = |r: Result<Resolved, LogError>| r.map(|(_, o)| o.to_string());
    let mut out = vec![(
        "time",
        origin(m.required("time", Quantity::Time, "time in s or ms")),
    )];
    let omega_hint = "wheel speed in rad/s, rpm, or a rim speed in km/h; map it in input.channels";
    for s in ["omega_fl", "omega_fr", "omega_rl", "omega_rr"] {
        out.push((s, origin(m.required(s, Quantity::WheelSpeed, omega_hint))));
    }
    let mut drive = None;
    let names = ["torque_fl", "torque_fr", "torque_rl", "torque_rr"];
    for (name, wheel) in names.into_iter().zip(Wheel::ALL) {
        out.push((name, origin(m.torque(wheel, &mut drive))));
    }
    let optional = |signal, quantity, derived: &str| {
        m.measured(signal, quantity)
            .map(|r| r.map_or_else(|| derived.to_string(), |(_, o)| o.to_string()))
    };
    out.push((
        "vx",
        optional("vx", Quantity::Speed, "derived from the wheel speeds"),
    ));
    out.push((
        "ax",
        optional("ax", Quantity::Acceleration, "derived from vx"),
    ));
    out
}

/// Maps a parsed table to the estimator's log, its truth, its summary and its origins.
/// `lines` holds each row's line in the file (CSV); empty where there are none (MDF4).
pub fn log_from_table(
    table: &Table,
    lines: &[u64],
    file: &str,
    config: &Config,
) -> Result<LoadedLog, LogError> {
    let m = Mapper {
        table,
        file,
        lines,
        config,
    };
    let mut signals = Vec::new();
    let mut keep = |signal: &'static str, (values, origin): Resolved| {
        signals.push(SignalOrigin { signal, origin });
        values
    };
    let (time_s, time_origin) = m.required("time", Quantity::Time, "time in s or ms")?;
    m.check_time(&time_s, &time_origin)?;
    let time_s = keep("time", (time_s, time_origin));
    let limits = SignalLimits::new(config);
    let axis = Axis {
        time_s: &time_s,
        lines,
    };
    let mut checks = Vec::new();
    let mut screened = |signal: &'static str, kind, (mut values, origin): Resolved| {
        let measured = matches!(origin, Origin::Measured { .. });
        checks.push(screen(signal, kind, &mut values, measured, &limits, &axis));
        (values, origin)
    };
    let omega_hint = "wheel speed in rad/s, rpm, or a rim speed in km/h; map it in input.channels";
    let [a, b, c, d] = ["omega_fl", "omega_fr", "omega_rl", "omega_rr"]
        .map(|s| m.required(s, Quantity::WheelSpeed, omega_hint));
    let wheel = SignalKind::WheelSpeed;
    let omega_resolved = [
        screened("omega_fl", wheel, a?),
        screened("omega_fr", wheel, b?),
        screened("omega_rl", wheel, c?),
        screened("omega_rr", wheel, d?),
    ];
    let mut drive = None;
    let [a, b, c, d] = Wheel::ALL.map(|w| m.torque(w, &mut drive));
    let torque = SignalKind::WheelTorque;
    let torque_resolved = [
        screened("torque_fl", torque, a?),
        screened("torque_fr", torque, b?),
        screened("torque_rl", torque, c?),
        screened("torque_rr", torque, d?),
    ];
    let measured_ax = m
        .measured("ax", Quantity::Acceleration)?
        .map(|ax| screened("ax", SignalKind::Acceleration, ax));
    let measured_vx = m.measured("vx", Quantity::Speed)?;
    let vx = match measured_vx {
        Some(v) => v,
        None => {
            // Only a derived speed reads the wheels' columns here; they move into the log
            // below, uncopied.
            let omega = omega_resolved.each_ref().map(|(v, _)| v.as_slice());
            let torque = torque_resolved.each_ref().map(|(v, _)| v.as_slice());
            let ax = measured_ax.as_ref().map(|(a, _)| a.as_slice());
            derived_speed(&m, &time_s, omega, torque, ax)
        }
    };
    let vx = screened("vx", SignalKind::VehicleSpeed, vx);
    let ax = match measured_ax {
        Some(a) => a,
        None => screened(
            "ax",
            SignalKind::Acceleration,
            (
                derive::longitudinal_accel(&time_s, &vx.0, ACCEL_HALF_WINDOW_S),
                Origin::Derived(format!(
                    "vx's least-squares slope over ±{} s",
                    ACCEL_HALF_WINDOW_S
                )),
            ),
        ),
    };
    let vx = fused_if_slow(&time_s, vx, &ax);
    let vehicle_speed_m_s = keep("vx", vx);
    let longitudinal_accel_m_s2 = keep("ax", ax);
    let names = ["omega_fl", "omega_fr", "omega_rl", "omega_rr"];
    let wheel_speed_rad_s = keep_wheels(&mut keep, names, omega_resolved);
    let names = ["torque_fl", "torque_fr", "torque_rl", "torque_rr"];
    let wheel_torque_nm = keep_wheels(&mut keep, names, torque_resolved);
    let log = Log {
        time_s,
        vehicle_speed_m_s,
        longitudinal_accel_m_s2,
        wheel_speed_rad_s,
        wheel_torque_nm,
    };
    let mut summary = summarise(
        &log,
        table.names().iter().map(|s| s.to_string()).collect(),
        lines,
    );
    summary.checks = checks;
    summary.notes = table.notes.clone();
    summary.unread_channels = table.unread.len();
    Ok(LoadedLog {
        truth: truth(table),
        summary,
        log,
        signals,
    })
}

/// The truth columns a log may carry: `mu_max_true` and `road_true`, for all wheels.
const TRUTH_COLUMNS: [&str; 2] = ["mu_max_true", "road_true"];

/// A truth column's name for one wheel (`mu_max_true_fl`).
fn wheel_column(column: &str, wheel: Wheel) -> String {
    format!("{column}_{}", wheel.code())
}

fn truth(table: &Table) -> Truth {
    let numbers = |name: &str| {
        table
            .channel(name)
            .and_then(Channel::numbers)
            .map(<[f64]>::to_vec)
    };
    let texts = |name: &str| match table.channel(name).map(|c| &c.values) {
        Some(Values::Text(v)) => Some(Labels::from_texts(v)),
        Some(Values::Number(v)) => {
            let texts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
            Some(Labels::from_texts(&texts))
        }
        None => None,
    };
    // The four wheels' shared column, coded once.
    let [mu_max, road] = TRUTH_COLUMNS;
    let shared = texts(road);
    Truth {
        mu_max: Wheel::ALL.map(|w| numbers(&wheel_column(mu_max, w)).or_else(|| numbers(mu_max))),
        road: Wheel::ALL.map(|w| texts(&wheel_column(road, w)).or_else(|| shared.clone())),
    }
}

/// A parsed log before mapping: keep it to map again with another `input` configuration
/// without parsing again.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParsedLog {
    pub table: Table,
    /// Each row's line in a CSV file; empty for MDF4.
    pub lines: Vec<u64>,
}

/// Whether a file's name says MDF (`.mf4`, `.mdf`, INCA's `.dat`), whatever its case.
fn named_like_mdf(file: &str) -> bool {
    let ext = file.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase());
    matches!(ext.as_deref(), Some("mf4" | "mdf" | "dat"))
}

/// Parses a log's bytes: MDF (told by its identification block; a file named `.mf4`,
/// `.mdf` or `.dat` that is not MDF is an error saying so), a text CAN trace
/// (candump, `.asc`: [`crate::can_trace`]) or CSV. Raw bus frames (an MDF4 file's or a
/// trace's) are decoded with `databases` (DBC files), which a CSV log does not use.
pub fn parse_log(
    bytes: Vec<u8>,
    file: &str,
    databases: &[Database],
) -> Result<ParsedLog, LogError> {
    if crate::mdf::is_mdf(&bytes) {
        Ok(ParsedLog {
            table: crate::mdf::read_mdf(bytes, file, databases)?,
            lines: Vec::new(),
        })
    } else if named_like_mdf(file) && !bytes.is_empty() {
        let start = bytes.iter().take(8).map(|&b| char::from(b)).collect();
        Err(LogError::NotMdf {
            file: file.to_string(),
            start,
        })
    } else if let Some(format) = crate::can_trace::is_trace(&bytes) {
        let groups = crate::can_trace::read_groups(&bytes, format, file, databases)?;
        Ok(ParsedLog {
            table: crate::mdf::groups_table(groups, file, databases, Vec::new())?,
            lines: Vec::new(),
        })
    } else {
        let csv = crate::csv_log::read_csv(&bytes, file)?;
        Ok(ParsedLog {
            table: csv.table,
            lines: csv.source_lines,
        })
    }
}

/// A log read through `source`: a plain MDF4 file of `whole_below` bytes or more is read
/// only in the channels `config`'s mapping reads (and the truth columns), the others
/// listed in [`Table::unread`] ([`crate::mdf_select`]); any other file is read whole, as
/// [`parse_log`] reads it, within [`crate::MAX_LOG_BYTES`].
pub fn parse_selected(
    source: &dyn Source,
    file: &str,
    config: &Config,
    databases: &[Database],
    whole_below: u64,
) -> Result<ParsedLog, LogError> {
    let size = source.size();
    if size >= whole_below {
        match Catalogue::open(source, file)? {
            Opened::Selectable(catalogue) => {
                let names = channels_read(&catalogue.stub(), config);
                match catalogue.unreadable(&names) {
                    None => {
                        return Ok(ParsedLog {
                            table: catalogue.read(source, &names)?,
                            lines: Vec::new(),
                        })
                    }
                    Some(why) => whole_or_refused(size, file, why)?,
                }
            }
            Opened::Whole(why) => whole_or_refused(size, file, why)?,
            Opened::Other => {}
        }
    }
    crate::check_size(size, file)?;
    let len = usize::try_from(size).unwrap_or(usize::MAX);
    let bytes = source.read_at(0, len).map_err(|e| LogError::Mdf {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    parse_log(bytes, file, databases)
}

/// A file that cannot be read channel by channel (`why`) is read whole, if it is not too
/// big for that.
fn whole_or_refused(size: u64, file: &str, why: &str) -> Result<(), LogError> {
    if size > crate::MAX_LOG_BYTES {
        return Err(LogError::Mdf {
            file: file.to_string(),
            message: format!(
                "a file over {} MB is read channel by channel, and this one cannot be: {why}",
                crate::MAX_LOG_BYTES >> 20
            ),
        });
    }
    Ok(())
}

/// The names of the channels of `table` (a table of names, [`crate::mdf_select::Catalogue::stub`])
/// that mapping it with `config` reads: each signal's configured or guessed channel, and
/// the truth columns.
pub fn channels_read(table: &Table, config: &Config) -> Vec<String> {
    let m = Mapper {
        table,
        file: "",
        lines: &[],
        config,
    };
    let mut names: Vec<String> = (roadid_core::input::SIGNALS.iter())
        .filter_map(|s| m.channel(s).ok().flatten())
        .map(|(c, _)| c.name.clone())
        .collect();
    let is_truth = |name: &str| {
        TRUTH_COLUMNS.iter().any(|t| {
            name.eq_ignore_ascii_case(t)
                || (Wheel::ALL.iter()).any(|&w| name.eq_ignore_ascii_case(&wheel_column(t, w)))
        })
    };
    names.extend(
        (table.channels.iter())
            .filter(|c| is_truth(&c.name))
            .map(|c| c.name.clone()),
    );
    names
}

/// Reads a log from its bytes all the way to a [`LoadedLog`], with no DBC file (see
/// [`parse_log`] for raw bus frames).
pub fn load_log(bytes: Vec<u8>, file: &str, config: &Config) -> Result<LoadedLog, LogError> {
    let parsed = parse_log(bytes, file, &[])?;
    log_from_table(&parsed.table, &parsed.lines, file, config)
}

/// The summary of a log: duration, sampling, gaps, non-finite samples. `lines` are the
/// rows' lines in a CSV file (may be empty); `channels` the log's channel names.
pub fn summarise(log: &Log, channels: Vec<String>, lines: &[u64]) -> LogSummary {
    let t = &log.time_s;
    let median_dt_s = median_interval(t);
    let irregular_intervals = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|&d| d > 1.5 * median_dt_s || d < 0.5 * median_dt_s)
        .count();
    let non_finite = non_finite_samples(log);
    let first_non_finite_sample = non_finite.first().copied();
    LogSummary {
        samples: log.len(),
        duration_s: t.last().zip(t.first()).map_or(0.0, |(b, a)| b - a),
        median_dt_s,
        irregular_intervals,
        non_finite_samples: non_finite.len(),
        first_non_finite_sample,
        first_non_finite_line: first_non_finite_sample.and_then(|i| lines.get(i).copied()),
        channels,
        unread_channels: 0,
        checks: Vec::new(),
        notes: Vec::new(),
    }
}

/// The median of the intervals between successive times (0 for fewer than two): the
/// sorted intervals' middle one, by selection (O(n)), the same value a sort gives.
fn median_interval(time: &[f64]) -> f64 {
    let mut dts: Vec<f64> = time.windows(2).map(|w| w[1] - w[0]).collect();
    let half = dts.len() / 2;
    if dts.is_empty() {
        0.0
    } else {
        *dts.select_nth_unstable_by(half, f64::total_cmp).1
    }
}

/// The samples (below [`Log::len`]) with a value that is not finite in any of the log's
/// columns: the samples whose [`roadid_core::VehicleSample::is_finite`] is false, found a
/// column at a time.
fn non_finite_samples(log: &Log) -> Vec<usize> {
    let n = log.len();
    let mut finite = vec![true; n];
    let columns = [
        &log.time_s,
        &log.vehicle_speed_m_s,
        &log.longitudinal_accel_m_s2,
    ]
    .into_iter()
    .chain(&log.wheel_speed_rad_s)
    .chain(&log.wheel_torque_nm);
    for column in columns {
        for (f, v) in finite.iter_mut().zip(column) {
            *f &= v.is_finite();
        }
    }
    (0..n).filter(|&i| !finite[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use roadid_core::load::GRAVITY_M_S2;

    /// By hand: intervals 1, 1, 1, 3, 0.25 ms and 1 ms sorted are 0.25, 1, 1, 1, 1, 3: the
    /// middle (index 3) is 1 ms, and 3 and 0.25 ms are irregular. Samples 2 (a NaN speed)
    /// and 4 (an infinite torque) are not finite; nothing past the shortest column counts.
    #[test]
    fn a_summary_counts_irregular_intervals_and_non_finite_samples() {
        let mut log = Log::default();
        for (k, t) in [0.0, 1.0, 2.0, 3.0, 6.0, 6.25, 7.25].iter().enumerate() {
            let mut sample = roadid_core::VehicleSample {
                time_s: t * 1e-3,
                vehicle_speed_m_s: 20.0,
                longitudinal_accel_m_s2: -1.0,
                wheel_speed_rad_s: [60.0; 4],
                wheel_torque_nm: [-100.0; 4],
            };
            if k == 2 {
                sample.vehicle_speed_m_s = f64::NAN;
            }
            if k == 4 {
                sample.wheel_torque_nm[3] = f64::INFINITY;
            }
            log.push(&sample);
        }
        log.wheel_torque_nm[1].pop();
        let summary = summarise(&log, Vec::new(), &[10, 11, 12, 13, 14, 15]);
        assert!(
            (summary.median_dt_s - 1e-3).abs() < 1e-12,
            "{}",
            summary.median_dt_s
        );
        assert_eq!(summary.irregular_intervals, 2);
        assert_eq!(summary.samples, 6);
        assert_eq!(summary.non_finite_samples, 2);
        assert_eq!(summary.first_non_finite_sample, Some(2));
        assert_eq!(summary.first_non_finite_line, Some(12));
        let empty = summarise(&Log::default(), Vec::new(), &[]);
        assert_eq!((empty.median_dt_s, empty.samples), (0.0, 0));
    }

    fn load(text: impl AsRef<str>, file: &str) -> Result<LoadedLog, LogError> {
        load_log(text.as_ref().as_bytes().to_vec(), file, &Config::default())
    }

    #[test]
    fn labels_code_each_distinct_text_once() {
        let texts = ["dry", "dry", "wet", "dry", "snow", "snow", "wet"];
        let column = Labels::from_texts(&texts);
        assert_eq!(column.labels(), ["dry", "wet", "snow"]);
        assert_eq!(column.codes(), [0, 0, 1, 0, 2, 2, 1]);
        let back: Vec<&str> = (0..column.len()).filter_map(|i| column.get(i)).collect();
        assert_eq!(back, texts);
        assert_eq!(column.get(7), None);
        // As a message carries them: codes that index distinct labels, else refused.
        let parts = |labels: &[&str], codes: &[u32]| {
            Labels::from_parts(
                labels.iter().map(|l| l.to_string()).collect(),
                codes.to_vec(),
            )
        };
        assert_eq!(
            parts(&["dry", "wet", "snow"], &[0, 0, 1, 0, 2, 2, 1]),
            Some(column)
        );
        assert_eq!(parts(&["dry"], &[0, 1]), None);
        assert_eq!(parts(&["dry", "dry"], &[0, 1]), None);
    }

    #[test]
    fn truth_is_shared_when_it_fits_and_cut_when_longer() {
        use std::sync::Arc;
        let mut truth = Truth::default();
        truth.mu_max[0] = Some(vec![0.8, 0.8, 0.3]);
        truth.road[2] = Some(Labels::from_texts(&["wet", "wet", "snow"]));
        let truth = Arc::new(truth);
        for n in [3, 5] {
            assert!(
                Arc::ptr_eq(&Truth::share_first(&truth, n), &truth),
                "n = {n}"
            );
        }
        let first = Truth::share_first(&truth, 2);
        assert!(!Arc::ptr_eq(&first, &truth));
        assert_eq!(*first, truth.cut(2));
        let road = first.road[2]
            .as_ref()
            .map(|r| (r.len(), r.get(0), r.get(1), r.get(2)));
        assert_eq!(road, Some((2, Some("wet"), Some("wet"), None)));
        let none = Arc::new(Truth::default());
        assert!(Arc::ptr_eq(&Truth::share_first(&none, 0), &none));
    }

    fn header() -> String {
        "time,vx [km/h],ax [g],omega_fl,omega_fr,omega_rl [rpm],omega_rr,torque_fl,torque_fr,torque_rl,torque_rr,road_true".into()
    }

    #[test]
    fn maps_channels_and_converts_units() {
        let text = format!("{}\n0,36,-0.5,30,30,600,30,-100,-100,-50,-50,dry\n0.001,36,-0.5,30,30,600,30,-100,-100,-50,-50,dry\n0.002,36,-0.5,30,30,600,30,-100,-100,-50,-50,dry\n0.004,36,nan,30,30,600,30,-100,-100,-50,-50,wet\n", header());
        let loaded = load(text, "m.csv").unwrap();
        assert_eq!(loaded.log.vehicle_speed_m_s[0], 10.0);
        assert!((loaded.log.longitudinal_accel_m_s2[0] + 0.5 * GRAVITY_M_S2).abs() < 1e-12);
        assert!(
            (loaded.log.wheel_speed_rad_s[2][0] - 600.0 * std::f64::consts::TAU / 60.0).abs()
                < 1e-12
        );
        assert_eq!(
            loaded.truth.road[3].as_ref().and_then(|r| r.get(3)),
            Some("wet")
        );
        assert_eq!(loaded.summary.samples, 4);
        assert_eq!(loaded.summary.non_finite_samples, 1);
        assert_eq!(
            loaded.summary.irregular_intervals, 1,
            "{:?}",
            loaded.summary
        );
    }

    #[test]
    fn missing_channel_says_which_and_what_there_is() {
        let text = "time,vx,ax\n0,1,2\n";
        match load(text, "x.csv") {
            Err(LogError::MissingChannel {
                channel, available, ..
            }) => {
                assert_eq!(channel, "omega_fl");
                assert_eq!(available, "time, vx, ax");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn time_must_increase() {
        let row = |t: &str| format!("{t},10,0,30,30,30,30,0,0,0,0,a\n");
        let text = format!("{}\n{}{}{}", header(), row("0"), row("0.001"), row("0.001"));
        assert!(matches!(
            load(text, "t.csv"),
            Err(LogError::TimeNotIncreasing {
                line: 4,
                column: 1,
                ..
            })
        ));
    }

    #[test]
    fn unknown_unit_is_named() {
        let text = header().replace("vx [km/h]", "vx [furlong/s]") + "\n0,1,0,1,1,1,1,0,0,0,0,a\n";
        let err = load(text, "u.csv").unwrap_err().to_string();
        assert!(err.contains("\"vx\"") && err.contains("furlong/s"), "{err}");
    }
}
