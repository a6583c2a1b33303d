//! The tuning panel: a sweep of λ, T and the minimum slip over the open log, scored
//! against its truth in the Web Workers, with progress, cancel, a sortable table and
//! "Apply". The cells and their scores are `roadid-tune`'s, as `roadid sweep` computes them.

use std::rc::Rc;
use std::sync::Arc;

use leptos::prelude::*;
use roadid_core::Config;
use roadid_tune::{Cell, Figures, Grid, Objective, Values};

use crate::pool::Analyser;
use crate::state::LoadedLog;

/// A comma- or space-separated list of numbers, or a message naming the field.
pub fn parse_list(label: &str, text: &str) -> Result<Vec<f64>, String> {
    let values: Vec<f64> = text
        .split([',', ' ', ';'])
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("{label}: `{t}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    if values.is_empty() {
        return Err(format!("{label}: give at least one value"));
    }
    Ok(values)
}

/// The grid of the three lists.
pub fn grid_of(lambdas: &str, windows: &str, slips: &str) -> Result<Grid, String> {
    Ok(Grid {
        forgetting_factor: Some(Values::List(parse_list("λ values", lambdas)?)),
        window_s: Some(Values::List(parse_list("T values", windows)?)),
        min_slip: Some(Values::List(parse_list("minimum slip values", slips)?)),
        road: None,
    })
}

#[derive(Clone)]
struct Scored {
    index: usize,
    cell: Cell,
    figures: Figures,
    score: f64,
}

/// A column the table sorts by: its header and a row's value.
type Column = (&'static str, fn(&Scored) -> f64);

const COLUMNS: [Column; 8] = [
    ("score", |r| r.score),
    ("λ", |r| r.cell.forgetting_factor),
    ("T [s]", |r| r.cell.window_s),
    ("min. slip", |r| r.cell.min_slip),
    ("correct road", |r| r.figures.correct_road_share),
    ("|μmax error| median", |r| r.figures.mu_max_error_median),
    ("latency [s]", |r| r.figures.latency_s),
    ("false switches /min", |r| r.figures.false_switches_per_min),
];

fn show(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".into()
    }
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
    let rows: RwSignal<Vec<Scored>> = RwSignal::new(Vec::new());
    let total = RwSignal::new(0usize);
    let started = StoredValue::new(0.0f64);
    let running = RwSignal::new(false);
    let sort = RwSignal::new(0usize);
    let run = move |_| {
        let Some(current) = log.get_untracked() else {
            return;
        };
        let base = config.get_untracked();
        let planned = grid_of(
            &lambdas.get_untracked(),
            &windows.get_untracked(),
            &slips.get_untracked(),
        )
        .and_then(|grid| {
            let cells = grid.cells(&base)?;
            let configs = cells
                .iter()
                .map(|c| roadid_tune::configure(&base, &grid, c))
                .collect::<Result<Vec<_>, _>>()?;
            let objective = Objective::parse(&objective.get_untracked())?;
            Ok((cells, configs, objective))
        });
        let (cells, configs, objective) = match planned {
            Ok(p) => p,
            Err(e) => return error.set(Some(e)),
        };
        if current.truth.is_empty() {
            return error.set(Some(format!(
                "{}: no truth (mu_max_true or road_true), so a sweep cannot score it; the simulator's scenarios have it",
                current.source
            )));
        }
        error.set(None);
        rows.set(Vec::new());
        total.set(cells.len());
        running.set(true);
        started.set_value(js_sys::Date::now());
        let done: crate::pool::CellDone = Rc::new(move |k, result: Result<Figures, String>| {
            match result {
                Ok(figures) => rows.update(|r| {
                    r.push(Scored {
                        index: k,
                        cell: cells[k].clone(),
                        figures,
                        score: objective.score(&figures),
                    })
                }),
                Err(e) => error.set(Some(format!("sweep, cell {k}: {e}"))),
            }
            if rows.with_untracked(Vec::len) >= total.get_untracked() {
                running.set(false);
            }
        });
        analyser.with_value(|a| a.sweep(current, configs, done));
    };
    let cancel = move |_| {
        analyser.with_value(Analyser::cancel_sweep);
        running.set(false);
    };
    let progress = move || {
        let (n, of) = (rows.with(Vec::len), total.get());
        if of == 0 {
            return String::new();
        }
        let elapsed_s = (js_sys::Date::now() - started.get_value()) / 1000.0;
        let left = if n > 0 {
            elapsed_s / n as f64 * (of - n) as f64
        } else {
            f64::NAN
        };
        match (running.get(), n == of) {
            (_, true) => format!("{n} / {of} cells in {elapsed_s:.1} s"),
            (true, false) => format!("{n} / {of} cells · about {} s left", show(left, 0)),
            (false, false) => format!("{n} / {of} cells · cancelled"),
        }
    };
    let apply = move |cell: Cell| {
        config.update(|c| {
            c.estimator.forgetting_factor = cell.forgetting_factor;
            c.estimator.window_s = cell.window_s;
            c.estimator.min_slip = cell.min_slip;
        });
    };
    let sorted = move || {
        let mut r = rows.get();
        let key = COLUMNS[sort.get().min(COLUMNS.len() - 1)].1;
        r.sort_by(|a, b| key(a).total_cmp(&key(b)).then(a.index.cmp(&b.index)));
        r
    };
    let text_field = move |id: &'static str, label: &'static str, value: RwSignal<String>| {
        view! {
            <label for=id>{label}</label>
            <input id=id type="text" prop:value=move || value.get()
                on:change=move |ev| value.set(event_target_value(&ev)) />
        }
    };
    view! {
        <fieldset id="tuning">
            <legend>"Tuning: sweep against the log's truth"</legend>
            {text_field("sweep-lambda", "λ values", lambdas)}
            {text_field("sweep-window", "T values [s]", windows)}
            {text_field("sweep-slip", "minimum slip values", slips)}
            <label for="sweep-objective">"objective (lower is better)"</label>
            <select id="sweep-objective" on:change=move |ev| objective.set(event_target_value(&ev))>
                {Objective::NAMES.iter().map(|n| view! {
                    <option value=*n selected=*n == "weighted">{*n}</option>
                }).collect_view()}
            </select>
            <p class="hint">"weighted = wrong-road share + 2·|μmax error| median + latency [s] + 0.1·false switches per minute"</p>
            <div class="buttons">
                <button type="button" id="sweep-run" disabled=move || running.get() on:click=run>"Run sweep"</button>
                <button type="button" id="sweep-cancel" disabled=move || !running.get() on:click=cancel>"Cancel"</button>
                <span id="sweep-progress" aria-live="polite">{progress}</span>
            </div>
            <table id="sweep-results" class="summary" hidden=move || rows.with(Vec::is_empty)>
                <thead><tr>
                    {COLUMNS.iter().enumerate().map(|(i, (name, _))| view! {
                        <th scope="col"><button type="button" class="sort" on:click=move |_| sort.set(i)
                            aria-pressed=move || (sort.get() == i).to_string()>{*name}</button></th>
                    }).collect_view()}
                    <th scope="col"></th>
                </tr></thead>
                <tbody>
                    {move || sorted().into_iter().map(|r| {
                        let cell = r.cell.clone();
                        let f = r.figures;
                        view! {
                            <tr data-cell=r.index.to_string() data-score=format!("{:?}", r.score)>
                                <td>{show(r.score, 4)}</td>
                                <td>{r.cell.forgetting_factor.to_string()}</td>
                                <td>{r.cell.window_s.to_string()}</td>
                                <td>{r.cell.min_slip.to_string()}</td>
                                <td>{show(100.0 * f.correct_road_share, 1)}" %"</td>
                                <td>{show(f.mu_max_error_median, 4)}</td>
                                <td>{show(f.latency_s, 3)}</td>
                                <td>{show(f.false_switches_per_min, 1)}</td>
                                <td><button type="button" class="apply" on:click=move |_| apply(cell.clone())>"Apply"</button></td>
                            </tr>
                        }
                    }).collect_view()}
                </tbody>
            </table>
        </fieldset>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let grid = grid_of("0.9, 0.95", "0.2", "0.02 0.03").unwrap();
        assert_eq!(grid.cells(&Config::default()).unwrap().len(), 4);
    }
}
