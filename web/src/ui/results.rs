//! The identification at the end of the log, per wheel; the run's status line; the error
//! on show.

use leptos::prelude::*;
use roadid_core::Wheel;
use roadid_report::format::{fixed, percent};

use crate::ui::workbench::use_workbench;

#[component]
pub fn ResultTable() -> impl IntoView {
    let workbench = use_workbench();
    let result = move || workbench.runs.with(|r| r.result());
    let rows = move || {
        let a = result()?;
        let rows = Wheel::ALL.iter().map(|&w| {
            let s = a.summary(w);
            view! {
                <tr>
                    <th scope="row">{w.code()}</th>
                    <td class="road">{s.final_road.clone().unwrap_or_else(|| "not identified".into())}</td>
                    <td>{fixed(s.final_mu_max, 3)}</td>
                    <td>{fixed(s.final_optimal_slip, 3)}</td>
                    <td>{percent(Some(s.identified_share), 0)}</td>
                    <td>{percent(s.correct_road_share, 0)}</td>
                    <td>{fixed(s.torque_timing, 2)}</td>
                </tr>
            }
        });
        Some(rows.collect_view())
    };
    let caption =
        move || (workbench.log.get()).map(|l| format!("Identification at the end of {}", l.source));
    view! {
        <table id="results" class="summary" data-ready=move || result().is_some().to_string()>
            <caption>{caption}</caption>
            <thead><tr><th>"wheel"</th><th>"recognised road"</th><th>"μmax"</th><th>"s_op"</th><th>"identified"</th><th>"correct road"</th><th title="Where within each sample interval the logged torque acts, as the log decided it: 0 at the interval's start sample, 0.5 the mean of both ends, 1 at its end (a bus frame of the interval's mean); – with the paper's method or a torque that never moved">"torque timing"</th></tr></thead>
            <tbody>{rows}</tbody>
        </table>
    }
}

/// How the last run went: "identifying…", or how long it took and where; and a notice
/// that stays until a log is opened.
#[component]
pub fn RunStatus() -> impl IntoView {
    let workbench = use_workbench();
    let (status, notice) = (workbench.status, workbench.notice);
    view! {
        <p id="run-status" class="status" aria-live="polite">{move || status.get()}</p>
        <p id="notice" class="status" hidden=move || notice.with(Option::is_none)>{move || notice.get()}</p>
    }
}

#[component]
pub fn ErrorBox() -> impl IntoView {
    let error = use_workbench().error;
    view! {
        <div id="error" class="error" role="alert" hidden=move || error.with(Option::is_none)>
            {move || error.with(|e| e.as_ref().map(ToString::to_string).unwrap_or_default())}
        </div>
    }
}
