//! Truth the engineer marks on the open log: time ranges of a known road, scored against
//! as a log's truth columns are ([`roadid_io::truth_marks`]).
//!
//! Contract:
//! - [`marked`] gives the log with the marks as its truth; with no marks, its own truth
//!   (its columns', or the simulator's) again.
//! - [`view_mark`] is the mark of the plot's view (the whole log when it is not zoomed) as
//!   what is [`Known`] of it: a road of the table, or only its μmax; [`with_mark`] adds it,
//!   the newest mark winning where marks overlap; [`with_times`] moves one mark's ends.
//! - A parameter set keeps the marks it was saved with, for the file they were marked on
//!   ([`SetMarks`]): loading the set on that file restores them.
//! - A file's marks are kept in `localStorage` under [`storage_key`] of its SHA-256, so
//!   that opening the same file again restores them; a scenario's are not kept.

use std::sync::Arc;

use roadid_core::Road;
use roadid_io::{Mark, TruthMarks};

use crate::domain::log::LoadedLog;

/// `log` with `marks` as its truth (its own truth where there are none), μmax of a marked
/// road from `roads`. The log is moved, not copied.
pub fn marked(log: LoadedLog, marks: &TruthMarks, roads: &[Road]) -> LoadedLog {
    let truth = if marks.marks.is_empty() {
        log.own_truth.clone()
    } else {
        Arc::new(marks.truth(&log.log.time_s, roads))
    };
    LoadedLog { truth, ..log }
}

/// What the engineer knows of a stretch of road.
#[derive(Debug, Clone, PartialEq)]
pub enum Known {
    /// A road of the table (its μmax the table's).
    Road(String),
    /// Only its μmax: a surface the table does not hold, measured by other means.
    MuMax(f64),
}

impl Known {
    /// The choice's value in the page's select: `road:NAME`, or `mu` for a μmax.
    pub fn choice(road: Option<&str>) -> String {
        road.map_or_else(|| "mu".into(), |r| format!("road:{r}"))
    }

    /// What a choice and the μmax typed beside it say; `None` if the μmax is no number.
    pub fn of_choice(choice: &str, mu_max_text: &str) -> Option<Known> {
        match choice.strip_prefix("road:") {
            Some(road) => Some(Known::Road(road.to_string())),
            None => mu_max_text.trim().parse().ok().map(Known::MuMax),
        }
    }
}

/// The mark of what is `known` over the plot's `view` \[s\], or over the whole log
/// (`span`) when the plot is not zoomed. Its end is just past the view's, so that the
/// last sample shown is covered.
pub fn view_mark(view: Option<(f64, f64)>, span: (f64, f64), known: &Known) -> Mark {
    let (from_s, to_s) = view.unwrap_or(span);
    let (road, mu_max) = match known {
        Known::Road(road) => (Some(road.clone()), None),
        Known::MuMax(mu) => (None, Some(*mu)),
    };
    Mark {
        from_s,
        to_s: to_s + 1e-9 * to_s.abs().max(1.0),
        road,
        mu_max,
        wheels: None,
    }
}

/// `marks` with mark `index` from `from_s` to `to_s`, sorted by time again; the times are
/// checked where all marks are ([`TruthMarks::check`]). Unchanged if there is no such mark.
pub fn with_times(marks: &TruthMarks, index: usize, from_s: f64, to_s: f64) -> TruthMarks {
    let mut out = marks.clone();
    if let Some(m) = out.marks.get_mut(index) {
        m.from_s = from_s;
        m.to_s = to_s;
    }
    out.marks.sort_by(|a, b| a.from_s.total_cmp(&b.from_s));
    out
}

/// The marks a parameter set was saved with, and the file (its SHA-256) they are of.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SetMarks {
    pub log_sha256: String,
    pub marks: TruthMarks,
}

impl SetMarks {
    /// Where the set `name`'s marks are stored, beside its configuration.
    pub fn storage_key(name: &str) -> String {
        format!("roadid.set-marks.v1.{}", name.trim())
    }

    /// The marks to restore on the log of `sha256`, if they are of it.
    pub fn for_log(self, sha256: Option<&str>) -> Option<TruthMarks> {
        (sha256 == Some(self.log_sha256.as_str())).then_some(self.marks)
    }
}

/// `marks` with `mark` added, sorted by time: the new mark wins where it overlaps others,
/// which keep their parts outside it.
pub fn with_mark(marks: &TruthMarks, mark: Mark) -> TruthMarks {
    let mut out = TruthMarks::new();
    for m in &marks.marks {
        let before = Mark {
            to_s: m.to_s.min(mark.from_s),
            ..m.clone()
        };
        let after = Mark {
            from_s: m.from_s.max(mark.to_s),
            ..m.clone()
        };
        out.marks
            .extend([before, after].into_iter().filter(|p| p.to_s > p.from_s));
    }
    out.marks.push(mark);
    out.marks.sort_by(|a, b| a.from_s.total_cmp(&b.from_s));
    out
}

/// Where a file's marks are stored: by its SHA-256.
pub fn storage_key(sha256: &str) -> String {
    format!("roadid.truth.{sha256}")
}

/// A mark as one line for the page: `12.000–40.000 s · wet asphalt · all wheels`.
pub fn describe(mark: &Mark) -> String {
    let what = match (&mark.road, mark.mu_max) {
        (Some(road), Some(mu)) => format!("{road}, μmax {mu}"),
        (Some(road), None) => road.clone(),
        (None, Some(mu)) => format!("μmax {mu}"),
        (None, None) => String::new(),
    };
    let wheels = mark
        .wheels
        .as_ref()
        .map_or_else(|| "all wheels".to_string(), |w| w.join(" "));
    format!("{:.3}–{:.3} s · {what} · {wheels}", mark.from_s, mark.to_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::log::{scenario_log, DEMO_SCENARIO};
    use roadid_core::paper_road_table;

    fn road(name: &str) -> Known {
        Known::Road(name.to_string())
    }

    /// A μmax-only mark: the truth's μmax over it is the value, and no road is true there.
    #[test]
    fn a_mu_max_mark_scores_mu_max_only() {
        let log = scenario_log(DEMO_SCENARIO).unwrap();
        let roads = paper_road_table();
        let known = Known::of_choice(&Known::choice(None), " 0.42 ").unwrap();
        assert_eq!(known, Known::MuMax(0.42));
        assert_eq!(Known::of_choice("mu", "high"), None);
        assert_eq!(
            Known::of_choice("road:wet asphalt", ""),
            Some(road("wet asphalt"))
        );
        let marks = with_mark(
            &TruthMarks::new(),
            view_mark(Some((2.0, 4.0)), (0.0, 10.0), &known),
        );
        let with = marked(log.clone(), &marks, &roads);
        let at = |t: f64| log.log.time_s.iter().position(|&x| x >= t).unwrap();
        let mu = with.truth.mu_max[0].as_ref().unwrap();
        assert_eq!(mu[at(3.0)], 0.42);
        assert!(mu[at(5.0)].is_nan());
        assert_eq!(
            describe(&marks.marks[0]),
            "2.000–4.000 s · μmax 0.42 · all wheels"
        );
    }

    /// Moving a mark's ends keeps the marks in time order; a mark ending before it starts
    /// is refused where every mark is checked.
    #[test]
    fn a_mark_is_moved_and_a_backwards_one_refused() {
        let roads = paper_road_table();
        let mut marks = with_mark(
            &TruthMarks::new(),
            view_mark(Some((1.0, 2.0)), (0.0, 10.0), &road("ice")),
        );
        marks = with_mark(
            &marks,
            view_mark(Some((5.0, 6.0)), (0.0, 10.0), &road("snow")),
        );
        let moved = with_times(&marks, 1, 0.2, 0.8);
        let order: Vec<_> = moved
            .marks
            .iter()
            .map(|m| (m.from_s, m.road.clone().unwrap()))
            .collect();
        assert_eq!(order, [(0.2, "snow".to_string()), (1.0, "ice".to_string())]);
        assert!(with_times(&marks, 0, 3.0, 2.0)
            .check("the marks", &roads)
            .is_err());
        assert_eq!(with_times(&marks, 7, 0.0, 1.0), marks);
    }

    #[test]
    fn a_sets_marks_return_on_their_own_log_only() {
        let marks = with_mark(
            &TruthMarks::new(),
            view_mark(Some((1.0, 2.0)), (0.0, 10.0), &road("ice")),
        );
        let saved = SetMarks {
            log_sha256: "ab12".into(),
            marks: marks.clone(),
        };
        let json = serde_json::to_string(&saved).unwrap();
        let read: SetMarks = serde_json::from_str(&json).unwrap();
        assert_eq!(read.clone().for_log(Some("ab12")), Some(marks));
        assert_eq!(read.clone().for_log(Some("cd34")), None);
        assert_eq!(read.for_log(None), None);
        assert_eq!(
            SetMarks::storage_key(" track day "),
            "roadid.set-marks.v1.track day"
        );
    }

    #[test]
    fn marks_replace_the_truth_and_no_marks_give_it_back() {
        let log = scenario_log(DEMO_SCENARIO).unwrap();
        let roads = paper_road_table();
        let mut marks = TruthMarks::new();
        marks
            .marks
            .push(view_mark(Some((0.5, 1.0)), (0.0, 10.0), &road("ice")));
        let with = marked(log.clone(), &marks, &roads);
        let labels = with.truth.road[0].as_ref().unwrap();
        let at = |t: f64| log.log.time_s.iter().position(|&x| x >= t).unwrap();
        assert_eq!(labels.get(at(0.7)), Some("ice"));
        assert_eq!(labels.get(at(0.2)), Some(""));
        // The view's last sample is covered.
        assert_eq!(labels.get(at(1.0)), Some("ice"));
        let without = marked(with.clone(), &TruthMarks::new(), &roads);
        assert!(Arc::ptr_eq(&without.truth, &log.truth));
        assert_eq!(
            describe(&marks.marks[0]),
            "0.500–1.000 s · ice · all wheels"
        );
        // A new mark cuts the ones it overlaps: 0.5–1.0 ice, then 0.8–2.0 snow.
        let both = with_mark(
            &marks,
            view_mark(Some((0.8, 2.0)), (0.0, 10.0), &road("snow")),
        );
        let spans: Vec<(f64, f64, &str)> = (both.marks.iter())
            .map(|m| {
                (
                    m.from_s,
                    (m.to_s * 1e6).round() / 1e6,
                    m.road.as_deref().unwrap(),
                )
            })
            .collect();
        assert_eq!(spans, [(0.5, 0.8, "ice"), (0.8, 2.0, "snow")]);
        let inside = with_mark(
            &both,
            view_mark(Some((1.0, 1.5)), (0.0, 10.0), &road("ice")),
        );
        let roads: Vec<&str> = inside
            .marks
            .iter()
            .filter_map(|m| m.road.as_deref())
            .collect();
        assert_eq!(roads, ["ice", "snow", "ice", "snow"]);
        // Not zoomed: the whole log.
        let whole = view_mark(None, (0.001, 10.0), &road("snow"));
        assert_eq!((whole.from_s, whole.road.as_deref()), (0.001, Some("snow")));
        assert!(whole.to_s > 10.0);
    }
}
