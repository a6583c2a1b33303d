//! The log: a simulator scenario or a file, what the plausibility checks found in it, and
//! where each of the estimator's signals came from.

use std::sync::Arc;

use leptos::prelude::*;

use crate::browser::files;
use crate::domain::log::{map_file, scenario_log, with_channel, LoadedLog, DEMO_SCENARIO};
use crate::ui::workbench::{use_workbench, Workbench};

#[component]
pub fn LogPanel() -> impl IntoView {
    let workbench = use_workbench();
    let log = workbench.log;
    let pick_scenario = move |ev: leptos::ev::Event| match scenario_log(&event_target_value(&ev)) {
        Ok(l) => {
            workbench.open(l);
            workbench.clear_error();
        }
        Err(e) => workbench.fail(e),
    };
    let open_files = move |ev: leptos::ev::Event| workbench.load_files(files::chosen_files(&ev));
    let dbcs = move || {
        let names: Vec<String> = workbench
            .dbcs
            .get()
            .iter()
            .map(|d| d.name.clone())
            .collect();
        (!names.is_empty()).then(|| {
            view! {
                <p id="dbc-files">
                    "CAN databases: " {names.join(", ")} " "
                    <button on:click=move |_| workbench.dbcs.set(Vec::new())>"Forget"</button>
                </p>
            }
        })
    };
    let scenarios = roadid_sim::all_scenarios().into_iter().map(|s| {
        view! { <option value=s.name selected=s.name == DEMO_SCENARIO>{s.name}</option> }
    });
    let warnings = move || {
        log.get().map(|l| {
            let items = l.summary.warnings().into_iter();
            items.map(|w| view! { <li>{w}</li> }).collect_view()
        })
    };
    view! {
        <fieldset>
            <legend>"Log"</legend>
            <label for="scenario">"Simulator scenario"</label>
            <select id="scenario" on:change=pick_scenario>{scenarios.collect_view()}</select>
            <label for="log-file">"Open a log (CSV, MDF, or a candump or ASC CAN trace), with the DBC files of raw CAN frames, or drop them on the page"</label>
            <input id="log-file" type="file" multiple accept=".csv,.mf4,.mdf,.MF4,.dat,.log,.asc,.dbc,.DBC,text/csv" on:change=open_files />
            {dbcs}
            <p class="source" id="log-source">{move || log.get().map(|l| l.describe())}</p>
            <ul class="warnings" id="log-warnings" aria-label="What the plausibility checks found in the log">
                {warnings}
            </ul>
            <SignalTable />
        </fieldset>
    }
}

/// The file mapped again with `signal` read from `value` (empty: guessed again); a mapping
/// that fails is shown and the previous one kept.
fn choose_channel(workbench: Workbench, signal: &str, value: &str) {
    let Some(current) = workbench.log.get_untracked() else {
        return;
    };
    let channel = (!value.is_empty()).then_some(value);
    let next = with_channel(&workbench.config.get_untracked(), signal, channel);
    let Some(parsed) = current.parsed.clone() else {
        // A file read only in its mapped channels, not kept decoded: it is read again.
        workbench.reread_with(next);
        return;
    };
    match map_file(&current.source, parsed, current.sha256.clone(), &next) {
        Ok(mut l) => {
            l.url = current.url.clone();
            l.file = current.file.clone();
            workbench.config.set(next);
            workbench.open(l);
            workbench.clear_error();
        }
        Err(e) => workbench.fail(e),
    }
}

/// Where each of the estimator's signals came from: the guessed or configured channel,
/// or how it was derived. Each row's select picks another channel (or automatic), and the
/// file is mapped again.
#[component]
fn SignalTable() -> impl IntoView {
    let workbench = use_workbench();
    move || {
        let l = workbench.log.get()?;
        (!l.signals.is_empty()).then(|| {
            view! {
                <table id="signals" class="signals">
                    <caption>"Signals"</caption>
                    <tbody>{signal_rows(workbench, &l)}</tbody>
                </table>
            }
        })
    }
}

fn signal_rows(workbench: Workbench, l: &Arc<LoadedLog>) -> impl IntoView {
    let channels = &l.summary.channels;
    let rows = l.signals.iter().map(|row| {
        let signal = row.signal.clone();
        let picked = signal.clone();
        let used = row.channel.clone().unwrap_or_default();
        let options = channels.iter().map(|c| {
            view! { <option value=c.clone() selected=*c == used>{c.clone()}</option> }
        });
        view! {
            <tr data-signal=signal.clone()>
                <th scope="row">{signal.clone()}</th>
                <td class="origin">{row.origin.clone()}</td>
                <td>
                    <select aria-label=format!("channel for {signal}")
                        on:change=move |ev| choose_channel(workbench, &picked, &event_target_value(&ev))>
                        <option value="" selected=used.is_empty()>"automatic"</option>
                        {options.collect_view()}
                    </select>
                </td>
            </tr>
        }
    });
    rows.collect_view()
}
