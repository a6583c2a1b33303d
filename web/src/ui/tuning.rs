//! The tuning panel: a sweep of λ, T and the minimum slip (and optionally one road
//! coefficient) over one or more logs with truth (the open log, files, simulator
//! scenarios), scored in the Web Workers, with progress, time left and Cancel. The grid
//! and the answers are [`crate::domain::sweep`]'s; the results are shown by
//! [`crate::ui::sweep_results`].

use std::rc::Rc;
use std::sync::Arc;
use std::time::Duration;

use leptos::prelude::*;
use roadid_core::Config;
use roadid_tune::{Cell, Figures, Grid, Objective};

use crate::browser::{download, files};
use crate::domain::log::{open_parsed, LoadedLog};
use crate::domain::sweep::{chosen_logs, grid_of, progress_text, SweepState};
use crate::error::WebError;
use crate::ui::sweep_results::SweepResults;
use crate::ui::workbench::{use_workbench, Workbench};
use crate::workers::pool::{Analyser, CellDone, ParseDone};

/// How often a running sweep's results are redrawn.
const FLUSH_INTERVAL: Duration = Duration::from_millis(250);

/// A sweep's plan: its cells, their configurations, the objective, the logs and the grid.
type Plan = (Vec<Cell>, Vec<Config>, Objective, Vec<Arc<LoadedLog>>, Grid);

/// The panel's state: the grid as typed, the logs chosen, and the sweep in flight.
#[derive(Clone, Copy)]
struct Tuning {
    workbench: Workbench,
    lambdas: RwSignal<String>,
    windows: RwSignal<String>,
    slips: RwSignal<String>,
    objective: RwSignal<String>,
    road_name: RwSignal<String>,
    road_coefficient: RwSignal<String>,
    road_values: RwSignal<String>,
    use_open: RwSignal<bool>,
    scenarios: RwSignal<Vec<String>>,
    /// The engineer's own logs for the sweep, each with whether it is chosen.
    files: RwSignal<Vec<(Arc<LoadedLog>, bool)>, LocalStorage>,
    /// Scenarios generated for a sweep, kept for the next.
    generated: StoredValue<Vec<(String, Arc<LoadedLog>)>, LocalStorage>,
    /// The grid of the last sweep started, for Apply.
    swept_grid: StoredValue<Grid>,
    state: RwSignal<Option<SweepState>, LocalStorage>,
    started: StoredValue<f64>,
    running: RwSignal<bool>,
    /// Answers not yet shown, and whether a redraw is due.
    pending: StoredValue<Vec<(usize, usize, Figures)>>,
    flush_due: StoredValue<bool>,
}

impl Tuning {
    fn new(workbench: Workbench) -> Tuning {
        let text = |t: &str| RwSignal::new(t.to_string());
        Tuning {
            workbench,
            lambdas: text("0.9, 0.95, 0.98"),
            windows: text("0.1, 0.2, 0.3"),
            slips: text("0.02, 0.03"),
            objective: text("weighted"),
            road_name: text(""),
            road_coefficient: text("c1"),
            road_values: text(""),
            use_open: RwSignal::new(true),
            scenarios: RwSignal::new(Vec::new()),
            files: RwSignal::new_local(Vec::new()),
            generated: StoredValue::new_local(Vec::new()),
            swept_grid: StoredValue::new(Grid::default()),
            state: RwSignal::new_local(None),
            started: StoredValue::new(0.0),
            running: RwSignal::new(false),
            pending: StoredValue::new(Vec::new()),
            flush_due: StoredValue::new(false),
        }
    }

    /// The answers that came in, into the results.
    fn flush(self) {
        self.flush_due.set_value(false);
        let answers = self
            .pending
            .try_update_value(std::mem::take)
            .unwrap_or_default();
        if answers.is_empty() {
            return;
        }
        self.state.update(|s| {
            if let Some(s) = s {
                for (k, l, figures) in answers {
                    s.record(k, l, figures);
                }
            }
        });
        if self
            .state
            .with_untracked(|s| s.as_ref().is_some_and(SweepState::is_complete))
        {
            self.running.set(false);
        }
    }

    /// The grid typed in, its cells and their configurations, and the chosen logs.
    fn plan(self) -> Result<Plan, WebError> {
        let text = |s: RwSignal<String>| s.get_untracked();
        let (name, coefficient, values) = (
            text(self.road_name),
            text(self.road_coefficient),
            text(self.road_values),
        );
        let road = (name.as_str(), coefficient.as_str(), values.as_str());
        let (l, w, s) = (text(self.lambdas), text(self.windows), text(self.slips));
        let grid = grid_of(&l, &w, &s, road)?;
        let base = self.workbench.config.get_untracked();
        let cells = grid.cells(&base)?;
        let configs = (cells.iter())
            .map(|c| roadid_tune::configure(&base, &grid, c))
            .collect::<Result<Vec<_>, _>>()?;
        let objective = Objective::parse(&self.objective.get_untracked())?;
        let logs = self.generated.try_update_value(|g| {
            let open = self.workbench.log.get_untracked();
            let (use_open, files) = (self.use_open.get_untracked(), self.files.get_untracked());
            chosen_logs(open, use_open, &files, &self.scenarios.get_untracked(), g)
        });
        let logs = logs.unwrap_or(Ok(Vec::new()))?;
        Ok((cells, configs, objective, logs, grid))
    }

    fn run(self) {
        let (cells, configs, objective, logs, grid) = match self.plan() {
            Ok(p) => p,
            Err(e) => return self.workbench.fail(e),
        };
        self.swept_grid.set_value(grid);
        self.workbench.clear_error();
        let names = logs.iter().map(|l| l.source.clone()).collect();
        self.state
            .set(Some(SweepState::new(names, cells, objective)));
        self.running.set(true);
        self.started.set_value(js_sys::Date::now());
        self.pending.update_value(Vec::clear);
        let total = configs.len() * logs.len();
        let done: CellDone = Rc::new(move |k, l, result| self.answer(total, k, l, result));
        self.workbench
            .analyser
            .with_value(|a| a.sweep(logs, configs, done));
    }

    /// A (cell, log) pair's answer; one failed job stops the sweep, as the rest would be
    /// incomplete rows.
    fn answer(self, total: usize, k: usize, l: usize, result: Result<Figures, WebError>) {
        match result {
            Ok(figures) => self.pending.update_value(|p| p.push((k, l, figures))),
            Err(error) => {
                self.cancel();
                let log = self
                    .state
                    .with_untracked(|s| s.as_ref().and_then(|s| s.logs.get(l).cloned()));
                let log = log.unwrap_or_default();
                let error = Box::new(error);
                return self.workbench.fail(WebError::SweepStopped {
                    cell: k,
                    log,
                    error,
                });
            }
        }
        let answered = self.pending.with_value(Vec::len)
            + self
                .state
                .with_untracked(|s| s.as_ref().map_or(0, |s| s.jobs_done));
        if answered >= total {
            self.flush();
        } else if !self.flush_due.get_value() {
            // The page redraws the results a few times a second, not once per answer: its
            // main thread shares the cores with the workers.
            self.flush_due.set_value(true);
            set_timeout(move || self.flush(), FLUSH_INTERVAL);
        }
    }

    fn cancel(self) {
        self.workbench.analyser.with_value(Analyser::cancel_sweep);
        self.flush();
        self.running.set(false);
    }

    fn progress(self) -> String {
        let elapsed_s = (js_sys::Date::now() - self.started.get_value()) / 1000.0;
        let running = self.running.get();
        self.state.with(|s| {
            s.as_ref()
                .map_or(String::new(), |s| progress_text(s, elapsed_s, running))
        })
    }

    /// Apply: the row's values onto the working set, as the sweep configured the cell (a
    /// road renamed since is an error, not a silent miss).
    fn apply(self, cell: Cell) {
        let config = self.workbench.config.get_untracked();
        let applied =
            (self.swept_grid).with_value(|grid| roadid_tune::configure(&config, grid, &cell));
        self.workbench
            .apply(applied.map_err(|e| WebError::Apply(Box::new(e))));
    }

    /// The files chosen in the file input, parsed and added to the sweep's logs if they
    /// have truth.
    fn add_files(self, ev: leptos::ev::Event) {
        let input: web_sys::HtmlInputElement = event_target(&ev);
        let Some(list) = input.files() else {
            return;
        };
        for file in (0..list.length()).filter_map(|i| list.get(i)) {
            let name = file.name();
            let workbench = self.workbench;
            files::read_log_file(
                file,
                move |e| workbench.fail(e),
                move |buffer| {
                    let added = self.adder(name.clone());
                    let dbcs = workbench.dbcs.get_untracked();
                    workbench
                        .analyser
                        .with_value(|a| a.parse(&name, buffer, &dbcs, added));
                },
            );
        }
        // The same file can be chosen again.
        input.set_value("");
    }

    /// What becomes of a parsed sweep file: a log with truth is added, checked.
    fn adder(self, name: String) -> ParseDone {
        Box::new(move |parsed| {
            let config = self.workbench.config.get_untracked();
            let loaded = parsed
                .and_then(|(p, sha)| open_parsed(&name, p, sha, &config))
                .and_then(|l| Ok(roadid_tune::check_truth(&l.scored()).map(|()| l)?));
            match loaded {
                Ok(l) => self.files.update(|f| f.push((Arc::new(l), true))),
                Err(e) => self.workbench.fail(e),
            }
        })
    }

    fn save_csv(self) {
        let csv = self
            .state
            .with_untracked(|s| s.as_ref().map(SweepState::to_csv));
        if let Some(csv) = csv {
            if let Err(e) = download::download("sweep", "roadid-sweep.csv", &csv, "text/csv") {
                self.workbench.fail(e);
            }
        }
    }
}

#[component]
pub fn TuningPanel() -> impl IntoView {
    let tuning = Tuning::new(use_workbench());
    let (running, state) = (tuning.running, tuning.state);
    let no_rows = move || state.with(|s| s.as_ref().is_none_or(|s| s.rows.is_empty()));
    view! {
        <fieldset id="tuning">
            <legend>"Tuning: sweep against the logs' truth"</legend>
            {grid_fields(tuning)}
            <p class="hint">"weighted = wrong-road share + 2·|μmax error| median + latency [s] + 0.1·false switches per minute"</p>
            {sweep_logs(tuning)}
            <div class="buttons">
                <button type="button" id="sweep-run" disabled=move || running.get() on:click=move |_| tuning.run()>"Run sweep"</button>
                <button type="button" id="sweep-cancel" disabled=move || !running.get() on:click=move |_| tuning.cancel()>"Cancel"</button>
                <button type="button" id="sweep-csv" on:click=move |_| tuning.save_csv() disabled=no_rows>"Save results (CSV)"</button>
                <span id="sweep-progress" aria-live="polite">{move || tuning.progress()}</span>
            </div>
            <SweepResults state=state apply=Callback::new(move |cell| tuning.apply(cell)) />
        </fieldset>
    }
}

fn text_field(id: &'static str, label: &'static str, value: RwSignal<String>) -> impl IntoView {
    view! {
        <label for=id>{label}</label>
        <input id=id type="text" prop:value=move || value.get()
            on:change=move |ev| value.set(event_target_value(&ev)) />
    }
}

/// The grid: the three lists, the objective, and the road coefficient.
fn grid_fields(tuning: Tuning) -> impl IntoView {
    let (objective, road_name, config) =
        (tuning.objective, tuning.road_name, tuning.workbench.config);
    let objectives = Objective::NAMES.iter().map(|n| {
        view! { <option value=*n selected=*n == "weighted">{*n}</option> }
    });
    let roads = move || {
        config.with(|c| {
            let roads = c.roads.iter().map(|r| {
                let name = r.name.clone();
                let selected = {
                    let name = name.clone();
                    move || road_name.with(|n| *n == name)
                };
                view! { <option value=name.clone() selected=selected>{name.clone()}</option> }
            });
            roads.collect_view()
        })
    };
    let coefficients = ["c1", "c2", "c3"].map(|c| view! { <option value=c>{c}</option> });
    view! {
        <div class="grid-fields">
        {text_field("sweep-lambda", "λ values (list, or from:to:step)", tuning.lambdas)}
        {text_field("sweep-window", "T values [s]", tuning.windows)}
        {text_field("sweep-slip", "minimum slip values", tuning.slips)}
        <label for="sweep-objective">"objective (lower is better)"</label>
        <select id="sweep-objective" on:change=move |ev| objective.set(event_target_value(&ev))>
            {objectives.collect_view()}
        </select>
        <label for="sweep-road">"road coefficient of"</label>
        <select id="sweep-road" on:change=move |ev| road_name.set(event_target_value(&ev))>
            <option value="" selected=move || road_name.with(String::is_empty)>"(none)"</option>
            {roads}
        </select>
        <label for="sweep-coefficient">"its coefficient"</label>
        <select id="sweep-coefficient"
            on:change=move |ev| tuning.road_coefficient.set(event_target_value(&ev))>
            {coefficients.into_iter().collect_view()}
        </select>
        {text_field("sweep-road-values", "its values (empty: not swept)", tuning.road_values)}
        </div>
    }
}

/// The logs to sweep over: the open log, the engineer's files, the scenarios.
fn sweep_logs(tuning: Tuning) -> impl IntoView {
    let (files, use_open, log) = (tuning.files, tuning.use_open, tuning.workbench.log);
    let open_label = move || {
        log.with(|l| {
            l.as_ref().map_or("the open log".to_string(), |l| {
                format!("the open log ({})", l.source)
            })
        })
    };
    let file_checks = move || {
        files.with(|f| {
            let checks = f.iter().enumerate().map(|(i, (l, on))| {
                let id = format!("sweep-file-{i}");
                let label = format!("file {}", l.source);
                let toggle = move |ev| files.update(|f| f[i].1 = event_target_checked(&ev));
                view! {
                    <label><input type="checkbox" id=id prop:checked=*on on:change=toggle />{label}</label>
                }
            });
            checks.collect_view()
        })
    };
    view! {
        <fieldset id="sweep-logs" class="checks">
            <legend>"logs with truth"</legend>
            <label><input type="checkbox" id="sweep-log-open" prop:checked=move || use_open.get()
                on:change=move |ev| use_open.set(event_target_checked(&ev)) />{open_label}</label>
            {file_checks}
            <label for="sweep-files">"add log files (CSV, MF4)"</label>
            <input type="file" id="sweep-files" multiple accept=".csv,.mf4,.mdf,.MF4,text/csv"
                on:change=move |ev| tuning.add_files(ev) />
            {scenario_checks(tuning.scenarios)}
        </fieldset>
    }
}

fn scenario_checks(scenarios: RwSignal<Vec<String>>) -> impl IntoView {
    let toggle = move |name: String, on: bool| {
        scenarios.update(|s| {
            s.retain(|n| *n != name);
            if on {
                s.push(name);
            }
        })
    };
    let checks = roadid_sim::scenarios().into_iter().map(move |s| {
        let name = s.name.to_string();
        let id = format!("sweep-log-{name}");
        let label = format!("scenario {name}");
        view! {
            <label title=s.description><input type="checkbox" id=id
                on:change=move |ev| toggle(name.clone(), event_target_checked(&ev)) />{label}</label>
        }
    });
    checks.collect_view()
}
