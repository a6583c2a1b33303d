//! Truth the engineer marks on the open log: time ranges of a known road, scored against
//! as a log's truth columns are ([`roadid_io::truth_marks`]).
//!
//! Contract:
//! - [`marked`] gives the log with the marks as its truth; with no marks, its own truth
//!   (its columns', or the simulator's) again.
//! - [`view_mark`] is the mark of the plot's view (the whole log when it is not zoomed);
//!   [`with_mark`] adds it, the newest mark winning where marks overlap.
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

/// The mark of `road` over the plot's `view` \[s\], or over the whole log (`span`) when
/// the plot is not zoomed. Its end is just past the view's, so that the last sample shown
/// is covered.
pub fn view_mark(view: Option<(f64, f64)>, span: (f64, f64), road: &str) -> Mark {
    let (from_s, to_s) = view.unwrap_or(span);
    Mark {
        from_s,
        to_s: to_s + 1e-9 * to_s.abs().max(1.0),
        road: Some(road.to_string()),
        mu_max: None,
        wheels: None,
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

    #[test]
    fn marks_replace_the_truth_and_no_marks_give_it_back() {
        let log = scenario_log(DEMO_SCENARIO).unwrap();
        let roads = paper_road_table();
        let mut marks = TruthMarks::new();
        marks
            .marks
            .push(view_mark(Some((0.5, 1.0)), (0.0, 10.0), "ice"));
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
        let both = with_mark(&marks, view_mark(Some((0.8, 2.0)), (0.0, 10.0), "snow"));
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
        let inside = with_mark(&both, view_mark(Some((1.0, 1.5)), (0.0, 10.0), "ice"));
        let roads: Vec<&str> = inside
            .marks
            .iter()
            .filter_map(|m| m.road.as_deref())
            .collect();
        assert_eq!(roads, ["ice", "snow", "ice", "snow"]);
        // Not zoomed: the whole log.
        let whole = view_mark(None, (0.001, 10.0), "snow");
        assert_eq!((whole.from_s, whole.road.as_deref()), (0.001, Some("snow")));
        assert!(whole.to_s > 10.0);
    }
}
