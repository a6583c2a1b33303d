//! The workbench's components. They render and dispatch; the computing is in
//! [`crate::state`] and the core. State lives in three signals: the log, the
//! configuration, and the results (kept at their last valid value).

use std::sync::Arc;

use crate::canvas::Canvas;
use leptos::html;
use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;
use roadid_core::{Config, Wheel};
use roadid_report::{draw_identification, plot::full_range, Analysis};

use crate::editors::{ParameterSetPanel, RoadPanel, VehiclePanel};
use crate::pool::{Analyser, Finished};
use crate::share;
use crate::state::{self, parse_parameter, scenario_log, LoadedLog, DEMO_SCENARIO};

use crate::editors::storage;

/// Reads `file` and loads it as the current log: parsed in a Web Worker (the page stays
/// responsive), mapped here. Errors go to the page, the log stays.
fn load_file(
    file: web_sys::File,
    analyser: StoredValue<Analyser, LocalStorage>,
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
) {
    let name = file.name();
    read_log_file(file, error, move |buffer| {
        analyser.with_value(|a| {
            a.parse(
                &name,
                buffer,
                opener(name.clone(), None, log, config, error),
            )
        });
    });
}

/// Reads `file`'s bytes, refusing an oversized one before the browser reads it into
/// memory, and hands them to `parse`. Errors go to the page.
pub fn read_log_file(
    file: web_sys::File,
    error: RwSignal<Option<String>>,
    parse: impl FnOnce(js_sys::ArrayBuffer) + 'static,
) {
    let name = file.name();
    if let Err(e) = roadid_io::check_size(file.size() as u64, &name) {
        error.set(Some(e.to_string()));
        return;
    }
    leptos::task::spawn_local(async move {
        let buffer = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await;
        match buffer.map(wasm_bindgen::JsCast::unchecked_into::<js_sys::ArrayBuffer>) {
            Ok(buffer) => parse(buffer),
            Err(_) => error.set(Some(format!("{name}: the browser could not read the file"))),
        }
    });
}

/// What becomes of a parsed file: mapped with the configuration and made the current log.
/// `url` is where it was fetched from; a file the engineer opened also clears the error box.
fn opener(
    name: String,
    url: Option<String>,
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
) -> crate::pool::ParseDone {
    Box::new(move |parsed| {
        let loaded = parsed.and_then(|(parsed, sha256)| {
            state::open_parsed(&name, parsed, sha256, &config.get_untracked())
        });
        match loaded {
            Ok(mut l) => {
                if url.is_none() {
                    error.set(None);
                }
                l.url = url;
                log.set(Some(Arc::new(l)));
            }
            Err(e) => error.set(Some(e)),
        }
    })
}

/// Opens what the page's URL names: a share link's state (`#s=`), else `?config=`; then
/// the log of the share link or of `?log=`. The parameter set comes first, so the log is
/// mapped with its channel names. Failures go to the page; what is open stays.
fn open_from_url(
    analyser: StoredValue<Analyser, LocalStorage>,
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
) {
    let mut log_url = share::query("log");
    let mut config_url = share::query("config");
    match share::decode(&share::fragment()) {
        Ok(Some(shared)) => {
            config.set(shared.config);
            config_url = None;
            log_url = shared.log_url.or(log_url);
        }
        Ok(None) => {}
        Err(e) => error.set(Some(e)),
    }
    if config_url.is_none() && log_url.is_none() {
        return;
    }
    leptos::task::spawn_local(async move {
        if let Some(url) = config_url {
            let read = share::fetch_bytes(&url, share::MAX_CONFIG_BYTES)
                .await
                .and_then(|bytes| {
                    let text = String::from_utf8(bytes).map_err(|_| format!("{url}: not text"))?;
                    crate::editors::read_parameter_file(&config.get_untracked(), &url, &text)
                });
            match read {
                Ok(c) => config.set(c),
                Err(e) => error.set(Some(e)),
            }
        }
        if let Some(url) = log_url {
            let name = share::file_name(&url);
            let buffer = match share::fetch_buffer(&url, roadid_io::MAX_LOG_BYTES).await {
                Ok(b) => b,
                Err(e) => return error.set(Some(e)),
            };
            let opened = opener(name.clone(), Some(url), log, config, error);
            analyser.with_value(|a| a.parse(&name, buffer, opened));
        }
    });
}

/// "Share link": the configuration, and the log's URL when it came from one, in the
/// page's URL fragment; shown to copy, and put in the address bar.
#[component]
fn ShareButton(log: RwSignal<Option<Arc<LoadedLog>>>, config: RwSignal<Config>) -> impl IntoView {
    let link = RwSignal::new(String::new());
    let share_now = move |_| {
        let state = share::SharedState {
            config: config.get_untracked(),
            log_url: log.get_untracked().and_then(|l| l.url.clone()),
        };
        link.set(share::publish(&share::encode(&state)).unwrap_or_default());
    };
    let hint = move || {
        let from_url = log.get().is_some_and(|l| l.url.is_some());
        if from_url {
            "the link opens this log and these parameters"
        } else {
            "the link carries the parameters; a log opened from a file stays on this machine"
        }
    };
    view! {
        <button type="button" id="share" on:click=share_now>"Share link"</button>
        <input id="share-link" type="text" readonly aria-label="share link"
            hidden=move || link.get().is_empty() prop:value=move || link.get()
            title=hint on:focus=|ev| {
                let input: web_sys::HtmlInputElement = event_target(&ev);
                input.select();
            } />
    }
}

/// The result an edit's result on `log` is compared with (the A/B's "before"): the one on
/// show, when it is of the same log as the last run's.
fn before_edit(
    analysed: StoredValue<Option<Arc<LoadedLog>>>,
    results: RwSignal<Option<Arc<Analysis>>>,
    log: &LoadedLog,
) -> Option<Arc<Analysis>> {
    let same = analysed.get_value().is_some_and(|l| same_log(&l, log));
    same.then(|| results.get_untracked()).flatten()
}

/// Whether `a` and `b` are the same log: the same file parse (by pointer, not by
/// content) or the same scenario.
fn same_log(a: &LoadedLog, b: &LoadedLog) -> bool {
    let same_parse = match (&a.parsed, &b.parsed) {
        (Some(x), Some(y)) => Arc::ptr_eq(x, y),
        (None, None) => true,
        _ => false,
    };
    a.source == b.source && same_parse
}

/// The workbench; `analyser` decides where the identification runs.
#[component]
pub fn App(analyser: Analyser) -> impl IntoView {
    let analyser = StoredValue::new_local(analyser);
    let initial = scenario_log(DEMO_SCENARIO).ok().map(Arc::new);
    let log = RwSignal::new(initial);
    // The configuration survives a reload; an unreadable stored one is ignored.
    let stored = storage().and_then(|s| s.get_item(state::STORAGE_KEY).ok().flatten());
    let config = RwSignal::new(state::stored_config(stored.as_deref()).unwrap_or_default());
    Effect::new(move |_| {
        let json = roadid_io::write_config(&config.get());
        if let Some(s) = storage() {
            s.set_item(state::STORAGE_KEY, &json).ok();
        }
    });
    // Every applied configuration is recorded for undo, unless undo or redo applied it.
    let history = RwSignal::new(state::History::default());
    let navigating = StoredValue::new(false);
    let seen = StoredValue::new(config.get_untracked());
    Effect::new(move |_| {
        let current = config.get();
        let before = seen.get_value();
        if current != before {
            if !navigating.get_value() {
                history.update(|h| h.record(before));
            }
            navigating.set_value(false);
            seen.set_value(current);
        }
    });
    let results: RwSignal<Option<Arc<Analysis>>> = RwSignal::new(None);
    // The plotted wheel alone, from the last run that sent it ahead of the others.
    let preview: RwSignal<Option<Preview>> = RwSignal::new(None);
    let runs = StoredValue::new(0u64);
    // The result before the last edit on the same log: the "B" of the A/B comparison.
    let previous: RwSignal<Option<Arc<Analysis>>> = RwSignal::new(None);
    let analysed: StoredValue<Option<Arc<LoadedLog>>> = StoredValue::new(None);
    let error = RwSignal::new(None::<String>);
    let wheel = RwSignal::new(0usize);
    open_from_url(analyser, log, config, error);

    let status = RwSignal::new(None::<String>);
    Effect::new(move |_| {
        let Some(current) = log.get() else { return };
        let config = config.get();
        status.set(Some("identifying…".into()));
        let sent = current.clone();
        let plotted = wheel.get_untracked();
        let run = runs.get_value() + 1;
        runs.set_value(run);
        let previewed = current.clone();
        let shown = Wheel::ALL.get(plotted).map(|&w| {
            let call = move |a: Analysis| {
                let analysis = Arc::new(a);
                // What the complete result will be compared with, as `done` decides it.
                let before = before_edit(analysed, results, &previewed);
                preview.set(Some(Preview {
                    run,
                    wheel: plotted,
                    analysis,
                    before,
                    result: None,
                }))
            };
            (w, Box::new(call) as Box<dyn FnOnce(Analysis)>)
        });
        let done = move |outcome: Result<Finished, String>| match outcome {
            Ok(f) => {
                let mut analysis = f.analysis;
                // This run's preview drew its wheel already: its block indexes and metrics
                // stand.
                let ours = preview.get_untracked().filter(|p| p.run == run);
                if let Some(p) = &ours {
                    analysis.adopt_derived(&p.analysis, p.wheel);
                }
                let before = before_edit(analysed, results, &current);
                if before.is_none() {
                    // A new log: the next two edits would grow the heap by an analysis each.
                    let bytes: usize = analysis.wheels.iter().map(|w| w.bytes()).sum();
                    crate::heap::warm(2 * bytes);
                }
                previous.set(before);
                analysed.set_value(Some(current));
                status.set(Some(format!(
                    "identified in {:.0} ms in {}",
                    f.elapsed_ms, f.place
                )));
                let analysis = Arc::new(analysis);
                results.set(Some(analysis.clone()));
                // This run's preview stays on the plot while the result is this run's: its
                // wheel is the result's, so the plot need not redraw. An earlier run's goes.
                if ours.is_some() {
                    preview.update(|p| {
                        if let Some(p) = p {
                            p.result = Some(analysis);
                        }
                    });
                } else {
                    preview.set(None);
                }
            }
            Err(e) => {
                preview.set(None);
                status.set(None);
                error.set(Some(e));
            }
        };
        analyser.with_value(|a| a.run(sent, config, shown, Box::new(done)));
    });

    view! {
        <header class="bar">
            <h1>"roadid"</h1>
            <span class="subtitle">"road friction identification by road type recognition"</span>
        </header>
        <main class="workbench"
            on:dragover=|ev: leptos::ev::DragEvent| ev.prevent_default()
            on:drop=move |ev: leptos::ev::DragEvent| {
                ev.prevent_default();
                let file = ev.data_transfer().and_then(|d| d.files()).and_then(|f| f.get(0));
                if let Some(file) = file {
                    load_file(file, analyser, log, config, error);
                }
            }>
            <aside class="panel">
                <LogPanel analyser=analyser log=log config=config error=error />
                <ErrorBox error=error />
                <ParameterSetPanel config=config history=history navigating=navigating error=error />
                <EstimatorPanel config=config error=error />
                <VehiclePanel config=config error=error />
            </aside>
            <section class="results">
                <div class="buttons">
                    <p id="run-status" class="status" aria-live="polite">{move || status.get()}</p>
                    <ReportButton results=results log=log config=config error=error />
                    <ShareButton log=log config=config />
                </div>
                <ResultTable results=results log=log />
                <PlotPanel results=results preview=preview wheel=wheel />
                <ReplayPanel log=log config=config results=results error=error />
                <MetricsPanel results=results preview=preview previous=previous wheel=wheel />
                <RoadPanel config=config error=error />
                <crate::tuning::TuningPanel analyser=analyser log=log config=config error=error />
            </section>
        </main>
    }
}

/// A run's analysis of the plotted wheel alone, sent ahead of the others: the plot and
/// the metrics show it while it is that run's and that wheel is plotted.
#[derive(Clone)]
struct Preview {
    run: u64,
    wheel: usize,
    analysis: Arc<Analysis>,
    /// The result it is compared with (the A/B's "before"), while the run is in flight.
    before: Option<Arc<Analysis>>,
    /// The run's complete result, once in.
    result: Option<Arc<Analysis>>,
}

impl Preview {
    /// The preview while it stands for `result` on the `plotted` wheel: its run is in
    /// flight, or in and still the result.
    fn ahead(
        p: Option<Preview>,
        result: &Option<Arc<Analysis>>,
        plotted: usize,
    ) -> Option<Preview> {
        let agrees = |p: &Preview| match (&p.result, result) {
            (None, _) => true,
            (Some(r), Some(now)) => Arc::ptr_eq(r, now),
            (Some(_), None) => false,
        };
        p.filter(|p| p.wheel == plotted && agrees(p))
    }
}

/// "Export report": the static HTML report of the result on screen, as `roadid report`
/// writes it.
#[component]
fn ReportButton(
    results: RwSignal<Option<Arc<Analysis>>>,
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    let export = move |_| {
        let (Some(analysis), Some(l)) = (results.get_untracked(), log.get_untracked()) else {
            return;
        };
        let now_s = (js_sys::Date::now() / 1000.0) as i64;
        let html = state::report_html(&l, &analysis, &config.get_untracked(), now_s);
        let stem = l
            .source
            .rsplit_once('.')
            .map_or(l.source.as_str(), |(s, _)| s);
        let name = format!("roadid-report-{}.html", stem.replace(' ', "-"));
        if let Err(e) = crate::editors::download(&name, &html, "text/html") {
            error.set(Some(format!("report: {e}")));
        }
    };
    view! {
        <button type="button" id="export-report" disabled=move || results.get().is_none()
            on:click=export>"Export report"</button>
    }
}

#[component]
fn LogPanel(
    analyser: StoredValue<Analyser, LocalStorage>,
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    let pick_scenario = move |ev: leptos::ev::Event| match scenario_log(&event_target_value(&ev)) {
        Ok(l) => {
            log.set(Some(Arc::new(l)));
            error.set(None);
        }
        Err(e) => error.set(Some(e)),
    };
    let open_file = move |ev: leptos::ev::Event| {
        let input: web_sys::HtmlInputElement = event_target(&ev);
        let Some(file) = input.files().and_then(|f| f.get(0)) else {
            return;
        };
        load_file(file, analyser, log, config, error);
    };
    view! {
        <fieldset>
            <legend>"Log"</legend>
            <label for="scenario">"Simulator scenario"</label>
            <select id="scenario" on:change=pick_scenario>
                {roadid_sim::scenarios().into_iter().map(|s| view! {
                    <option value=s.name selected=s.name == DEMO_SCENARIO>{s.name}</option>
                }).collect_view()}
            </select>
            <label for="log-file">"Open a log (CSV or MDF4), or drop it on the page"</label>
            <input id="log-file" type="file" accept=".csv,.mf4,.mdf,.MF4,text/csv" on:change=open_file />
            <p class="source" id="log-source">{move || log.get().map(|l| l.describe())}</p>
            <ul class="warnings" id="log-warnings" aria-label="What the plausibility checks found in the log">
                {move || log.get().map(|l| l.summary.warnings().into_iter()
                    .map(|w| view! { <li>{w}</li> }).collect_view())}
            </ul>
            <SignalTable log=log config=config error=error />
        </fieldset>
    }
}

/// Where each of the estimator's signals came from: the guessed or configured channel,
/// or how it was derived. Each row's select picks another channel (or automatic), and the
/// file is mapped again; a mapping that fails is reported and the previous one kept.
#[component]
fn SignalTable(
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    let choose = move |signal: String, value: String| {
        let Some(current) = log.get_untracked() else {
            return;
        };
        let Some(parsed) = current.parsed.clone() else {
            return;
        };
        let channel = (!value.is_empty()).then_some(value.as_str());
        let next = state::with_channel(&config.get_untracked(), &signal, channel);
        match state::map_file(&current.source, parsed, current.sha256.clone(), &next) {
            Ok(mut l) => {
                l.url = current.url.clone();
                config.set(next);
                log.set(Some(Arc::new(l)));
                error.set(None);
            }
            Err(e) => error.set(Some(e)),
        }
    };
    move || {
        let l = log.get()?;
        let channels: Vec<String> = l
            .parsed
            .as_ref()
            .map(|p| p.table.names().iter().map(|n| n.to_string()).collect())
            .unwrap_or_default();
        (!l.signals.is_empty()).then(|| {
            view! {
                <table id="signals" class="signals">
                    <caption>"Signals"</caption>
                    <tbody>
                        {l.signals.iter().map(|row| {
                            let signal = row.signal.clone();
                            let picked = signal.clone();
                            let used = row.channel.clone().unwrap_or_default();
                            let options = channels.clone();
                            view! {
                                <tr data-signal=signal.clone()>
                                    <th scope="row">{signal.clone()}</th>
                                    <td class="origin">{row.origin.clone()}</td>
                                    <td>
                                        <select aria-label=format!("channel for {signal}")
                                            on:change=move |ev| choose(picked.clone(), event_target_value(&ev))>
                                            <option value="" selected=used.is_empty()>"automatic"</option>
                                            {options.into_iter().map(|c| view! {
                                                <option value=c.clone() selected=c == used>{c.clone()}</option>
                                            }).collect_view()}
                                        </select>
                                    </td>
                                </tr>
                            }
                        }).collect_view()}
                    </tbody>
                </table>
            }
        })
    }
}

/// One numeric parameter: typed text, validated on change, written only when valid.
#[component]
fn NumberField(
    id: &'static str,
    label: &'static str,
    unit: &'static str,
    range: (f64, f64),
    value: Signal<f64>,
    apply: impl Fn(f64) + 'static,
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    let invalid = RwSignal::new(false);
    let on_change = move |ev: leptos::ev::Event| match parse_parameter(
        label,
        &event_target_value(&ev),
        range,
    ) {
        Ok(v) => {
            invalid.set(false);
            error.set(None);
            apply(v);
        }
        Err(e) => {
            invalid.set(true);
            error.set(Some(e));
        }
    };
    view! {
        <label for=id>{label}" "<span class="unit">{unit}</span></label>
        <input id=id type="text" inputmode="decimal" prop:value=move || value.get().to_string()
            aria-invalid=move || invalid.get().to_string() class:invalid=move || invalid.get()
            on:change=on_change />
    }
}

#[component]
fn EstimatorPanel(config: RwSignal<Config>, error: RwSignal<Option<String>>) -> impl IntoView {
    view! {
        <fieldset>
            <legend>"Estimator"</legend>
            <NumberField id="forgetting-factor" label="forgetting factor λ" unit="" range=(1e-6, 1.0)
                value=Signal::derive(move || config.get().estimator.forgetting_factor) apply=move |v| config.update(|c| c.estimator.forgetting_factor = v) error=error />
            <NumberField id="window" label="window T" unit="s" range=(1e-3, 60.0)
                value=Signal::derive(move || config.get().estimator.window_s) apply=move |v| config.update(|c| c.estimator.window_s = v) error=error />
            <NumberField id="min-slip" label="minimum slip" unit="" range=(0.0, 0.5)
                value=Signal::derive(move || config.get().estimator.min_slip) apply=move |v| config.update(|c| c.estimator.min_slip = v) error=error />
            <NumberField id="min-confidence" label="ambiguity gate (min. confidence)" unit="" range=(0.0, 1.0)
                value=Signal::derive(move || config.get().estimator.min_confidence) apply=move |v| config.update(|c| c.estimator.min_confidence = v) error=error />
            <NumberField id="min-speed" label="minimum speed" unit="m/s" range=(0.01, 50.0)
                value=Signal::derive(move || config.get().estimator.min_speed_m_s) apply=move |v| config.update(|c| c.estimator.min_speed_m_s = v) error=error />
            <label class="check"><input id="continuous" type="checkbox" prop:checked=move || config.get().estimator.continuous_mu_max
                on:change=move |ev| config.update(|c| c.estimator.continuous_mu_max = event_target_checked(&ev)) />
                "continuous μmax (k·μmax)"</label>
            <label class="check"><input id="full-window" type="checkbox" prop:checked=move || config.get().estimator.require_full_window
                on:change=move |ev| config.update(|c| c.estimator.require_full_window = event_target_checked(&ev)) />
                "identify from a full window only"</label>
        </fieldset>
    }
}

#[component]
fn ErrorBox(error: RwSignal<Option<String>>) -> impl IntoView {
    view! {
        <div id="error" class="error" role="alert" hidden=move || error.get().is_none()>
            {move || error.get().unwrap_or_default()}
        </div>
    }
}

pub(crate) fn fmt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

#[component]
fn ResultTable(
    results: RwSignal<Option<Arc<Analysis>>>,
    log: RwSignal<Option<Arc<LoadedLog>>>,
) -> impl IntoView {
    let rows = move || {
        let a = results.get()?;
        Some(
            Wheel::ALL
                .iter()
                .map(|&w| {
                    let s = a.summary(w);
                    view! {
                        <tr>
                            <th scope="row">{w.code()}</th>
                            <td class="road">{s.final_road.clone().unwrap_or_else(|| "not identified".into())}</td>
                            <td>{fmt(s.final_mu_max, 3)}</td>
                            <td>{fmt(s.final_optimal_slip, 3)}</td>
                            <td>{format!("{:.0} %", 100.0 * s.identified_share)}</td>
                            <td>{s.correct_road_share.map_or("–".into(), |c| format!("{:.0} %", 100.0 * c))}</td>
                        </tr>
                    }
                })
                .collect_view(),
        )
    };
    view! {
        <table id="results" class="summary" data-ready=move || results.get().is_some().to_string()>
            <caption>{move || log.get().map(|l| format!("Identification at the end of {}", l.source))}</caption>
            <thead><tr><th>"wheel"</th><th>"recognised road"</th><th>"μmax"</th><th>"s_op"</th><th>"identified"</th><th>"correct road"</th></tr></thead>
            <tbody>{rows}</tbody>
        </table>
    }
}

/// Replays the loaded log through the streaming estimator at 1×, 10× or as fast as it
/// goes; the plots and figures grow as they would in the car. An edit or another log ends
/// it (the whole-log result replaces it).
#[component]
fn ReplayPanel(
    log: RwSignal<Option<Arc<LoadedLog>>>,
    config: RwSignal<Config>,
    results: RwSignal<Option<Arc<Analysis>>>,
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    const TICK: std::time::Duration = std::time::Duration::from_millis(50);
    let speed = RwSignal::new("10".to_string());
    let status = RwSignal::new("idle".to_string());
    let timer: StoredValue<Option<leptos::prelude::IntervalHandle>> = StoredValue::new(None);
    let stop = move || {
        if let Some(handle) = timer.get_value() {
            handle.clear();
        }
        timer.set_value(None);
    };
    let play = move |_| {
        stop();
        let Some(current) = log.get_untracked() else {
            return;
        };
        let replay = match state::Replay::new(current, &config.get_untracked()) {
            Ok(r) => r,
            Err(e) => return error.set(Some(e)),
        };
        // Log time per tick: 1× and 10× follow the clock; "max" takes 20 000 samples a tick.
        let (per_tick_s, per_tick_samples) = match speed.get_untracked().as_str() {
            "1" => (TICK.as_secs_f64(), usize::MAX),
            "10" => (10.0 * TICK.as_secs_f64(), usize::MAX),
            _ => (f64::INFINITY, 20_000),
        };
        let clock = std::cell::RefCell::new((replay.start_s(), replay));
        status.set("playing".into());
        let handle = set_interval_with_handle(
            move || {
                let mut clock = clock.borrow_mut();
                let (until, replay) = &mut *clock;
                *until += per_tick_s;
                let done = replay.advance(*until, per_tick_samples);
                results.set(Some(Arc::new(replay.snapshot())));
                if done {
                    status.set("done".into());
                    if let Some(handle) = timer.get_value() {
                        handle.clear();
                    }
                }
            },
            TICK,
        );
        timer.set_value(handle.ok());
    };
    // An edit or a new log ends a replay.
    Effect::new(move |_| {
        log.track();
        config.track();
        stop();
        status.set("idle".into());
    });
    view! {
        <div class="replay" id="replay" data-status=move || status.get()>
            <label for="replay-speed">"Replay"</label>
            <select id="replay-speed" on:change=move |ev| speed.set(event_target_value(&ev))>
                <option value="1">"1×"</option>
                <option value="10" selected=true>"10×"</option>
                <option value="max">"as fast as possible"</option>
            </select>
            <button type="button" id="replay-play" on:click=play>"play"</button>
            <button type="button" id="replay-stop" on:click=move |_| { stop(); status.set("stopped".into()) }>"stop"</button>
            <span class="status">{move || status.get()}</span>
        </div>
    }
}

/// The wheel whose figures (metrics, read-out) are shown: the plotted one, or the front
/// left when all four are overlaid.
fn figures_wheel(plotted: usize) -> usize {
    if plotted > 3 {
        0
    } else {
        plotted
    }
}

/// The figures to tune against, for the plotted wheel, now and before the last edit.
#[component]
fn MetricsPanel(
    results: RwSignal<Option<Arc<Analysis>>>,
    preview: RwSignal<Option<Preview>>,
    previous: RwSignal<Option<Arc<Analysis>>>,
    wheel: RwSignal<usize>,
) -> impl IntoView {
    let share = |v: Option<f64>| v.map_or("–".into(), |x| format!("{:.0} %", 100.0 * x));
    // The figures now and before, from the preview while it is ahead (as on the plot). A
    // memo: the complete result, whose figures are the preview's, does not redraw them.
    let figures = Memo::new(move |_| {
        let result = results.get();
        let (now, before) = match Preview::ahead(preview.get(), &result, wheel.get()) {
            Some(p) if p.result.is_none() => (Some(p.analysis), p.before),
            Some(p) => (Some(p.analysis), previous.get()),
            None => (result, previous.get()),
        };
        let w = figures_wheel(wheel.get());
        Some((
            now?.metrics(w).clone(),
            before.map(|a| a.metrics(w).clone()),
        ))
    });
    let rows = move || {
        let (now, before) = figures.get()?;
        let truth = |m: &roadid_report::WheelMetrics| m.truth.clone().unwrap_or_default();
        let row = |label: &'static str, f: &dyn Fn(&roadid_report::WheelMetrics) -> String| {
            let b = before.as_ref().map_or(String::new(), f);
            view! { <tr><th scope="row">{label}</th><td class="now">{f(&now)}</td><td class="before">{b}</td></tr> }
        };
        let latencies = |m: &roadid_report::WheelMetrics| {
            truth(m)
                .changes
                .iter()
                .map(|c| {
                    format!(
                        "{} at {:.2} s: {}",
                        c.road,
                        c.time_s,
                        c.latency_s
                            .map_or("not recognised".into(), |l| format!("{l:.2} s"))
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        };
        let per_road = |m: &roadid_report::WheelMetrics| {
            m.time_per_road_s
                .iter()
                .map(|(r, s)| format!("{r} {s:.2} s"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        Some(view! {
            {row("identified", &|m| share(Some(m.identified_share)))}
            {row("road switches", &|m| m.switches.to_string())}
            {row("false switches", &|m| truth(m).false_switches.map_or("–".into(), |n| n.to_string()))}
            {row("correct road", &|m| share(truth(m).correct_road_share))}
            {row("μmax error, median", &|m| fmt(truth(m).mu_max_error_median, 3))}
            {row("μmax error, 95th percentile", &|m| fmt(truth(m).mu_max_error_p95, 3))}
            {row("latency after each road change", &latencies)}
            {row("time on each road", &per_road)}
        })
    };
    view! {
        <table id="metrics" class="summary metrics">
            <caption>"Metrics (plotted wheel, fl when all four are; the log's truth where it has it)"</caption>
            <thead><tr><th></th><th>"now"</th><th>"before the last edit"</th></tr></thead>
            <tbody>{rows}</tbody>
        </table>
    }
}

/// The plot with a linked time axis: mouse wheel zooms about the pointer, drag pans,
/// double-click resets; keys `+` `-` zoom, arrows pan, `0` resets. Moving over the time
/// panels sets the cursor, shown on every panel and read out below; the μ-s plane then
/// shows the window at the cursor.
#[component]
fn PlotPanel(
    results: RwSignal<Option<Arc<Analysis>>>,
    preview: RwSignal<Option<Preview>>,
    wheel: RwSignal<usize>,
) -> impl IntoView {
    // What the plot and its read-out show: the preview of the plotted wheel while its run
    // is in flight, and after it while the result is still that run's; else the result.
    let pick = |p: Option<Preview>, result: Option<Arc<Analysis>>, plotted: usize| {
        Preview::ahead(p, &result, plotted)
            .map(|p| p.analysis)
            .or(result)
    };
    let shown = move || pick(preview.get(), results.get(), wheel.get());
    let shown_untracked = move || untrack(shown);
    let canvas = NodeRef::<html::Canvas>::new();
    let view_s: RwSignal<Option<(f64, f64)>> = RwSignal::new(None);
    let cursor_s: RwSignal<Option<f64>> = RwSignal::new(None);
    let drag_from: StoredValue<Option<(f64, (f64, f64))>> = StoredValue::new(None);
    let full = move || shown_untracked().map_or((0.0, 1.0), |a| full_range(&a));
    let view = move || view_s.get().unwrap_or_else(full);
    // A new result (another log, another edit) keeps the view if it still fits.
    Effect::new(move |_| {
        shown();
        if let Some(v) = view_s.get_untracked() {
            let f = full();
            if v.0 < f.0 || v.1 > f.1 {
                view_s.set(None);
            }
        }
    });
    // What was drawn last, to skip a redraw of the same picture (a preview's result in).
    // It holds the analysis, so that no other can take its address.
    type Picture = (Arc<Analysis>, usize, (f64, f64), Option<f64>);
    let drawn: StoredValue<Option<Picture>> = StoredValue::new(None);
    Effect::new(move |_| {
        let (Some(element), Some(analysis)) = (canvas.get(), shown()) else {
            return;
        };
        let picture = (analysis.clone(), wheel.get(), view(), cursor_s.get());
        let same = drawn.with_value(|d| {
            d.as_ref().is_some_and(|d| {
                Arc::ptr_eq(&d.0, &picture.0)
                    && (d.1, d.2, d.3) == (picture.1, picture.2, picture.3)
            })
        });
        if same {
            return;
        }
        let Some(backend) = Canvas::new(element.clone()) else {
            return;
        };
        let root = backend.into_drawing_area();
        let v = view();
        match draw_identification(&root, &analysis, wheel.get(), v, cursor_s.get()) {
            Err(e) => element.set_attribute("data-error", &e).ok(),
            Ok(()) => {
                element
                    .set_attribute("data-view", &format!("{:.4} {:.4}", v.0, v.1))
                    .ok();
                drawn.set_value(Some(picture));
                element.set_attribute("data-drawn", "true").ok()
            }
        };
    });
    // Mouse x in canvas pixels (the canvas may be scaled by CSS).
    let time_at = move |ev: &leptos::ev::MouseEvent| -> Option<f64> {
        let element = canvas.get_untracked()?;
        let rect = element.get_bounding_client_rect();
        let scale = f64::from(element.width()) / rect.width().max(1.0);
        let x = (f64::from(ev.client_x()) - rect.left()) * scale;
        roadid_report::plot::time_at_pixel(element.width(), view(), x)
    };
    let on_wheel = move |ev: leptos::ev::WheelEvent| {
        let Some(at) = time_at(&ev) else { return };
        ev.prevent_default();
        let factor = if ev.delta_y() > 0.0 { 1.25 } else { 0.8 };
        view_s.set(Some(state::zoom(view(), full(), at, factor)));
    };
    let on_down = move |ev: leptos::ev::MouseEvent| {
        drag_from.set_value(time_at(&ev).map(|t| (t, view())));
    };
    let on_move = move |ev: leptos::ev::MouseEvent| {
        let at = time_at(&ev);
        if let (Some((from, start)), Some(at)) = (drag_from.get_value(), at) {
            if ev.buttons() & 1 == 1 {
                // The time under the pointer stays put: shift by what it moved, in the start view.
                let moved = at - from;
                view_s.set(Some(state::pan(start, full(), -moved)));
                return;
            }
        }
        cursor_s.set(at);
    };
    let on_key = move |ev: leptos::ev::KeyboardEvent| {
        let v = view();
        let middle = (v.0 + v.1) / 2.0;
        let step = (v.1 - v.0) / 10.0;
        let next = match ev.key().as_str() {
            "+" | "=" => Some(state::zoom(
                v,
                full(),
                cursor_s.get_untracked().unwrap_or(middle),
                0.8,
            )),
            "-" => Some(state::zoom(v, full(), middle, 1.25)),
            "ArrowLeft" => Some(state::pan(v, full(), -step)),
            "ArrowRight" => Some(state::pan(v, full(), step)),
            "0" => None,
            _ => return,
        };
        ev.prevent_default();
        view_s.set(next);
    };
    let reference_s: RwSignal<Option<f64>> = RwSignal::new(None);
    let on_click = move |ev: leptos::ev::MouseEvent| {
        if ev.shift_key() {
            let at = time_at(&ev);
            reference_s.update(|r| {
                *r = if r.is_some() && at.is_none() {
                    None
                } else {
                    at
                }
            });
        }
    };
    let readout = move || {
        let (a, c) = (shown()?, cursor_s.get()?);
        let i = a.sample_at(c)?;
        let s = &a.wheels[figures_wheel(wheel.get())];
        let road = s
            .road
            .get(i)
            .filter(|r| !r.is_nan())
            .and_then(|&r| a.roads.get(r as usize))
            .map_or("–".into(), |r| r.name.clone());
        let at = |v: &[f64], d: usize| fmt(v.get(i).copied().filter(|x| x.is_finite()), d);
        let here = format!(
            "t {:.3} s · v {} m/s · slip {} · |μ| {} · road {road} · μmax {} · s_op {}",
            a.time_s[i],
            at(&a.vehicle_speed_m_s, 2),
            at(&s.slip, 3),
            fmt(s.mu.get(i).map(|m| m.abs()).filter(|x| x.is_finite()), 3),
            at(&s.mu_max, 3),
            at(&s.optimal_slip, 3),
        );
        // The delta cursor: from the reference time (shift-click) to the cursor.
        let delta = reference_s.get().and_then(|r| {
            let j = a.sample_at(r)?;
            let d = |v: &[f64]| {
                let change = v.get(i).zip(v.get(j)).map(|(b, a)| b - a);
                fmt(change.filter(|x| x.is_finite()), 3)
            };
            Some(format!(
                " · Δ from {:.3} s: Δt {:.3} s, Δv {} m/s, Δμmax {}",
                a.time_s[j],
                a.time_s[i] - a.time_s[j],
                d(&a.vehicle_speed_m_s),
                d(&s.mu_max)
            ))
        });
        Some(here + &delta.unwrap_or_default())
    };
    view! {
        <div class="plot">
            <label for="wheel">"Wheel"</label>
            <select id="wheel" on:change=move |ev| wheel.set(event_target_value(&ev).parse().unwrap_or(0))>
                {Wheel::ALL.iter().enumerate().map(|(i, w)| view! { <option value=i.to_string()>{w.code()}</option> }).collect_view()}
                <option value=roadid_report::plot::ALL_WHEELS.to_string()>"all four"</option>
            </select>
            <span class="hint">"wheel: zoom · drag: pan · double-click or 0: reset · + − ← → · shift-click: delta reference"</span>
            <canvas id="plot" node_ref=canvas width="1000" height="800" tabindex="0"
                aria-label="identification plot; arrows pan, plus and minus zoom, 0 resets"
                on:wheel=on_wheel on:mousedown=on_down on:mousemove=on_move
                on:mouseup=move |_| drag_from.set_value(None)
                on:mouseleave=move |_| { drag_from.set_value(None); cursor_s.set(None) }
                on:dblclick=move |_| view_s.set(None)
                on:click=on_click
                on:keydown=on_key></canvas>
            <p id="readout" class="readout">{readout}</p>
        </div>
    }
}
