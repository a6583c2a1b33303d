//! The tuning panel: a sweep of λ, T and the minimum slip over one or more logs with
//! truth (the open log, simulator scenarios), scored in the Web Workers, with progress,
//! time left and Cancel. The cells and their scores are `roadid-tune`'s, as
//! `roadid sweep` computes them; [`SweepState`] gathers the per-log answers into the
//! same rows as the CLI's (each log's, and the mean, `*`). The results are shown by
//! [`crate::sweep_results`].

use std::rc::Rc;
use std::sync::Arc;

use leptos::prelude::*;
use roadid_core::Config;
use roadid_tune::{Cell, Figures, Grid, Objective, RoadCoefficient, Values};

use crate::pool::Analyser;
use crate::state::{scenario_log, LoadedLog};
use crate::sweep_results::{show, SweepResults};

/// How often a running sweep's results are redrawn.
const FLUSH_INTERVAL: std::time::Duration = std::time::Duration::from_millis(250);

/// A comma- or space-separated list of numbers and ranges `from:to:step` (as the CLI's
/// grid's `{from, to, step}`, `to` included), or a message naming the field.
pub fn parse_list(label: &str, text: &str) -> Result<Vec<f64>, String> {
    let number = |t: &str| {
        t.parse::<f64>()
            .map_err(|_| format!("{label}: `{t}` is not a number"))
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
                return Err(format!(
                    "{label}: `{token}` is neither a number nor from:to:step"
                ))
            }
        }
    }
    if values.is_empty() {
        return Err(format!("{label}: give at least one value"));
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
) -> Result<Grid, String> {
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
        let mut rows = Vec::new();
        for (k, per_log) in self.per_log.iter().enumerate() {
            let Some(all) = per_log.iter().copied().collect::<Option<Vec<Figures>>>() else {
                continue;
            };
            let row = |log: Option<String>, figures: Figures, score: f64| roadid_tune::Row {
                cell_index: k,
                cell: self.cells[k].clone(),
                log,
                figures,
                score,
            };
            for (name, f) in self.logs.iter().zip(&all) {
                rows.push(row(Some(name.clone()), *f, self.objective.score(f)));
            }
            let (figures, score) = roadid_tune::combine(&all, self.objective);
            rows.push(row(None, figures, score));
        }
        format!(
            "{}\n{}",
            roadid_tune::HEADER,
            roadid_tune::write_rows(&rows)
        )
    }
}

/// The progress line: cells done of all, and the time left from the jobs' rate so far.
fn progress_text(state: &SweepState, elapsed_s: f64, running: bool) -> String {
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
    format!("{n} / {of} cells · about {} s left", show(left, 0))
}

/// The logs the sweep scores: the open log if chosen, the chosen files, then the chosen
/// scenarios, generated once and kept.
fn chosen_logs(
    open: Option<Arc<LoadedLog>>,
    use_open: bool,
    files: &[(Arc<LoadedLog>, bool)],
    scenarios: &[String],
    generated: &mut Vec<(String, Arc<LoadedLog>)>,
) -> Result<Vec<Arc<LoadedLog>>, String> {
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
        return Err("sweep: choose at least one log (the open log, a file or a scenario)".into());
    }
    logs.iter()
        .try_for_each(|l| roadid_tune::check_truth(&l.scored()))?;
    Ok(logs)
}

#[component]
pub fn TuningPanel(
    analyser: StoredValue<Analyser, LocalStorage>,
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    let lambdas = RwSignal::new("0.9, 0.95, 0.98".to_string());
    let windows = RwSignal::new("0.1, 0.2, 0.3".to_string());
    let slips = RwSignal::new("0.02, 0.03".to_string());
    let objective = RwSignal::new("weighted".to_string());
    let use_open = RwSignal::new(true);
    let scenarios: RwSignal<Vec<String>> = RwSignal::new(Vec::new());
    let road_name = RwSignal::new(String::new());
    let road_coefficient = RwSignal::new("c1".to_string());
    let road_values = RwSignal::new(String::new());
    // The grid of the last sweep started, for Apply.
    let swept_grid: StoredValue<Grid> = StoredValue::new(Grid::default());
    // The engineer's own logs for the sweep, each with whether it is chosen.
    let files: RwSignal<Vec<(Arc<LoadedLog>, bool)>, LocalStorage> =
        RwSignal::new_local(Vec::new());
    let generated: StoredValue<Vec<(String, Arc<LoadedLog>)>, LocalStorage> =
        StoredValue::new_local(Vec::new());
    let state: RwSignal<Option<SweepState>, LocalStorage> = RwSignal::new_local(None);
    let started = StoredValue::new(0.0f64);
    let running = RwSignal::new(false);
    // Answers not yet shown, and whether a redraw is due.
    let pending: StoredValue<Vec<(usize, usize, Figures)>> = StoredValue::new(Vec::new());
    let flush_due = StoredValue::new(false);
    let flush = move || {
        flush_due.set_value(false);
        let answers = pending.try_update_value(std::mem::take).unwrap_or_default();
        if answers.is_empty() {
            return;
        }
        state.update(|s| {
            if let Some(s) = s {
                for (k, l, figures) in answers {
                    s.record(k, l, figures);
                }
            }
        });
        if state.with_untracked(|s| s.as_ref().is_some_and(SweepState::is_complete)) {
            running.set(false);
        }
    };
    let run = move |_| {
        let planned = grid_of(
            &lambdas.get_untracked(),
            &windows.get_untracked(),
            &slips.get_untracked(),
            (
                &road_name.get_untracked(),
                &road_coefficient.get_untracked(),
                &road_values.get_untracked(),
            ),
        )
        .and_then(|grid| {
            let base = config.get_untracked();
            let cells = grid.cells(&base)?;
            let configs = cells
                .iter()
                .map(|c| roadid_tune::configure(&base, &grid, c))
                .collect::<Result<Vec<_>, _>>()?;
            let objective = Objective::parse(&objective.get_untracked())?;
            let logs = generated.try_update_value(|g| {
                chosen_logs(
                    log.get_untracked(),
                    use_open.get_untracked(),
                    &files.get_untracked(),
                    &scenarios.get_untracked(),
                    g,
                )
            });
            let logs = logs.unwrap_or(Ok(Vec::new()))?;
            Ok((cells, configs, objective, logs, grid))
        });
        let (cells, configs, objective, logs, grid) = match planned {
            Ok(p) => p,
            Err(e) => return error.set(Some(e)),
        };
        swept_grid.set_value(grid);
        error.set(None);
        let names = logs.iter().map(|l| l.source.clone()).collect();
        state.set(Some(SweepState::new(names, cells, objective)));
        running.set(true);
        started.set_value(js_sys::Date::now());
        pending.update_value(Vec::clear);
        let total = configs.len() * logs.len();
        let done: crate::pool::CellDone = Rc::new(move |k, l, result: Result<Figures, String>| {
            match result {
                Ok(figures) => pending.update_value(|p| p.push((k, l, figures))),
                Err(e) => {
                    // One failed job stops the sweep: the rest would be incomplete rows.
                    analyser.with_value(Analyser::cancel_sweep);
                    flush();
                    let log =
                        state.with_untracked(|s| s.as_ref().and_then(|s| s.logs.get(l).cloned()));
                    let log = log.unwrap_or_default();
                    error.set(Some(format!("sweep stopped: cell {k} on {log}: {e}")));
                    running.set(false);
                    return;
                }
            }
            let answered = pending.with_value(Vec::len)
                + state.with_untracked(|s| s.as_ref().map_or(0, |s| s.jobs_done));
            if answered >= total {
                flush();
            } else if !flush_due.get_value() {
                // The page redraws the results a few times a second, not once per
                // answer: its main thread shares the cores with the workers.
                flush_due.set_value(true);
                set_timeout(flush, FLUSH_INTERVAL);
            }
        });
        analyser.with_value(|a| a.sweep(logs, configs, done));
    };
    let cancel = move |_| {
        analyser.with_value(Analyser::cancel_sweep);
        flush();
        running.set(false);
    };
    let progress = move || {
        let elapsed_s = (js_sys::Date::now() - started.get_value()) / 1000.0;
        let running = running.get();
        state.with(|s| {
            s.as_ref()
                .map_or(String::new(), |s| progress_text(s, elapsed_s, running))
        })
    };
    // Apply: the row's values onto the working set, as the sweep configured the cell
    // (a road renamed since is an error, not a silent miss).
    let apply = Callback::new(move |cell: Cell| {
        let applied = swept_grid
            .with_value(|grid| roadid_tune::configure(&config.get_untracked(), grid, &cell));
        match applied {
            Ok(c) => config.set(c),
            Err(e) => error.set(Some(format!("Apply: {e}"))),
        }
    });
    let text_field = move |id: &'static str, label: &'static str, value: RwSignal<String>| {
        view! {
            <label for=id>{label}</label>
            <input id=id type="text" prop:value=move || value.get()
                on:change=move |ev| value.set(event_target_value(&ev)) />
        }
    };
    let toggle = move |name: String, on: bool| {
        scenarios.update(|s| {
            s.retain(|n| *n != name);
            if on {
                s.push(name);
            }
        })
    };
    let add_files = move |ev: leptos::ev::Event| {
        let input: web_sys::HtmlInputElement = event_target(&ev);
        let Some(list) = input.files() else {
            return;
        };
        for file in (0..list.length()).filter_map(|i| list.get(i)) {
            let name = file.name();
            crate::app::read_log_file(file, error, move |buffer| {
                let file_name = name.clone();
                let added: crate::pool::ParseDone = Box::new(move |parsed| {
                    let loaded = parsed
                        .and_then(|(p, sha)| {
                            crate::state::open_parsed(&file_name, p, sha, &config.get_untracked())
                        })
                        .and_then(|l| roadid_tune::check_truth(&l.scored()).map(|()| l));
                    match loaded {
                        Ok(l) => files.update(|f| f.push((Arc::new(l), true))),
                        Err(e) => error.set(Some(e)),
                    }
                });
                analyser.with_value(|a| a.parse(&name, buffer, added));
            });
        }
        // The same file can be chosen again.
        input.set_value("");
    };
    let file_checks = move || {
        files.with(|f| {
            f.iter()
                .enumerate()
                .map(|(i, (l, on))| {
                    let id = format!("sweep-file-{i}");
                    let label = format!("file {}", l.source);
                    let toggle = move |ev| files.update(|f| f[i].1 = event_target_checked(&ev));
                    view! {
                        <label><input type="checkbox" id=id prop:checked=*on on:change=toggle />{label}</label>
                    }
                })
                .collect_view()
        })
    };
    let save_csv = move |_| {
        let csv = state.with_untracked(|s| s.as_ref().map(SweepState::to_csv));
        if let Some(csv) = csv {
            if let Err(e) = crate::editors::download("roadid-sweep.csv", &csv, "text/csv") {
                error.set(Some(e));
            }
        }
    };
    let open_label = move || {
        log.with(|l| {
            l.as_ref().map_or("the open log".to_string(), |l| {
                format!("the open log ({})", l.source)
            })
        })
    };
    view! {
        <fieldset id="tuning">
            <legend>"Tuning: sweep against the logs' truth"</legend>
            <div class="grid-fields">
            {text_field("sweep-lambda", "λ values (list, or from:to:step)", lambdas)}
            {text_field("sweep-window", "T values [s]", windows)}
            {text_field("sweep-slip", "minimum slip values", slips)}
            <label for="sweep-objective">"objective (lower is better)"</label>
            <select id="sweep-objective" on:change=move |ev| objective.set(event_target_value(&ev))>
                {Objective::NAMES.iter().map(|n| view! {
                    <option value=*n selected=*n == "weighted">{*n}</option>
                }).collect_view()}
            </select>
            <label for="sweep-road">"road coefficient of"</label>
            <select id="sweep-road" on:change=move |ev| road_name.set(event_target_value(&ev))>
                <option value="" selected=move || road_name.with(String::is_empty)>"(none)"</option>
                {move || config.with(|c| c.roads.iter().map(|r| {
                    let name = r.name.clone();
                    let selected = { let name = name.clone(); move || road_name.with(|n| *n == name) };
                    view! { <option value=name.clone() selected=selected>{name.clone()}</option> }
                }).collect_view())}
            </select>
            <label for="sweep-coefficient">"its coefficient"</label>
            <select id="sweep-coefficient"
                on:change=move |ev| road_coefficient.set(event_target_value(&ev))>
                {["c1", "c2", "c3"].map(|c| view! { <option value=c>{c}</option> }).into_iter().collect_view()}
            </select>
            {text_field("sweep-road-values", "its values (empty: not swept)", road_values)}
            </div>
            <p class="hint">"weighted = wrong-road share + 2·|μmax error| median + latency [s] + 0.1·false switches per minute"</p>
            <fieldset id="sweep-logs" class="checks">
                <legend>"logs with truth"</legend>
                <label><input type="checkbox" id="sweep-log-open" prop:checked=move || use_open.get()
                    on:change=move |ev| use_open.set(event_target_checked(&ev)) />{open_label}</label>
                {file_checks}
                <label for="sweep-files">"add log files (CSV, MF4)"</label>
                <input type="file" id="sweep-files" multiple accept=".csv,.mf4,.mdf,.MF4,text/csv" on:change=add_files />
                {roadid_sim::scenarios().into_iter().map(|s| {
                    let name = s.name.to_string();
                    let id = format!("sweep-log-{name}");
                    let label = format!("scenario {name}");
                    view! {
                        <label title=s.description><input type="checkbox" id=id
                            on:change=move |ev| toggle(name.clone(), event_target_checked(&ev)) />{label}</label>
                    }
                }).collect_view()}
            </fieldset>
            <div class="buttons">
                <button type="button" id="sweep-run" disabled=move || running.get() on:click=run>"Run sweep"</button>
                <button type="button" id="sweep-cancel" disabled=move || !running.get() on:click=cancel>"Cancel"</button>
                <button type="button" id="sweep-csv" on:click=save_csv
                    disabled=move || state.with(|s| s.as_ref().is_none_or(|s| s.rows.is_empty()))>"Save results (CSV)"</button>
                <span id="sweep-progress" aria-live="polite">{progress}</span>
            </div>
            <SweepResults state=state apply=apply />
        </fieldset>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            grid_of("0.95", "0.2", "0.03", ("snow", "c2", "9, x")).unwrap_err(),
            "snow c2 values: `x` is not a number"
        );
    }

    #[test]
    fn lists_and_their_errors() {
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
