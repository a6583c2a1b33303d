//! A log's identification summed up per wheel: one row of `roadid batch`'s
//! `summary.csv`.
//!
//! Contract:
//! - [`WheelTally::add`] takes a wheel's estimates in time order; [`WheelTally::summary`]
//!   gives its [`WheelSummary`].
//! - `duration_s` is the last sample's time less the first's. Each sample after the first
//!   stands for the interval since the one before: `time_on_road_s[r]` sums the
//!   intervals whose sample carries road `r`'s identification (fresh or held).
//! - `identified_share` is the share of samples that carry an identification (fresh or
//!   held); `updated_share` the share where it was computed at that sample.
//! - The μmax quantiles are over the samples that carry an identification, linearly
//!   interpolated between order statistics (numpy's default, "linear"); `None` without
//!   any.
//! - `mu_sliding_median` is the median of `mu_sliding` over the samples that carry it
//!   (a locked wheel's sliding friction); `None` where the wheel never locked.
//! - `torque_timing` is the run's own (`roadid_core::WheelEstimator::torque_timing`),
//!   not a sum over the estimates: [`WheelTally::summary`] is given it.
//! - `flags` counts the samples that carry each flag.
//! - [`summary_header`] and [`push_summary_rows`] write it as CSV, with a log's name, its
//!   result file and, for a log that could not be identified, its error instead
//!   ([`Outcome`]); `crate::parquet::write_summary` writes the same rows as Parquet.

use roadid_core::{FlagCounts, Wheel, WheelEstimate};
use roadid_io::csv_field;

use crate::number::{push_number, Precision};

/// A wheel's identification, summed up.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSummary {
    pub samples: u64,
    pub duration_s: f64,
    pub identified_share: f64,
    pub updated_share: f64,
    /// Seconds spent on each road of the table, in table order.
    pub time_on_road_s: Vec<f64>,
    pub mu_max_p5: Option<f64>,
    pub mu_max_median: Option<f64>,
    pub mu_max_p95: Option<f64>,
    pub mu_sliding_median: Option<f64>,
    /// Where within each interval the logged torque acts, as the log decided it
    /// (`roadid_core::WheelEstimator::torque_timing`).
    pub torque_timing: Option<f64>,
    pub flags: FlagCounts,
}

impl WheelSummary {
    /// The summary of no samples, against `roads` roads.
    pub fn empty(roads: usize) -> WheelSummary {
        WheelTally::new(roads).summary(None)
    }
}

/// A wheel's estimates as they arrive, summed up.
#[derive(Debug, Clone, Default)]
pub struct WheelTally {
    first_s: Option<f64>,
    last_s: f64,
    samples: u64,
    identified: u64,
    updated: u64,
    time_on_road_s: Vec<f64>,
    mu_max: Vec<f64>,
    mu_sliding: Vec<f64>,
    flags: FlagCounts,
}

impl WheelTally {
    /// A tally against a table of `roads` roads.
    pub fn new(roads: usize) -> WheelTally {
        WheelTally {
            time_on_road_s: vec![0.0; roads],
            ..WheelTally::default()
        }
    }

    /// The estimate at `time_s`.
    pub fn add(&mut self, time_s: f64, e: &WheelEstimate) {
        let interval = match self.first_s {
            None => {
                self.first_s = Some(time_s);
                0.0
            }
            Some(_) => time_s - self.last_s,
        };
        self.last_s = time_s;
        self.samples += 1;
        self.updated += u64::from(e.updated);
        self.flags.add(e.flags);
        self.mu_sliding.extend(e.mu_sliding);
        if let Some(id) = e.identification {
            self.identified += 1;
            self.mu_max.push(id.mu_max);
            if let Some(t) = self.time_on_road_s.get_mut(id.road) {
                *t += interval;
            }
        }
    }

    /// The summary of what was added, with the run's torque timing.
    pub fn summary(mut self, torque_timing: Option<f64>) -> WheelSummary {
        let share = |n: u64| n as f64 / self.samples.max(1) as f64;
        self.mu_max.sort_by(f64::total_cmp);
        self.mu_sliding.sort_by(f64::total_cmp);
        WheelSummary {
            samples: self.samples,
            duration_s: self.first_s.map_or(0.0, |t0| self.last_s - t0),
            identified_share: share(self.identified),
            updated_share: share(self.updated),
            mu_max_p5: quantile(&self.mu_max, 0.05),
            mu_max_median: quantile(&self.mu_max, 0.5),
            mu_max_p95: quantile(&self.mu_max, 0.95),
            mu_sliding_median: quantile(&self.mu_sliding, 0.5),
            torque_timing,
            time_on_road_s: self.time_on_road_s,
            flags: self.flags,
        }
    }
}

/// The `q` quantile of `sorted` values, linear between order statistics.
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    let last = sorted.len().checked_sub(1)?;
    let at = q.clamp(0.0, 1.0) * last as f64;
    let (below, w) = (at.floor() as usize, at.fract());
    let above = (below + 1).min(last);
    Some(sorted[below] + w * (sorted[above] - sorted[below]))
}

/// The summary's header: `log,wheel,status,result`, then [`summary_fields`]' names
/// (`samples` to `torque_timing`, `time_on:ROAD` for each road, `flags:NAME` for each
/// flag), and `error`.
pub fn summary_header(roads: &[String]) -> String {
    let mut names: Vec<String> = ["log", "wheel", "status", "result"]
        .map(String::from)
        .to_vec();
    names.extend(
        summary_fields(&WheelSummary::empty(roads.len()), roads)
            .into_iter()
            .map(|(name, _)| csv_field(&name).into_owned()),
    );
    names.push("error".into());
    names.join(",") + "\n"
}

/// One figure of a wheel's summary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Figure {
    Count(u64),
    /// `None` where the figure has no value (no μmax without an identification).
    Value(Option<f64>),
}

/// A wheel's summary as its named figures, from `samples` to the flag counts, in
/// [`summary_header`]'s order.
pub fn summary_fields(s: &WheelSummary, roads: &[String]) -> Vec<(String, Figure)> {
    let value = |v: f64| Figure::Value(Some(v));
    let mut fields: Vec<(String, Figure)> = vec![
        ("samples".into(), Figure::Count(s.samples)),
        ("duration_s".into(), value(s.duration_s)),
        ("identified_share".into(), value(s.identified_share)),
        ("updated_share".into(), value(s.updated_share)),
        ("mu_max_p5".into(), Figure::Value(s.mu_max_p5)),
        ("mu_max_median".into(), Figure::Value(s.mu_max_median)),
        ("mu_max_p95".into(), Figure::Value(s.mu_max_p95)),
        (
            "mu_sliding_median".into(),
            Figure::Value(s.mu_sliding_median),
        ),
        ("torque_timing".into(), Figure::Value(s.torque_timing)),
    ];
    for (road, t) in roads.iter().zip(&s.time_on_road_s) {
        fields.push((format!("time_on:{road}"), value(*t)));
    }
    for (name, n) in s.flags.named() {
        fields.push((format!("flags:{name}"), Figure::Count(n)));
    }
    fields
}

/// What became of one log.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Identified: the result file written, and each wheel's summary.
    Identified {
        result: String,
        wheels: Box<[WheelSummary; 4]>,
    },
    /// Not identified, and why.
    Failed { error: String },
    /// Not started: the batch was interrupted first.
    Interrupted,
}

impl Outcome {
    /// The summary's `status`.
    pub fn status(&self) -> &'static str {
        match self {
            Outcome::Identified { .. } => "ok",
            Outcome::Failed { .. } => "failed",
            Outcome::Interrupted => "interrupted",
        }
    }

    /// The summary's `error`: why a log has no result.
    pub fn error(&self) -> Option<String> {
        match self {
            Outcome::Identified { .. } => None,
            Outcome::Failed { error } => Some(error.replace(['\n', '\r'], " ")),
            Outcome::Interrupted => Some("not identified: the batch was interrupted".into()),
        }
    }
}

/// The summary's rows for one log: a row per wheel, or one row with its error.
pub fn push_summary_rows(out: &mut Vec<u8>, log: &str, roads: &[String], outcome: &Outcome) {
    let text = |out: &mut Vec<u8>, s: &str| {
        out.extend_from_slice(csv_field(s).as_bytes());
        out.push(b',');
    };
    let p = Precision::DEFAULT;
    match outcome {
        Outcome::Failed { .. } | Outcome::Interrupted => {
            text(out, log);
            out.push(b',');
            text(out, outcome.status());
            out.push(b',');
            // Empty figures: as many as an identified log's row has.
            let empty = summary_fields(&WheelSummary::empty(roads.len()), roads).len();
            out.extend(std::iter::repeat_n(b',', empty));
            out.extend_from_slice(csv_field(&outcome.error().unwrap_or_default()).as_bytes());
            out.push(b'\n');
        }
        Outcome::Identified { result, wheels } => {
            for (wheel, s) in Wheel::ALL.iter().zip(wheels.iter()) {
                text(out, log);
                text(out, wheel.code());
                text(out, "ok");
                text(out, result);
                for (_, figure) in summary_fields(s, roads) {
                    match figure {
                        Figure::Count(n) => out.extend_from_slice(n.to_string().as_bytes()),
                        Figure::Value(Some(v)) => push_number(out, v, p),
                        Figure::Value(None) => {}
                    }
                    out.push(b',');
                }
                out.push(b'\n');
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// numpy.quantile([1, 2, 3, 4, 10], [0.05, 0.5, 0.95]) = [1.2, 3.0, 8.8].
    #[test]
    fn quantiles_as_numpy_computes_them() {
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        let got = [0.05, 0.5, 0.95].map(|q| quantile(&v, q).unwrap());
        for (g, want) in got.iter().zip([1.2, 3.0, 8.8]) {
            assert!((g - want).abs() < 1e-12, "{g} for {want}");
        }
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[7.0], 0.95), Some(7.0));
    }

    /// Every row has the header's fields: an identified log's four, a failed one's and an
    /// interrupted one's, the error in the last column.
    #[test]
    fn every_row_has_the_headers_fields() {
        let roads = ["dry".to_string(), "wet".to_string()];
        let header = summary_header(&roads);
        let fields = header.trim_end().split(',').count();
        let mut out = Vec::new();
        let wheels = Box::new(std::array::from_fn(|_| WheelSummary::empty(roads.len())));
        let outcomes = [
            Outcome::Identified {
                result: "a.csv".into(),
                wheels,
            },
            Outcome::Failed {
                error: "no data rows".into(),
            },
            Outcome::Interrupted,
        ];
        for outcome in &outcomes {
            push_summary_rows(&mut out, "log", &roads, outcome);
        }
        let text = String::from_utf8(out).unwrap();
        let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), 4 + 1 + 1);
        assert!(rows.iter().all(|r| r.len() == fields), "{text}");
        assert_eq!(rows[4].last(), Some(&"no data rows"));
        assert_eq!(rows[4][2], "failed");
    }
}
