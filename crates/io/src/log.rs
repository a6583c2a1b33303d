//! From a [`Table`] to the estimator's [`Log`]: channel names, units and checks.
//!
//! Contract:
//! - Required channels (roadid's default names, case-insensitive): `time` [s],
//!   `vx` [m/s], `ax` [m/s²], `omega_fl omega_fr omega_rl omega_rr` [rad/s],
//!   `torque_fl torque_fr torque_rl torque_rr` [N·m, traction positive].
//! - Units written in the header are converted to SI: time `s`/`ms`; speed `m/s`/`km/h`;
//!   acceleration `m/s^2`/`m/s²`/`g`; wheel speed `rad/s`/`rpm`; torque `Nm`/`N·m`/`N.m`.
//!   An unknown unit on a required channel is an error naming the channel.
//! - Time must strictly increase (an error names the line); irregular sampling is
//!   accepted and reported in [`LogSummary`].
//! - Optional truth: `mu_max_true`, `road_true`, or per wheel `mu_max_true_fl` …
//!   (a per-wheel column wins over the shared one).

use roadid_core::load::GRAVITY_M_S2;
use roadid_core::{Log, Wheel};

use crate::csv_log::CsvTable;
use crate::error::LogError;
use crate::table::{Channel, Table, Values};

/// Per-wheel ground truth, where the log has it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Truth {
    pub mu_max: [Option<Vec<f64>>; 4],
    pub road: [Option<Vec<String>>; 4],
}

impl Truth {
    pub fn is_empty(&self) -> bool {
        self.mu_max.iter().all(Option::is_none) && self.road.iter().all(Option::is_none)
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
    /// Samples with a NaN or infinite value in a required channel.
    pub non_finite_samples: usize,
    pub channels: Vec<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct LoadedLog {
    pub log: Log,
    pub truth: Truth,
    pub summary: LogSummary,
}

fn scale_for(quantity: &str, unit: &str) -> Option<f64> {
    let u = unit.trim().to_ascii_lowercase().replace(' ', "");
    let s = match (quantity, u.as_str()) {
        (_, "") => 1.0,
        ("time", "s") => 1.0,
        ("time", "ms") => 1e-3,
        ("speed", "m/s") => 1.0,
        ("speed", "km/h" | "kph") => 1.0 / 3.6,
        ("accel", "m/s^2" | "m/s²" | "m/s2") => 1.0,
        ("accel", "g") => GRAVITY_M_S2,
        ("wheel_speed", "rad/s") => 1.0,
        ("wheel_speed", "rpm" | "1/min") => std::f64::consts::TAU / 60.0,
        ("torque", "nm" | "n·m" | "n.m" | "n*m") => 1.0,
        _ => return None,
    };
    Some(s)
}

struct Mapper<'a> {
    table: &'a Table,
    file: &'a str,
    lines: &'a [u64],
}

impl Mapper<'_> {
    fn required(&self, name: &str, quantity: &str, hint: &str) -> Result<Vec<f64>, LogError> {
        let channel = self
            .table
            .channel(name)
            .ok_or_else(|| LogError::MissingChannel {
                file: self.file.to_string(),
                channel: name.to_string(),
                hint: hint.to_string(),
                available: self.table.names().join(", "),
            })?;
        let values = self.numeric(channel)?;
        let scale = scale_for(quantity, &channel.unit).ok_or_else(|| LogError::Malformed {
            file: self.file.to_string(),
            line: 1,
            message: format!(
                "channel {name:?} has unit [{}], which is not a known {quantity} unit",
                channel.unit
            ),
        })?;
        Ok(values.iter().map(|v| v * scale).collect())
    }

    fn numeric<'c>(&self, channel: &'c Channel) -> Result<&'c [f64], LogError> {
        match &channel.values {
            Values::Number(v) => Ok(v),
            Values::Text(v) => Err(LogError::NotANumber {
                file: self.file.to_string(),
                line: self.lines.first().copied().unwrap_or(0),
                column: self
                    .table
                    .channels
                    .iter()
                    .position(|c| c.name == channel.name)
                    .map_or(0, |i| i + 1),
                channel: channel.name.clone(),
                text: v.first().cloned().unwrap_or_default(),
            }),
        }
    }

    fn check_time(&self, time: &[f64]) -> Result<(), LogError> {
        let column = self
            .table
            .channels
            .iter()
            .position(|c| c.name.eq_ignore_ascii_case("time"))
            .map_or(0, |i| i + 1);
        for (i, pair) in time.windows(2).enumerate() {
            // Written so that a NaN time fails too.
            if pair[1].partial_cmp(&pair[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(LogError::TimeNotIncreasing {
                    file: self.file.to_string(),
                    line: self.lines.get(i + 1).copied().unwrap_or(0),
                    column,
                    previous: pair[0],
                    value: pair[1],
                });
            }
        }
        Ok(())
    }

    fn truth(&self) -> Truth {
        let numbers = |name: &str| {
            self.table
                .channel(name)
                .and_then(Channel::numbers)
                .map(<[f64]>::to_vec)
        };
        let texts = |name: &str| match self.table.channel(name).map(|c| &c.values) {
            Some(Values::Text(v)) => Some(v.clone()),
            Some(Values::Number(v)) => Some(v.iter().map(|x| format!("{x}")).collect()),
            None => None,
        };
        Truth {
            mu_max: Wheel::ALL.map(|w| {
                numbers(&format!("mu_max_true_{}", w.code())).or_else(|| numbers("mu_max_true"))
            }),
            road: Wheel::ALL
                .map(|w| texts(&format!("road_true_{}", w.code())).or_else(|| texts("road_true"))),
        }
    }
}

/// Maps a parsed CSV to the estimator's log, its truth and its summary.
pub fn log_from_csv(csv: &CsvTable, file: &str) -> Result<LoadedLog, LogError> {
    let m = Mapper {
        table: &csv.table,
        file,
        lines: &csv.source_lines,
    };
    let wheels = |prefix: &str, quantity: &str, hint: &str| -> Result<[Vec<f64>; 4], LogError> {
        let [a, b, c, d] =
            Wheel::ALL.map(|w| m.required(&format!("{prefix}_{}", w.code()), quantity, hint));
        Ok([a?, b?, c?, d?])
    };
    let time_s = m.required("time", "time", "time in s")?;
    m.check_time(&time_s)?;
    let log = Log {
        vehicle_speed_m_s: m.required("vx", "speed", "vehicle speed in m/s or km/h")?,
        longitudinal_accel_m_s2: m.required(
            "ax",
            "accel",
            "longitudinal acceleration in m/s² or g",
        )?,
        wheel_speed_rad_s: wheels("omega", "wheel_speed", "wheel speed in rad/s or rpm")?,
        wheel_torque_nm: wheels("torque", "torque", "wheel torque in N·m, traction positive")?,
        time_s,
    };
    let summary = summarise(&log, &csv.table);
    Ok(LoadedLog {
        truth: m.truth(),
        log,
        summary,
    })
}

/// Parses CSV bytes all the way to a [`LoadedLog`].
pub fn load_csv(bytes: &[u8], file: &str) -> Result<LoadedLog, LogError> {
    log_from_csv(&crate::csv_log::read_csv(bytes, file)?, file)
}

fn summarise(log: &Log, table: &Table) -> LogSummary {
    let t = &log.time_s;
    let mut dts: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    dts.sort_by(f64::total_cmp);
    let median_dt_s = dts.get(dts.len() / 2).copied().unwrap_or(0.0);
    let irregular_intervals = dts
        .iter()
        .filter(|&&d| d > 1.5 * median_dt_s || d < 0.5 * median_dt_s)
        .count();
    let non_finite_samples = (0..log.len())
        .filter_map(|i| log.sample(i))
        .filter(|s| !s.is_finite())
        .count();
    LogSummary {
        samples: log.len(),
        duration_s: t.last().zip(t.first()).map_or(0.0, |(b, a)| b - a),
        median_dt_s,
        irregular_intervals,
        non_finite_samples,
        channels: table.names().iter().map(|s| s.to_string()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> String {
        "time,vx [km/h],ax [g],omega_fl,omega_fr,omega_rl [rpm],omega_rr,torque_fl,torque_fr,torque_rl,torque_rr,road_true".into()
    }

    #[test]
    fn maps_channels_and_converts_units() {
        let text = format!("{}\n0,36,-0.5,30,30,600,30,-100,-100,-50,-50,dry\n0.001,36,-0.5,30,30,600,30,-100,-100,-50,-50,dry\n0.002,36,-0.5,30,30,600,30,-100,-100,-50,-50,dry\n0.004,36,nan,30,30,600,30,-100,-100,-50,-50,wet\n", header());
        let loaded = load_csv(text.as_bytes(), "m.csv").unwrap();
        assert_eq!(loaded.log.vehicle_speed_m_s[0], 10.0);
        assert!((loaded.log.longitudinal_accel_m_s2[0] + 0.5 * GRAVITY_M_S2).abs() < 1e-12);
        assert!(
            (loaded.log.wheel_speed_rad_s[2][0] - 600.0 * std::f64::consts::TAU / 60.0).abs()
                < 1e-12
        );
        assert_eq!(loaded.truth.road[3].as_deref().unwrap()[3], "wet");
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
        match load_csv(text.as_bytes(), "x.csv") {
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
            load_csv(text.as_bytes(), "t.csv"),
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
        let err = load_csv(text.as_bytes(), "u.csv").unwrap_err().to_string();
        assert!(err.contains("\"vx\"") && err.contains("furlong/s"), "{err}");
    }
}
