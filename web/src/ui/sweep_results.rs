//! A sweep's results: a sortable table (the mean over the logs, the worst log and each
//! log's score, the Pareto mark, "Apply"), a heat map over two swept parameters with the
//! others at the best cell's values, and the Pareto front of accuracy against latency.
//! The heat map and the front are `roadid-tune`'s; the plot is `roadid-report`'s, on a
//! canvas here as the identification plot is.

use leptos::prelude::*;
use plotters::prelude::*;
use roadid_report::format::fixed;
use roadid_tune::{heat_map, Cell, HeatMap, Param};

use crate::browser::canvas::Canvas;
use crate::domain::sweep::{
    column_value, front_of, swept, worst, Front, SweepRow, SweepState, AFTER_SLIP, COLUMNS, ROAD,
    WORST,
};

#[component]
pub fn SweepResults(
    state: RwSignal<Option<SweepState>, LocalStorage>,
    apply: Callback<Cell>,
) -> impl IntoView {
    let sort = RwSignal::new((0usize, false));
    let front = Memo::new(move |_| {
        state.with(|s| s.as_ref().map_or(Front::default(), |s| front_of(&s.rows)))
    });
    let empty = move || state.with(|s| s.as_ref().is_none_or(|s| s.rows.is_empty()));
    view! {
        <div id="sweep-output" hidden=empty>
            <div class="scroll">
            <table id="sweep-results" class="summary">
                <caption>"Sweep: one row per cell, the mean over the logs (click a header to sort)"</caption>
                <thead><tr>
                    <SweepHeaders state=state sort=sort />
                    <th scope="col" title="on the Pareto front of accuracy against latency">"Pareto"</th>
                    <th scope="col"></th>
                </tr></thead>
                <tbody>
                    <SweepRows state=state sort=sort front=front apply=apply />
                </tbody>
            </table>
            </div>
            <HeatMapView state=state />
            <ParetoPlot state=state front=front />
        </div>
    }
}

/// The logs' names when there are several (a column each), else none.
fn per_log_names(state: RwSignal<Option<SweepState>, LocalStorage>) -> Vec<String> {
    let logs = state.with(|s| s.as_ref().map_or(Vec::new(), |s| s.logs.clone()));
    if logs.len() > 1 {
        logs
    } else {
        Vec::new()
    }
}

fn road_swept(state: RwSignal<Option<SweepState>, LocalStorage>) -> bool {
    state.with(|s| {
        s.as_ref()
            .is_some_and(|s| s.cells.iter().any(|c| c.road_value.is_some()))
    })
}

/// The sortable headers: the fixed columns (and the road coefficient's, when one is
/// swept), then the worst log's and each log's score.
#[component]
fn SweepHeaders(
    state: RwSignal<Option<SweepState>, LocalStorage>,
    sort: RwSignal<(usize, bool)>,
) -> impl IntoView {
    let header = move |i: usize, name: String| {
        let pressed = move || {
            let (c, d) = sort.get();
            match (c == i, d) {
                (false, _) => "false",
                (true, false) => "true",
                (true, true) => "mixed",
            }
        };
        let click = move |_| sort.update(|(c, d)| (*c, *d) = (i, *c == i && !*d));
        view! {
            <th scope="col"><button type="button" class="sort" on:click=click aria-pressed=pressed
                title="sort; again to reverse">{name}</button></th>
        }
    };
    move || {
        let per_log = per_log_names(state);
        let road = road_swept(state).then(|| (ROAD, "road coefficient".to_string()));
        let columns = COLUMNS
            .iter()
            .enumerate()
            .map(|(i, (n, _))| (i, n.to_string()));
        let (first, rest): (Vec<_>, Vec<_>) = columns.partition(|(i, _)| *i <= AFTER_SLIP);
        let columns = first.into_iter().chain(road).chain(rest);
        let worst = (!per_log.is_empty()).then(|| (WORST, "worst log".to_string()));
        let each = per_log
            .into_iter()
            .enumerate()
            .map(|(l, n)| (WORST + 1 + l, format!("score: {n}")));
        columns
            .chain(worst)
            .chain(each)
            .map(|(i, n)| header(i, n))
            .collect_view()
    }
}

/// The rows in `sort`'s order (`(column, descending)`), ties in grid order.
fn sorted_rows(
    state: RwSignal<Option<SweepState>, LocalStorage>,
    sort: (usize, bool),
) -> Vec<SweepRow> {
    let mut rows = state.with(|s| s.as_ref().map_or(Vec::new(), |s| s.rows.clone()));
    let (column, descending) = sort;
    rows.sort_by(|a, b| {
        let order = column_value(a, column).total_cmp(&column_value(b, column));
        let order = if descending { order.reverse() } else { order };
        order.then(a.index.cmp(&b.index))
    });
    rows
}

#[component]
fn SweepRows(
    state: RwSignal<Option<SweepState>, LocalStorage>,
    sort: RwSignal<(usize, bool)>,
    front: Memo<Front>,
    apply: Callback<Cell>,
) -> impl IntoView {
    move || {
        let on_front = front.with(|f| f.cells.clone());
        let many = !per_log_names(state).is_empty();
        let road = road_swept(state);
        sorted_rows(state, sort.get())
            .into_iter()
            .map(|r| {
                let pareto = on_front.contains(&r.index);
                sweep_row(r, pareto, many, road, apply)
            })
            .collect_view()
    }
}

/// One cell's row; `many`: with the worst and each log's score; `road`: with the road
/// coefficient's value.
fn sweep_row(
    r: SweepRow,
    pareto: bool,
    many: bool,
    road: bool,
    apply: Callback<Cell>,
) -> impl IntoView {
    let cell = r.cell.clone();
    let f = r.figures;
    let per_log = many.then(|| {
        let worst = view! { <td class="worst">{fixed(Some(worst(&r)), 4)}</td> };
        let each = r.log_scores.iter().map(|s| view! { <td class="log-score" data-score=format!("{s:?}")>{fixed(Some(*s), 4)}</td> }).collect_view();
        (worst, each)
    });
    view! {
        <tr data-cell=r.index.to_string() data-score=format!("{:?}", r.score)
            data-pareto=pareto.to_string()>
            <td>{fixed(Some(r.score), 4)}</td>
            <td>{r.cell.forgetting_factor.to_string()}</td>
            <td>{r.cell.window_s.to_string()}</td>
            <td>{r.cell.min_slip.to_string()}</td>
            {road.then(|| view! { <td class="road-value">{r.cell.road_value.map_or("–".into(), |v| v.to_string())}</td> })}
            <td>{fixed(Some(100.0 * f.correct_road_share), 1)}" %"</td>
            <td>{fixed(Some(f.mu_max_error_median), 4)}</td>
            <td>{fixed(Some(f.latency_s), 3)}</td>
            <td>{fixed(Some(f.false_switches_per_min), 1)}</td>
            {per_log}
            <td>{if pareto { "●" } else { "" }}</td>
            <td><button type="button" class="apply" on:click=move |_| apply.run(cell.clone())>"Apply"</button></td>
        </tr>
    }
}

/// The heat map's cell colour: viridis, the best (lowest) score brightest; and a text
/// colour that reads on it.
fn colours(score: f64, lo: f64, hi: f64) -> (String, &'static str) {
    if !score.is_finite() {
        return ("transparent".into(), "inherit");
    }
    let h = if hi > lo {
        (hi - score) / (hi - lo)
    } else {
        1.0
    };
    let c: RGBColor = ViridisRGB::get_color(h as f32);
    let luminance = 0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2);
    let text = if luminance > 120.0 { "#000" } else { "#fff" };
    (format!("rgb({}, {}, {})", c.0, c.1, c.2), text)
}

fn param_select(
    id: &'static str,
    label: &'static str,
    choices: Signal<Vec<Param>>,
    value: RwSignal<Option<Param>>,
    shown: Signal<Option<Param>>,
) -> impl IntoView {
    let change = move |ev| {
        let name = event_target_value(&ev);
        value.set(Param::ALL.into_iter().find(|p| p.name() == name));
    };
    view! {
        <label for=id>{label}</label>
        <select id=id on:change=change>
            {move || choices.get().into_iter().map(|p| view! {
                <option value=p.name() selected=move || shown.get() == Some(p)>{p.label()}</option>
            }).collect_view()}
        </select>
    }
}

#[component]
fn HeatMapView(state: RwSignal<Option<SweepState>, LocalStorage>) -> impl IntoView {
    let x_choice: RwSignal<Option<Param>> = RwSignal::new(None);
    let y_choice: RwSignal<Option<Param>> = RwSignal::new(None);
    let choices =
        Signal::derive(move || state.with(|s| s.as_ref().map_or(Vec::new(), |s| swept(&s.cells))));
    // A choice holds while that parameter is swept; otherwise the first two swept.
    let axis = move |choice: RwSignal<Option<Param>>, fallback: usize, other: Option<Param>| {
        let c = choices.get();
        choice
            .get()
            .filter(|p| c.contains(p) && Some(*p) != other)
            .or_else(|| {
                c.iter()
                    .copied()
                    .filter(|p| Some(*p) != other)
                    .nth(fallback.min(c.len().saturating_sub(1)))
            })
    };
    let x = Signal::derive(move || axis(x_choice, 0, None));
    let y = Signal::derive(move || axis(y_choice, 0, x.get()));
    let map = Memo::new(move |_| {
        let (Some(x), Some(y)) = (x.get(), y.get()) else {
            return None;
        };
        state.with(|s| {
            let s = s.as_ref()?;
            // In grid order, so that a tie for the best goes to the lowest cell, as the
            // Pareto plot's ring does, whatever order the workers answered in.
            let mut rows: Vec<&SweepRow> = s.rows.iter().collect();
            rows.sort_by_key(|r| r.index);
            let results: Vec<(Cell, f64)> =
                rows.iter().map(|r| (r.cell.clone(), r.score)).collect();
            heat_map(&results, x, y)
        })
    });
    let y_choices = Signal::derive(move || {
        choices
            .get()
            .into_iter()
            .filter(|p| Some(*p) != x.get())
            .collect()
    });
    view! {
        <div id="sweep-heatmap-panel">
            <p class="hint" hidden=move || choices.with(|c| c.len() >= 2)>
                "Sweep two parameters or more for a heat map."
            </p>
            <div hidden=move || choices.with(|c| c.len() < 2)>
                {param_select("heatmap-x", "heat map across", choices, x_choice, x)}
                {param_select("heatmap-y", "down", y_choices, y_choice, y)}
            </div>
            {move || map.get().map(heat_table)}
        </div>
    }
}

fn heat_table(map: HeatMap) -> impl IntoView {
    let finite = map
        .scores
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let held: Vec<String> = map
        .fixed
        .iter()
        .filter_map(|(p, v)| v.map(|v| format!("{} = {v}", p.label())))
        .collect();
    let caption = if held.is_empty() {
        "Score (brighter is better)".to_string()
    } else {
        format!(
            "Score (brighter is better), with {} as in the best cell",
            held.join(", ")
        )
    };
    let corner = format!("{} ↓ / {} →", map.y.label(), map.x.label());
    let xs = map.xs.clone();
    view! {
        <table id="sweep-heatmap" class="heatmap" data-x=map.x.name() data-y=map.y.name()>
            <caption>{caption}</caption>
            <thead><tr>
                <th scope="col">{corner}</th>
                {xs.iter().map(|v| view! { <th scope="col">{v.to_string()}</th> }).collect_view()}
            </tr></thead>
            <tbody>
                {map.ys.iter().zip(&map.scores).map(|(y, row)| view! {
                    <tr>
                        <th scope="row">{y.to_string()}</th>
                        {row.iter().map(|s| {
                            let (background, text) = colours(*s, lo, hi);
                            let best = s.is_finite() && *s == lo;
                            view! {
                                <td data-score=format!("{s:?}") class:best=best
                                    style=format!("background: {background}; color: {text}")>{fixed(Some(*s), 3)}</td>
                            }
                        }).collect_view()}
                    </tr>
                }).collect_view()}
            </tbody>
        </table>
    }
}

#[component]
fn ParetoPlot(
    state: RwSignal<Option<SweepState>, LocalStorage>,
    front: Memo<Front>,
) -> impl IntoView {
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    Effect::new(move |_| {
        let Some(element) = canvas.get() else {
            return;
        };
        state.with(|s| {
            let Some(s) = s.as_ref().filter(|s| !s.rows.is_empty()) else {
                return;
            };
            let Front {
                points,
                rows: on_front,
                ..
            } = front.get();
            let best = (0..s.rows.len())
                .filter(|&i| s.rows[i].score.is_finite())
                .min_by(|&a, &b| {
                    s.rows[a]
                        .score
                        .total_cmp(&s.rows[b].score)
                        .then(s.rows[a].index.cmp(&s.rows[b].index))
                });
            let has_roads = s
                .rows
                .iter()
                .any(|r| r.figures.correct_road_share.is_finite());
            let x_label = if has_roads {
                "wrong-road share"
            } else {
                "|μmax error| median"
            };
            let Some(backend) = Canvas::new(element.clone()) else {
                return;
            };
            let root = backend.into_drawing_area();
            let drawn = roadid_report::pareto::draw_pareto(
                &root,
                &points,
                &on_front,
                best,
                (x_label, "latency after a road change [s]"),
            );
            let (key, value) = match drawn {
                Ok(()) => ("data-front", on_front.len().to_string()),
                Err(e) => ("data-error", e.to_string()),
            };
            element.set_attribute(key, &value).ok();
        });
    });
    view! {
        <figure>
            <canvas id="sweep-pareto" node_ref=canvas width="520" height="340"
                aria-label="Pareto front of accuracy against latency: the settings that no other beats in both; the table's Pareto column lists them"></canvas>
            <figcaption>"Accuracy against latency, both lower is better: the settings no other one beats in both (●), and the best score (ringed)."</figcaption>
        </figure>
    }
}
