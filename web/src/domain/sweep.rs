//! The pure part of the tuning panel's sweep: the grid typed into the page, the answers
//! gathered as they arrive, and the results table's columns and Pareto front.
//!
//! Contract: the cells and their scores are `roadid-tune`'s, as `roadid sweep` computes
//! them; [`SweepState`] gathers the per-log answers, in any order, into the same rows as
//! the CLI's (each log's, and the mean, `*`), and saves them as the CLI writes them.

use std::sync::Arc;

use roadid_report::format::fixed;
use roadid_tune::{
    accuracy_and_latency, pareto_front, Cell, Figures, Grid, Objective, Param, RoadCoefficient,
    Values,
};

use crate::domain::log::{scenario_log, LoadedLog};
use crate::error::{ListError, WebError};

/// A comma- or space-separated list of numbers and ranges `from:to:step` (as the CLI's
/// grid's `{from, to, step}`, `to` included), or a message naming the field.
pub fn parse_list(label: &str, text: &str) -> Result<Vec<f64>, ListError> {
    let number = |t: &str| {
        t.parse::<f64>().map_err(|_| ListError::NotANumber {
            label: label.to_string(),
            text: t.to_string(),
        })
    };
    let mut values = Vec::new();
    for token in text.split([',', ' ', ';']).filter(|t| !t.is_empty()) {
        match token.split(':').collect::<Vec<_>>()[..] {
            [one] => values.push(number(one)?),
            [from, to, step] => {
                let range = Values::Range {
                    from: number(from)?,
                    to: number(to)?,
                    step: number(step)?,
                };
                values.extend(range.expand(label)?);
            }
            _ => {
                return Err(ListError::NotARange {
                    label: label.to_string(),
                    text: token.to_string(),
                })
            }
        }
    }
    if values.is_empty() {
        return Err(ListError::Empty {
            label: label.to_string(),
        });
    }
    Ok(values)
}

/// A road-table coefficient to sweep: the road's name, `c1`, `c2` or `c3`, and the
/// values' text. No road, or no values, sweeps none.
pub type RoadChoice<'a> = (&'a str, &'a str, &'a str);

/// The grid of the three lists, and of the road coefficient if one is chosen.
pub fn grid_of(
    lambdas: &str,
    windows: &str,
    slips: &str,
    road: RoadChoice,
) -> Result<Grid, ListError> {
    let (name, coefficient, values) = road;
    let road = (!name.is_empty() && !values.trim().is_empty())
        .then(|| {
            let label = format!("{name} {coefficient} values");
            parse_list(&label, values).map(|v| RoadCoefficient {
                road: name.to_string(),
                coefficient: coefficient.to_string(),
                values: Values::List(v),
            })
        })
        .transpose()?;
    Ok(Grid {
        forgetting_factor: Some(Values::List(parse_list("λ values", lambdas)?)),
        window_s: Some(Values::List(parse_list("T values", windows)?)),
        min_slip: Some(Values::List(parse_list("minimum slip values", slips)?)),
        road,
    })
}

/// One cell's row: the mean over the logs, and each log's score.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    pub index: usize,
    pub cell: Cell,
    pub figures: Figures,
    pub score: f64,
    pub log_scores: Vec<f64>,
}

/// A sweep's answers as they arrive, in any order: a cell's row is made when its last
/// log comes in, by [`roadid_tune::combine`], as `roadid sweep`'s `*` row is.
#[derive(Debug, Clone)]
pub struct SweepState {
    pub logs: Vec<String>,
    pub cells: Vec<Cell>,
    pub objective: Objective,
    per_log: Vec<Vec<Option<Figures>>>,
    pub rows: Vec<SweepRow>,
    pub jobs_done: usize,
}

impl SweepState {
    pub fn new(logs: Vec<String>, cells: Vec<Cell>, objective: Objective) -> SweepState {
        let per_log = vec![vec![None; logs.len()]; cells.len()];
        SweepState {
            logs,
            cells,
            objective,
            per_log,
            rows: Vec::new(),
            jobs_done: 0,
        }
    }

    pub fn total_jobs(&self) -> usize {
        self.cells.len() * self.logs.len()
    }

    pub fn is_complete(&self) -> bool {
        self.rows.len() == self.cells.len()
    }

    /// Records log `log`'s figures for cell `cell`; a pair out of range or already in
    /// is ignored.
    pub fn record(&mut self, cell: usize, log: usize, figures: Figures) {
        let Some(slot) = self.per_log.get_mut(cell).and_then(|c| c.get_mut(log)) else {
            return;
        };
        if slot.is_some() {
            return;
        }
        *slot = Some(figures);
        self.jobs_done += 1;
        let all: Option<Vec<Figures>> = self.per_log[cell].iter().copied().collect();
        if let Some(all) = all {
            let (figures, score) = roadid_tune::combine(&all, self.objective);
            self.rows.push(SweepRow {
                index: cell,
                cell: self.cells[cell].clone(),
                figures,
                score,
                log_scores: all.iter().map(|f| self.objective.score(f)).collect(),
            });
        }
    }
}

impl SweepState {
    /// The results as `roadid sweep` writes them (header included): per cell, each log's
    /// row, then the mean (`*`); cells in grid order, complete cells only.
    pub fn to_csv(&self) -> String {
        let names: Vec<&str> = self.logs.iter().map(String::as_str).collect();
        let mut rows = Vec::new();
        for (k, per_log) in self.per_log.iter().enumerate() {
            let Some(all) = per_log.iter().copied().collect::<Option<Vec<Figures>>>() else {
                continue;
            };
            let cell = &self.cells[k];
            rows.extend(roadid_tune::cell_rows(
                k,
                cell,
                &names,
                &all,
                self.objective,
            ));
        }
        format!(
            "{}\n{}",
            roadid_tune::HEADER,
            roadid_tune::write_rows(&rows)
        )
    }
}

/// The progress line: cells done of all, and the time left from the jobs' rate so far.
pub fn progress_text(state: &SweepState, elapsed_s: f64, running: bool) -> String {
    let (n, of) = (state.rows.len(), state.cells.len());
    let (jobs, all) = (state.jobs_done, state.total_jobs());
    if state.is_complete() {
        return format!("{n} / {of} cells in {elapsed_s:.1} s");
    }
    if !running {
        return format!("{n} / {of} cells · cancelled");
    }
    let left = if jobs > 0 {
        elapsed_s / jobs as f64 * (all - jobs) as f64
    } else {
        f64::NAN
    };
    format!("{n} / {of} cells · about {} s left", fixed(Some(left), 0))
}

/// The logs the sweep scores: the open log if chosen, the chosen files, then the chosen
/// scenarios, generated once and kept.
pub fn chosen_logs(
    open: Option<Arc<LoadedLog>>,
    use_open: bool,
    files: &[(Arc<LoadedLog>, bool)],
    scenarios: &[String],
    generated: &mut Vec<(String, Arc<LoadedLog>)>,
) -> Result<Vec<Arc<LoadedLog>>, WebError> {
    let mut logs = Vec::new();
    if use_open {
        logs.extend(open);
    }
    logs.extend(files.iter().filter(|(_, on)| *on).map(|(l, _)| l.clone()));
    for name in scenarios {
        if let Some((_, log)) = generated.iter().find(|(n, _)| n == name) {
            logs.push(log.clone());
        } else {
            let log = Arc::new(scenario_log(name)?);
            generated.push((name.clone(), log.clone()));
            logs.push(log);
        }
    }
    if logs.is_empty() {
        return Err(WebError::NoSweepLog);
    }
    logs.iter()
        .try_for_each(|l| roadid_tune::check_truth(&l.scored()))?;
    Ok(logs)
}

// The results table: its columns, and the Pareto front it marks.

/// A column the table sorts by: its header and a row's value.
pub type Column = (&'static str, fn(&SweepRow) -> f64);

pub const COLUMNS: [Column; 8] = [
    ("score", |r| r.score),
    ("λ", |r| r.cell.forgetting_factor),
    ("T [s]", |r| r.cell.window_s),
    ("min. slip", |r| r.cell.min_slip),
    ("correct road", |r| r.figures.correct_road_share),
    ("|μmax error| median", |r| r.figures.mu_max_error_median),
    ("latency [s]", |r| r.figures.latency_s),
    ("false switches /min", |r| r.figures.false_switches_per_min),
];
/// After the fixed columns: the worst log's score, then each log's.
pub const WORST: usize = COLUMNS.len();
/// The swept road coefficient's value, shown after the minimum slip when one is swept.
pub const ROAD: usize = usize::MAX;
/// The fixed column after which the road coefficient's goes.
pub const AFTER_SLIP: usize = 3;

pub fn worst(r: &SweepRow) -> f64 {
    r.log_scores.iter().copied().fold(f64::NAN, f64::max)
}

pub fn column_value(r: &SweepRow, column: usize) -> f64 {
    match column {
        ROAD => r.cell.road_value.unwrap_or(f64::NAN),
        c if c < WORST => (COLUMNS[c].1)(r),
        WORST => worst(r),
        c => r.log_scores.get(c - WORST - 1).copied().unwrap_or(f64::NAN),
    }
}

/// The rows' (accuracy, latency) points and, by row, those on the Pareto front: one
/// computation for the table's mark and the plot.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Front {
    pub points: Vec<(f64, f64)>,
    pub rows: Vec<usize>,
    pub cells: Vec<usize>,
}

pub fn front_of(rows: &[SweepRow]) -> Front {
    let points: Vec<_> = rows
        .iter()
        .map(|r| accuracy_and_latency(&r.figures))
        .collect();
    let on_front = pareto_front(&points);
    let cells = on_front.iter().map(|&i| rows[i].index).collect();
    Front {
        points,
        rows: on_front,
        cells,
    }
}

/// The parameters that take more than one value in the sweep.
pub fn swept(cells: &[Cell]) -> Vec<Param> {
    Param::ALL
        .into_iter()
        .filter(|p| p.values(cells).len() > 1)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use roadid_core::Config;

    const NO_ROAD: RoadChoice = ("", "c1", "");

    #[test]
    fn a_road_coefficient_joins_the_grid_when_it_has_values() {
        let grid = grid_of("0.95", "0.2", "0.03", ("snow", "c1", "0.18, 0.2")).unwrap();
        let cells = grid.cells(&Config::default()).unwrap();
        assert_eq!(
            cells.iter().map(|c| c.road_value).collect::<Vec<_>>(),
            [Some(0.18), Some(0.2)]
        );
        let snow = |c: &Config| c.roads.iter().find(|r| r.name == "snow").map(|r| r.c1);
        let configured = roadid_tune::configure(&Config::default(), &grid, &cells[1]).unwrap();
        assert_eq!(snow(&configured), Some(0.2));
        assert_eq!(
            grid_of("0.95", "0.2", "0.03", ("snow", "c1", " "))
                .unwrap()
                .road,
            None
        );
        assert_eq!(
            grid_of("0.95", "0.2", "0.03", ("snow", "c2", "9, x"))
                .unwrap_err()
                .to_string(),
            "snow c2 values: `x` is not a number"
        );
    }

    #[test]
    fn lists_and_their_errors() {
        let parse_list = |label, text| parse_list(label, text).map_err(|e| e.to_string());
        assert_eq!(
            parse_list("λ", "0.9, 0.95;0.98 1"),
            Ok(vec![0.9, 0.95, 0.98, 1.0])
        );
        assert_eq!(
            parse_list("λ", " , "),
            Err("λ: give at least one value".into())
        );
        assert_eq!(
            parse_list("λ", "0.9, x"),
            Err("λ: `x` is not a number".into())
        );
        // A range, as the CLI's {from, to, step}: 0.1 + 2·0.1 is 0.3, `to` included.
        assert_eq!(
            parse_list("T", "0.1:0.3:0.1, 0.5"),
            Ok(vec![0.1, 0.2, 0.3, 0.5])
        );
        assert_eq!(
            parse_list("T", "0.1:0.3"),
            Err("T: `0.1:0.3` is neither a number nor from:to:step".into())
        );
        assert!(parse_list("T", "0.3:0.1:0.1")
            .unwrap_err()
            .contains("from ≤ to"));
        let grid = grid_of("0.9, 0.95", "0.2", "0.02 0.03", NO_ROAD).unwrap();
        assert_eq!(grid.cells(&Config::default()).unwrap().len(), 4);
    }

    /// Answers in any order make the CLI's rows: each log's score and the `*` mean.
    #[test]
    fn answers_in_any_order_make_the_clis_rows() {
        let logs: Vec<LoadedLog> = ["snow-braking", "ice-braking"]
            .iter()
            .map(|n| scenario_log(n).unwrap())
            .collect();
        let scored: Vec<_> = logs.iter().map(LoadedLog::scored).collect();
        let grid = grid_of("0.9, 0.98", "0.2", "0.02", NO_ROAD).unwrap();
        let base = Config::default();
        let objective = Objective::Weighted;
        let cli = roadid_tune::sweep(&scored, &base, &grid, objective, 1, None).unwrap();
        let cells = grid.cells(&base).unwrap();
        let names = logs.iter().map(|l| l.source.clone()).collect();
        let mut state = SweepState::new(names, cells, objective);
        // Per-log rows, last cell first and logs reversed.
        let per_log: Vec<_> = cli.iter().filter(|r| r.log.is_some()).collect();
        for r in per_log.iter().rev() {
            let l = logs
                .iter()
                .position(|x| Some(&x.source) == r.log.as_ref())
                .unwrap();
            state.record(r.cell_index, l, r.figures);
            state.record(r.cell_index, l, r.figures); // a repeat is ignored
        }
        assert!(state.is_complete());
        assert_eq!(state.jobs_done, 4);
        for row in &state.rows {
            let mean = cli
                .iter()
                .find(|r| r.log.is_none() && r.cell_index == row.index)
                .unwrap();
            // Debug text, so that a figure no log gives (NaN) compares equal.
            let text = |f: &Figures, s: f64| format!("{f:?} {s:?}");
            assert_eq!(
                text(&row.figures, row.score),
                text(&mean.figures, mean.score)
            );
            let each: Vec<f64> = per_log
                .iter()
                .filter(|r| r.cell_index == row.index)
                .map(|r| r.score)
                .collect();
            assert_eq!(format!("{:?}", row.log_scores), format!("{each:?}"));
        }
        assert_eq!(progress_text(&state, 2.0, false), "2 / 2 cells in 2.0 s");
        // Saved as CSV: the CLI's output for the same sweep, byte for byte.
        let expected = format!("{}\n{}", roadid_tune::HEADER, roadid_tune::write_rows(&cli));
        assert_eq!(state.to_csv(), expected);
    }

    #[test]
    fn progress_estimates_the_time_left_from_the_jobs_done() {
        let cells = grid_of("0.9, 0.95", "0.2", "0.02", NO_ROAD)
            .unwrap()
            .cells(&Config::default())
            .unwrap();
        let figures = Figures {
            correct_road_share: 1.0,
            mu_max_error_median: 0.0,
            mu_max_error_p95: 0.0,
            latency_s: 0.0,
            false_switches_per_min: 0.0,
        };
        let mut state = SweepState::new(vec!["a".into(), "b".into()], cells, Objective::WrongRoad);
        state.record(0, 0, figures);
        // 1 job of 4 in 3 s: 9 s for the other 3.
        assert_eq!(
            progress_text(&state, 3.0, true),
            "0 / 2 cells · about 9 s left"
        );
        assert_eq!(progress_text(&state, 3.0, false), "0 / 2 cells · cancelled");
        state.record(7, 0, figures);
        assert_eq!(state.jobs_done, 1, "out of range is ignored");
    }
}
