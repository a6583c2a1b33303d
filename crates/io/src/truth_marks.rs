//! Truth an engineer marks on a log: time ranges known to be a road of the table, or of a
//! known μmax, kept in a small JSON sidecar (`log.truth.json`) that `--truth FILE` reads
//! and the workbench opens, marks and saves.
//!
//! Contract:
//! - The file: `{"roadid_truth": 1, "marks": [{"from_s": 12, "to_s": 40, "road": "wet
//!   asphalt"}, {"from_s": 55, "to_s": 70, "mu_max": 0.35, "wheels": ["fl", "fr"]}]}`.
//! - A mark covers the samples with `from_s ≤ t < to_s` on its wheels (all four when
//!   `wheels` is absent). Its `road` is their true road; its `mu_max` their true μmax, or,
//!   where it gives none, its road's μmax in the road table the marks are read with.
//! - A sample that no mark covers has no truth: an empty road label and a NaN μmax, which
//!   the metrics leave out ([`crate::Truth`]).
//! - [`read_truth_marks`] refuses, naming the mark: a file that is not such JSON; a mark
//!   with `to_s` not after `from_s` or a time that is not finite; neither a road nor a μmax;
//!   a road the table does not have; a μmax outside (0, 2]; an unknown wheel; two marks
//!   that overlap on one wheel.
//! - [`sidecar_path`] names a log's sidecar: `drive.truth.json` beside `drive.mf4`.

use std::fmt;
use std::path::{Path, PathBuf};

use roadid_core::{Road, Wheel};
use serde::{Deserialize, Serialize};

use crate::log::{Labels, Truth};

/// The sidecar's format version.
pub const TRUTH_VERSION: u32 = 1;

/// A log's marks, as the sidecar holds them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthMarks {
    pub roadid_truth: u32,
    pub marks: Vec<Mark>,
}

/// One time range of known truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mark {
    pub from_s: f64,
    pub to_s: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub road: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_max: Option<f64>,
    /// `fl fr rl rr`; absent: all four.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheels: Option<Vec<String>>,
}

/// Why a truth file was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TruthFileError {
    #[error("{file}: not a roadid truth file ({message})")]
    Format { file: String, message: String },
    #[error("{file}: truth file version {found}; this roadid reads version {TRUTH_VERSION}")]
    Version { file: String, found: u32 },
    #[error("{file}: mark {mark}: {why}")]
    Mark {
        file: String,
        /// 1-based, in the file's order.
        mark: usize,
        why: MarkProblem,
    },
    #[error("{file}: marks {first} and {second} overlap on wheel {wheel} ({from_s} to {to_s} s)")]
    Overlap {
        file: String,
        first: usize,
        second: usize,
        wheel: &'static str,
        from_s: f64,
        to_s: f64,
    },
}

/// What is wrong with one mark.
#[derive(Debug, Clone, PartialEq)]
pub enum MarkProblem {
    Times { from_s: f64, to_s: f64 },
    Empty,
    UnknownRoad { road: String, table: String },
    MuMax(f64),
    UnknownWheel(String),
}

impl fmt::Display for MarkProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MarkProblem::Times { from_s, to_s } => write!(
                f,
                "from {from_s} s to {to_s} s: the end must be a time after the start"
            ),
            MarkProblem::Empty => write!(f, "give a road or a μmax"),
            MarkProblem::UnknownRoad { road, table } => {
                write!(f, "road {road:?} is not in the road table ({table})")
            }
            MarkProblem::MuMax(v) => write!(f, "μmax {v} is outside (0, 2]"),
            MarkProblem::UnknownWheel(w) => write!(f, "wheel {w:?} is not one of fl fr rl rr"),
        }
    }
}

impl Mark {
    /// The wheels it covers.
    fn covers(&self) -> Vec<Wheel> {
        match &self.wheels {
            None => Wheel::ALL.to_vec(),
            Some(codes) => Wheel::ALL
                .into_iter()
                .filter(|w| codes.iter().any(|c| c == w.code()))
                .collect(),
        }
    }

    fn problem(&self, roads: &[Road]) -> Option<MarkProblem> {
        let times_ok = self.from_s.is_finite() && self.to_s.is_finite() && self.to_s > self.from_s;
        if !times_ok {
            return Some(MarkProblem::Times {
                from_s: self.from_s,
                to_s: self.to_s,
            });
        }
        if self.road.is_none() && self.mu_max.is_none() {
            return Some(MarkProblem::Empty);
        }
        if let Some(road) = self
            .road
            .as_ref()
            .filter(|r| !roads.iter().any(|t| &t.name == *r))
        {
            let table = roads.iter().map(|r| r.name.as_str()).collect::<Vec<_>>();
            return Some(MarkProblem::UnknownRoad {
                road: road.clone(),
                table: table.join(", "),
            });
        }
        if let Some(mu) = self.mu_max.filter(|&m| !(m > 0.0 && m <= 2.0)) {
            return Some(MarkProblem::MuMax(mu));
        }
        let unknown = (self.wheels.iter().flatten()).find(|c| Wheel::from_code(c).is_none());
        unknown.map(|w| MarkProblem::UnknownWheel(w.clone()))
    }
}

/// A truth file's marks, checked against the road table `roads`; `file` names it in errors.
pub fn read_truth_marks(
    text: &str,
    file: &str,
    roads: &[Road],
) -> Result<TruthMarks, TruthFileError> {
    let marks: TruthMarks = serde_json::from_str(text).map_err(|e| TruthFileError::Format {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    if marks.roadid_truth != TRUTH_VERSION {
        return Err(TruthFileError::Version {
            file: file.to_string(),
            found: marks.roadid_truth,
        });
    }
    marks.check(file, roads)?;
    Ok(marks)
}

/// A log's truth sidecar: `drive.truth.json` beside `drive.mf4` (the CLI's and the
/// Python package's default truth for a log).
pub fn sidecar_path(log: &Path) -> PathBuf {
    let stem = log
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    log.with_file_name(format!("{stem}.truth.json"))
}

/// The sidecar's text.
pub fn write_truth_marks(marks: &TruthMarks) -> String {
    serde_json::to_string_pretty(marks).unwrap_or_default()
}

impl Default for TruthMarks {
    fn default() -> TruthMarks {
        TruthMarks::new()
    }
}

impl TruthMarks {
    /// No marks, of this version.
    pub fn new() -> TruthMarks {
        TruthMarks {
            roadid_truth: TRUTH_VERSION,
            marks: Vec::new(),
        }
    }

    /// Every mark valid against `roads`, and no two overlapping on a wheel.
    pub fn check(&self, file: &str, roads: &[Road]) -> Result<(), TruthFileError> {
        for (i, m) in self.marks.iter().enumerate() {
            if let Some(why) = m.problem(roads) {
                return Err(TruthFileError::Mark {
                    file: file.to_string(),
                    mark: i + 1,
                    why,
                });
            }
        }
        for (i, a) in self.marks.iter().enumerate() {
            for (j, b) in self.marks.iter().enumerate().skip(i + 1) {
                let (from_s, to_s) = (a.from_s.max(b.from_s), a.to_s.min(b.to_s));
                let shared = a.covers().into_iter().find(|w| b.covers().contains(w));
                if let Some(wheel) = shared.filter(|_| from_s < to_s) {
                    return Err(TruthFileError::Overlap {
                        file: file.to_string(),
                        first: i + 1,
                        second: j + 1,
                        wheel: wheel.code(),
                        from_s,
                        to_s,
                    });
                }
            }
        }
        Ok(())
    }

    /// The truth the marks give a log sampled at `time_s`, μmax of a road from `roads`.
    /// A wheel no mark gives a road has no road truth; none gives a μmax, no μmax truth.
    pub fn truth(&self, time_s: &[f64], roads: &[Road]) -> Truth {
        let mut truth = Truth::default();
        for wheel in Wheel::ALL {
            let mine: Vec<&Mark> = (self.marks.iter())
                .filter(|m| m.covers().contains(&wheel))
                .collect();
            let at = |t: f64| mine.iter().find(|m| m.from_s <= t && t < m.to_s);
            if mine.iter().any(|m| m.road.is_some()) {
                let texts: Vec<&str> = (time_s.iter())
                    .map(|&t| at(t).and_then(|m| m.road.as_deref()).unwrap_or(""))
                    .collect();
                truth.road[wheel.index()] = Some(Labels::from_texts(&texts));
            }
            let mu = |m: &Mark| {
                m.mu_max.or_else(|| {
                    let road = roads.iter().find(|r| Some(&r.name) == m.road.as_ref())?;
                    Some(road.peak().mu_max)
                })
            };
            if !mine.is_empty() {
                let values = (time_s.iter())
                    .map(|&t| at(t).and_then(|m| mu(m)).unwrap_or(f64::NAN))
                    .collect();
                truth.mu_max[wheel.index()] = Some(values);
            }
        }
        truth
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use roadid_core::paper_road_table;

    fn mark(from_s: f64, to_s: f64, road: Option<&str>, mu_max: Option<f64>) -> Mark {
        Mark {
            from_s,
            to_s,
            road: road.map(String::from),
            mu_max,
            wheels: None,
        }
    }

    #[test]
    fn marks_give_each_covered_sample_its_truth_and_the_rest_none() {
        let roads = paper_road_table();
        let wet = roads.iter().find(|r| r.name == "wet asphalt").unwrap();
        let mut front = mark(0.3, 0.5, None, Some(0.35));
        front.wheels = Some(vec!["fl".into(), "fr".into()]);
        let marks = TruthMarks {
            roadid_truth: 1,
            marks: vec![mark(0.1, 0.3, Some("wet asphalt"), None), front],
        };
        let time: Vec<f64> = (0..6).map(|i| f64::from(i) / 10.0).collect();
        let truth = marks.truth(&time, &roads);
        let fl = truth.road[0].as_ref().unwrap();
        let texts: Vec<&str> = (0..6).map(|i| fl.get(i).unwrap()).collect();
        assert_eq!(texts, ["", "wet asphalt", "wet asphalt", "", "", ""]);
        let mu = truth.mu_max[0].as_ref().unwrap();
        // 0.1 ≤ t < 0.3: wet asphalt's μmax from the table; 0.3 ≤ t < 0.5: 0.35.
        assert!(mu[0].is_nan() && mu[5].is_nan());
        assert_eq!(
            &mu[1..5],
            &[wet.peak().mu_max, wet.peak().mu_max, 0.35, 0.35]
        );
        // The rear wheels: only the first mark.
        let rr = truth.mu_max[3].as_ref().unwrap();
        assert!(rr[3].is_nan() && rr[1] == wet.peak().mu_max);
    }

    #[test]
    fn a_bad_truth_file_is_refused_naming_the_mark() {
        let roads = paper_road_table();
        let read = |text: &str| read_truth_marks(text, "log.truth.json", &roads).unwrap_err();
        let text = |m: &str| format!("{{\"roadid_truth\":1,\"marks\":[{m}]}}");
        let cases = [
            (
                text(r#"{"from_s":5,"to_s":2,"road":"snow"}"#),
                "mark 1: from 5 s to 2 s",
            ),
            (
                text(r#"{"from_s":0,"to_s":2}"#),
                "mark 1: give a road or a μmax",
            ),
            (
                text(r#"{"from_s":0,"to_s":2,"road":"mud"}"#),
                "road \"mud\" is not in the road table (ice, snow",
            ),
            (
                text(r#"{"from_s":0,"to_s":2,"mu_max":3}"#),
                "μmax 3 is outside (0, 2]",
            ),
            (
                text(r#"{"from_s":0,"to_s":2,"mu_max":0.5,"wheels":["vl"]}"#),
                "wheel \"vl\" is not one of",
            ),
            (
                text(
                    r#"{"from_s":0,"to_s":2,"road":"snow"},{"from_s":1,"to_s":3,"mu_max":0.2,"wheels":["rr"]}"#,
                ),
                "marks 1 and 2 overlap on wheel rr (1 to 2 s)",
            ),
            (
                text(r#"{"from_s":0,"to_s":2,"road":"snow","colour":"red"}"#),
                "not a roadid truth file",
            ),
            ("{\"roadid_truth\":2,\"marks\":[]}".to_string(), "version 2"),
        ];
        for (file, want) in cases {
            let e = read(&file).to_string();
            assert!(e.starts_with("log.truth.json: ") && e.contains(want), "{e}");
        }
        // Marks side by side on one wheel, or overlapping on different wheels, are fine.
        let fine = text(
            r#"{"from_s":0,"to_s":2,"road":"snow","wheels":["fl"]},{"from_s":1,"to_s":3,"road":"ice","wheels":["fr"]},{"from_s":2,"to_s":4,"road":"ice","wheels":["fl"]}"#,
        );
        let marks = read_truth_marks(&fine, "ok.json", &roads).unwrap();
        assert_eq!(
            read_truth_marks(&write_truth_marks(&marks), "again.json", &roads),
            Ok(marks)
        );
    }
}
