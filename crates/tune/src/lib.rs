//! Parameter sweeps: the forgetting factor λ, the window T, the minimum slip and
//! optionally one road-table coefficient, scored against the truth of one or more logs.
//!
//! Contract:
//! - A [`Grid`] lists values per parameter (a list, or `from`/`to`/`step`); its cells are
//!   the cartesian product, numbered in a fixed order ([`Grid::cells`]), each one
//!   configuration: the base configuration with that cell's values. At most
//!   [`MAX_VALUES`] values a parameter and [`MAX_CELLS`] cells: checked before any cell is
//!   made, without overflow, with an error naming the limit.
//! - [`score_log`] runs the same analysis as `roadid identify` and the workbench on one
//!   log and one cell, and gives its [`Figures`] (means over the wheels that have truth)
//!   and its [`Objective`] score. Lower is better for every objective.
//! - [`sweep`] scores every (cell, log) pair, on `jobs` threads, and gives one row per
//!   pair plus, per cell, the mean over the logs. The result does not depend on `jobs`:
//!   each pair is computed alone and the rows are put back in order.
//! - A log without truth (`mu_max_true` or `road_true`) cannot be scored: an error that
//!   says so, before anything runs.
//! - Each (cell, log) pair is an independent job, so a sweep splits over machines with
//!   `roadid sweep --cell K` per cell and log and merges by concatenating the rows
//!   (`docs/tuning.md` shows it under GNU Parallel).
//! - [`heat_map`] and [`pareto_front`] read a sweep's results: the score over two swept
//!   parameters with the others at their best, and the settings that no other beats in
//!   both accuracy and latency.

mod error;
mod explore;
pub use error::{NoTruth, TuneError};
pub use explore::{accuracy_and_latency, heat_map, pareto_front, HeatMap, Param};
use roadid_core::{Config, ConfigError, Log, Wheel};
use roadid_io::Truth;
use roadid_report::{analyse, metrics};
use serde::Deserialize;

/// The most values one swept parameter may have.
pub const MAX_VALUES: usize = 10_000;

/// The most cells a grid may have.
pub const MAX_CELLS: usize = 100_000;

/// Values of one swept parameter.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Values {
    List(Vec<f64>),
    Range { from: f64, to: f64, step: f64 },
}

impl Values {
    /// The values, in order; a range includes `to` when a step lands on it (within 1e-9).
    pub fn expand(&self, name: &str) -> Result<Vec<f64>, TuneError> {
        match self {
            Values::List(v) if v.is_empty() => Err(TuneError::NoValues {
                name: name.to_string(),
            }),
            Values::List(v) => Ok(v.clone()),
            Values::Range { from, to, step } => {
                if !(step.is_finite()
                    && *step > 0.0
                    && from.is_finite()
                    && to.is_finite()
                    && to >= from)
                {
                    return Err(TuneError::BadRange {
                        name: name.to_string(),
                    });
                }
                // Counted in f64 first: a count past usize's range must not wrap to 0.
                let count = ((to - from) / step + 1e-9).floor() + 1.0;
                if count.is_nan() || count > MAX_VALUES as f64 {
                    return Err(TuneError::TooManyValues {
                        name: name.to_string(),
                        count,
                    });
                }
                let n = count as usize;
                // Rounded to 12 significant digits: 0.1 + 2·0.1 is 0.3, not 0.30000000000000004.
                let tidy = |v: f64| format!("{v:.12e}").parse().unwrap_or(v);
                Ok((0..n).map(|k| tidy(from + k as f64 * step)).collect())
            }
        }
    }
}

/// One road-table coefficient to sweep.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadCoefficient {
    /// The road's name in the base configuration's table.
    pub road: String,
    /// `c1`, `c2` or `c3`.
    pub coefficient: String,
    pub values: Values,
}

/// What to sweep; a parameter left out keeps the base configuration's value.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    pub forgetting_factor: Option<Values>,
    pub window_s: Option<Values>,
    pub min_slip: Option<Values>,
    pub road: Option<RoadCoefficient>,
}

/// One cell of a grid: the values it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub forgetting_factor: f64,
    pub window_s: f64,
    pub min_slip: f64,
    /// The swept road coefficient's value, if one is swept.
    pub road_value: Option<f64>,
}

impl std::fmt::Display for Cell {
    /// `forgetting_factor 0.9, window_s 0.2, min_slip 0.03` (and `road value 1.1`), by the
    /// configuration's keys.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "forgetting_factor {}, window_s {}, min_slip {}",
            self.forgetting_factor, self.window_s, self.min_slip
        )?;
        match self.road_value {
            Some(v) => write!(f, ", road value {v}"),
            None => Ok(()),
        }
    }
}

impl Grid {
    pub fn from_json(text: &str, source: &str) -> Result<Grid, TuneError> {
        serde_json::from_str(text).map_err(|e| TuneError::GridFile {
            source_name: source.to_string(),
            message: e.to_string(),
        })
    }

    /// The cells, λ slowest and the road coefficient fastest.
    pub fn cells(&self, base: &Config) -> Result<Vec<Cell>, TuneError> {
        let e = &base.estimator;
        let axis = |v: &Option<Values>, name: &str, default: f64| {
            v.as_ref().map_or(Ok(vec![default]), |v| v.expand(name))
        };
        let lambdas = axis(
            &self.forgetting_factor,
            "forgetting_factor",
            e.forgetting_factor,
        )?;
        let windows = axis(&self.window_s, "window_s", e.window_s)?;
        let slips = axis(&self.min_slip, "min_slip", e.min_slip)?;
        let road_values: Vec<Option<f64>> = match &self.road {
            None => vec![None],
            Some(r) => {
                road_index(base, r)?;
                r.values
                    .expand(&format!("{} {}", r.road, r.coefficient))?
                    .into_iter()
                    .map(Some)
                    .collect()
            }
        };
        let count = [lambdas.len(), windows.len(), slips.len(), road_values.len()]
            .into_iter()
            .try_fold(1usize, usize::checked_mul)
            .filter(|&n| n <= MAX_CELLS);
        let Some(count) = count else {
            return Err(TuneError::TooManyCells {
                lambdas: lambdas.len(),
                windows: windows.len(),
                slips: slips.len(),
                roads: road_values.len(),
            });
        };
        let mut cells = Vec::with_capacity(count);
        for &forgetting_factor in &lambdas {
            for &window_s in &windows {
                for &min_slip in &slips {
                    for &road_value in &road_values {
                        cells.push(Cell {
                            forgetting_factor,
                            window_s,
                            min_slip,
                            road_value,
                        });
                    }
                }
            }
        }
        Ok(cells)
    }
}

fn road_index(base: &Config, r: &RoadCoefficient) -> Result<usize, TuneError> {
    if !["c1", "c2", "c3"].contains(&r.coefficient.as_str()) {
        return Err(TuneError::NoCoefficient(r.coefficient.clone()));
    }
    base.roads
        .iter()
        .position(|road| road.name == r.road)
        .ok_or_else(|| TuneError::NoRoad(r.road.clone()))
}

/// The configuration of `cell`: `base` with its values, validated by the core.
pub fn configure(base: &Config, grid: &Grid, cell: &Cell) -> Result<Config, TuneError> {
    let mut config = base.clone();
    config.estimator.forgetting_factor = cell.forgetting_factor;
    if grid.forgetting_factor.is_some() {
        // A swept λ is per sample: the forgetting time, which would override it, is off.
        config.estimator.forgetting_time_s = 0.0;
    }
    config.estimator.window_s = cell.window_s;
    config.estimator.min_slip = cell.min_slip;
    if let (Some(r), Some(value)) = (&grid.road, cell.road_value) {
        let road = &mut config.roads[road_index(base, r)?];
        match r.coefficient.as_str() {
            "c1" => road.c1 = value,
            "c2" => road.c2 = value,
            _ => road.c3 = value,
        }
    }
    config
        .validate()
        .map_err(|error| TuneError::InvalidCell(Box::new((cell.clone(), error))))?;
    Ok(config)
}

/// What a sweep minimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// 1 − the share of samples on the true road.
    WrongRoad,
    /// Median |μmax − truth|.
    MuMaxErrorMedian,
    /// 95th percentile of |μmax − truth|.
    MuMaxErrorP95,
    /// Mean latency after a road change \[s\]; a change never followed counts as the time
    /// to the next change (or the end).
    Latency,
    /// False switches per minute.
    FalseSwitches,
    /// `wrong_road + 2·μmax error median + latency + 0.1·false switches per minute`,
    /// over the terms the log's truth gives (a log without a road change has no latency).
    Weighted,
}

impl Objective {
    pub const NAMES: [&'static str; 6] = [
        "wrong-road",
        "mu-max-error-median",
        "mu-max-error-p95",
        "latency",
        "false-switches",
        "weighted",
    ];

    pub fn parse(name: &str) -> Result<Objective, TuneError> {
        Ok(match name {
            "wrong-road" => Objective::WrongRoad,
            "mu-max-error-median" => Objective::MuMaxErrorMedian,
            "mu-max-error-p95" => Objective::MuMaxErrorP95,
            "latency" => Objective::Latency,
            "false-switches" => Objective::FalseSwitches,
            "weighted" => Objective::Weighted,
            _ => {
                return Err(TuneError::NoObjective {
                    name: name.to_string(),
                })
            }
        })
    }

    pub fn score(self, f: &Figures) -> f64 {
        match self {
            Objective::WrongRoad => 1.0 - f.correct_road_share,
            Objective::MuMaxErrorMedian => f.mu_max_error_median,
            Objective::MuMaxErrorP95 => f.mu_max_error_p95,
            Objective::Latency => f.latency_s,
            Objective::FalseSwitches => f.false_switches_per_min,
            Objective::Weighted => {
                let terms = [
                    1.0 - f.correct_road_share,
                    2.0 * f.mu_max_error_median,
                    f.latency_s,
                    0.1 * f.false_switches_per_min,
                ];
                // A term the log's truth cannot give (no road change: no latency) is
                // left out, rather than making the whole score unknown.
                let known = terms.into_iter().filter(|t| t.is_finite());
                known.fold(f64::NAN, |sum, t| if sum.is_nan() { t } else { sum + t })
            }
        }
    }
}

/// A log's figures under one configuration: means over its wheels with truth. A figure
/// the truth cannot give (no `road_true` for the road figures) is NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    pub correct_road_share: f64,
    pub mu_max_error_median: f64,
    pub mu_max_error_p95: f64,
    pub latency_s: f64,
    pub false_switches_per_min: f64,
}

/// A log to score against.
pub struct ScoredLog<'a> {
    pub name: &'a str,
    pub log: &'a Log,
    pub truth: &'a Truth,
}

/// Refuses a log without truth, saying why.
pub fn check_truth(log: &ScoredLog) -> Result<(), NoTruth> {
    if log.truth.is_empty() {
        return Err(NoTruth {
            log: log.name.to_string(),
        });
    }
    Ok(())
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        sum / n as f64
    }
}

/// The figures of one log under `config`.
pub fn score_log(log: &ScoredLog, config: &Config) -> Result<Figures, ConfigError> {
    let analysis = analyse(log.log, log.truth, config)?;
    let duration_min = match (analysis.time_s.first(), analysis.time_s.last()) {
        (Some(a), Some(b)) if b > a => (b - a) / 60.0,
        _ => f64::NAN,
    };
    let end = analysis.time_s.last().copied().unwrap_or(0.0);
    let wheels: Vec<_> = Wheel::ALL
        .into_iter()
        .filter_map(|w| metrics(&analysis, w).truth)
        .collect();
    let pick = |f: &dyn Fn(&roadid_report::TruthMetrics) -> Option<f64>| {
        mean(wheels.iter().filter_map(f).filter(|v| v.is_finite()))
    };
    let latency = |t: &roadid_report::TruthMetrics| {
        let n = t.changes.len();
        (n > 0).then(|| {
            let to_next =
                |k: usize| t.changes.get(k + 1).map_or(end, |c| c.time_s) - t.changes[k].time_s;
            mean((0..n).map(|k| t.changes[k].latency_s.unwrap_or_else(|| to_next(k))))
        })
    };
    Ok(Figures {
        correct_road_share: pick(&|t| t.correct_road_share),
        mu_max_error_median: pick(&|t| t.mu_max_error_median),
        mu_max_error_p95: pick(&|t| t.mu_max_error_p95),
        latency_s: pick(&latency),
        false_switches_per_min: pick(&|t| t.false_switches.map(|n| n as f64 / duration_min)),
    })
}

/// One row of a sweep: a cell on one log, or (`log` = `None`) the mean over the logs.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub cell_index: usize,
    pub cell: Cell,
    pub log: Option<String>,
    pub figures: Figures,
    pub score: f64,
}

/// Scores every (cell, log) pair on `jobs` threads; see the module docs.
pub fn sweep(
    logs: &[ScoredLog],
    base: &Config,
    grid: &Grid,
    objective: Objective,
    jobs: usize,
    only_cell: Option<usize>,
) -> Result<Vec<Row>, TuneError> {
    sweep_with_progress(logs, base, grid, objective, jobs, only_cell, &|_, _| {})
}

/// [`sweep`], calling `progress(done, total)` after each (cell, log) pair, from whichever
/// thread scored it.
pub fn sweep_with_progress(
    logs: &[ScoredLog],
    base: &Config,
    grid: &Grid,
    objective: Objective,
    jobs: usize,
    only_cell: Option<usize>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Row>, TuneError> {
    logs.iter().try_for_each(check_truth)?;
    let cells = grid.cells(base)?;
    let chosen: Vec<usize> = match only_cell {
        Some(k) if k < cells.len() => vec![k],
        Some(k) => {
            return Err(TuneError::NoCell {
                cell: k,
                cells: cells.len(),
            })
        }
        None => (0..cells.len()).collect(),
    };
    let configs = chosen
        .iter()
        .map(|&k| configure(base, grid, &cells[k]))
        .collect::<Result<Vec<_>, _>>()?;
    let pairs: Vec<(usize, usize)> = (0..chosen.len())
        .flat_map(|c| (0..logs.len()).map(move |l| (c, l)))
        .collect();
    let results = parallel_map(&pairs, jobs, progress, |&(c, l)| {
        score_log(&logs[l], &configs[c])
    });
    let names: Vec<&str> = logs.iter().map(|l| l.name).collect();
    let mut rows = Vec::with_capacity(pairs.len() + chosen.len());
    for (c, &k) in chosen.iter().enumerate() {
        let per_log = results[c * logs.len()..(c + 1) * logs.len()]
            .iter()
            .cloned()
            .collect::<Result<Vec<Figures>, _>>()?;
        rows.extend(cell_rows(k, &cells[k], &names, &per_log, objective));
    }
    Ok(rows)
}

/// One cell's rows, as `roadid sweep` writes them: each log's (`per_log[l]` scored on
/// `logs[l]`), then the mean over the logs ([`combine`], the `*` row).
pub fn cell_rows(
    cell_index: usize,
    cell: &Cell,
    logs: &[&str],
    per_log: &[Figures],
    objective: Objective,
) -> Vec<Row> {
    let row = |log: Option<&str>, figures: Figures, score: f64| Row {
        cell_index,
        cell: cell.clone(),
        log: log.map(str::to_string),
        figures,
        score,
    };
    let each = logs
        .iter()
        .zip(per_log)
        .map(|(name, f)| row(Some(name), *f, objective.score(f)));
    let (figures, score) = combine(per_log, objective);
    each.chain(std::iter::once(row(None, figures, score)))
        .collect()
}

/// A cell's figures and score over several logs: the mean of each figure and of the
/// logs' scores, each over the logs that give it (a uniform road has no latency). The
/// `*` rows of [`sweep`], and the workbench's rows, are this.
pub fn combine(per_log: &[Figures], objective: Objective) -> (Figures, f64) {
    let scores = per_log.iter().map(|f| objective.score(f));
    (
        mean_figures(per_log),
        mean(scores.filter(|s| s.is_finite())),
    )
}

fn mean_figures(all: &[Figures]) -> Figures {
    let m = |f: fn(&Figures) -> f64| mean(all.iter().map(f).filter(|v| v.is_finite()));
    Figures {
        correct_road_share: m(|f| f.correct_road_share),
        mu_max_error_median: m(|f| f.mu_max_error_median),
        mu_max_error_p95: m(|f| f.mu_max_error_p95),
        latency_s: m(|f| f.latency_s),
        false_switches_per_min: m(|f| f.false_switches_per_min),
    }
}

/// `f` over `items` on `jobs` scoped threads, results in the items' order.
fn parallel_map<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, items.len().max(1)) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                let r = f(item);
                if let Ok(mut out) = out.lock() {
                    out[i] = Some(r);
                }
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, items.len());
            });
        }
    });
    out.into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect()
}

/// The CSV header of [`write_rows`].
pub const HEADER: &str = "cell,log,forgetting_factor,window_s,min_slip,road_value,score,correct_road_share,mu_max_error_median,mu_max_error_p95,latency_s,false_switches_per_min";

/// The rows as CSV lines (without the header); the mean over logs has `log` = `*`.
pub fn write_rows(rows: &[Row]) -> String {
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v}")
        } else {
            String::new()
        }
    };
    rows.iter()
        .map(|r| {
            let log = r
                .log
                .as_deref()
                .map_or("*".to_string(), |l| roadid_io::csv_field(l).into_owned());
            let f = &r.figures;
            format!(
                "{},{log},{},{},{},{},{},{},{},{},{},{}\n",
                r.cell_index,
                r.cell.forgetting_factor,
                r.cell.window_s,
                r.cell.min_slip,
                r.cell.road_value.map_or(String::new(), num),
                num(r.score),
                num(f.correct_road_share),
                num(f.mu_max_error_median),
                num(f.mu_max_error_p95),
                num(f.latency_s),
                num(f.false_switches_per_min),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures(correct: f64, error: f64, latency: f64, switches: f64) -> Figures {
        Figures {
            correct_road_share: correct,
            mu_max_error_median: error,
            mu_max_error_p95: error,
            latency_s: latency,
            false_switches_per_min: switches,
        }
    }

    #[test]
    fn weighted_leaves_out_the_terms_the_truth_cannot_give() {
        let all = figures(0.9, 0.01, 0.5, 2.0);
        // 0.1 + 2·0.01 + 0.5 + 0.1·2
        assert!((Objective::Weighted.score(&all) - 0.82).abs() < 1e-15);
        let one_road = figures(0.9, 0.01, f64::NAN, 2.0);
        assert!((Objective::Weighted.score(&one_road) - 0.32).abs() < 1e-15);
        let nothing = figures(f64::NAN, f64::NAN, f64::NAN, f64::NAN);
        assert!(Objective::Weighted.score(&nothing).is_nan());
    }

    #[test]
    fn the_mean_over_logs_counts_the_logs_that_give_a_figure() {
        let (mean, score) = combine(
            &[
                figures(0.9, 0.01, 0.5, 2.0),
                figures(0.7, 0.03, f64::NAN, 0.0),
            ],
            Objective::Latency,
        );
        assert!((mean.correct_road_share - 0.8).abs() < 1e-15);
        assert!((mean.mu_max_error_median - 0.02).abs() < 1e-15);
        assert_eq!(mean.latency_s, 0.5, "one log has no road change");
        assert_eq!(score, 0.5);
    }
}
