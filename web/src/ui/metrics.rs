//! The figures to tune against, for the plotted wheel, now and before the last edit.

use leptos::prelude::*;
use roadid_report::format::{fixed, flagged, percent};
use roadid_report::WheelMetrics;

use crate::ui::workbench::use_workbench;

/// A row's label and how it shows a wheel's metrics.
type Row = (&'static str, fn(&WheelMetrics) -> String);

const ROWS: [Row; 9] = [
    ("identified", |m| percent(Some(m.identified_share), 0)),
    ("road switches", |m| m.switches.to_string()),
    ("false switches", |m| {
        let n = m.truth.as_ref().and_then(|t| t.false_switches);
        n.map_or("–".into(), |n| n.to_string())
    }),
    ("correct road", |m| {
        percent(m.truth.as_ref().and_then(|t| t.correct_road_share), 0)
    }),
    ("μmax error, median", |m| {
        fixed(m.truth.as_ref().and_then(|t| t.mu_max_error_median), 3)
    }),
    ("μmax error, 95th percentile", |m| {
        fixed(m.truth.as_ref().and_then(|t| t.mu_max_error_p95), 3)
    }),
    ("latency after each road change", latencies),
    ("time on each road", per_road),
    ("flagged samples", |m| flagged(&m.flagged)),
];

fn latencies(m: &WheelMetrics) -> String {
    let changes = m.truth.as_ref().map_or(&[][..], |t| &t.changes);
    changes
        .iter()
        .map(|c| {
            let latency = c
                .latency_s
                .map_or("not recognised".into(), |l| format!("{l:.2} s"));
            format!("{} at {:.2} s: {latency}", c.road, c.time_s)
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn per_road(m: &WheelMetrics) -> String {
    m.time_per_road_s
        .iter()
        .map(|(r, s)| format!("{r} {s:.2} s"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[component]
pub fn MetricsPanel() -> impl IntoView {
    let workbench = use_workbench();
    // The figures now and before, from the preview while it is ahead (as on the plot). A
    // memo: the complete result, whose figures are the preview's, does not redraw them.
    let figures = Memo::new(move |_| {
        let plotted = workbench.plotted.get();
        let (now, before) = workbench.runs.with(|r| r.figures(plotted))?;
        let w = plotted.figures_wheel();
        Some((now.metrics(w).clone(), before.map(|a| a.metrics(w).clone())))
    });
    let rows = move || {
        let (now, before) = figures.get()?;
        let rows = ROWS.map(|(label, show)| {
            let b = before.as_ref().map_or(String::new(), show);
            view! { <tr><th scope="row">{label}</th><td class="now">{show(&now)}</td><td class="before">{b}</td></tr> }
        });
        Some(rows.into_iter().collect_view())
    };
    view! {
        <table id="metrics" class="summary metrics">
            <caption>"Metrics (plotted wheel, fl when all four are; the log's truth where it has it)"</caption>
            <thead><tr><th></th><th>"now"</th><th>"before the last edit"</th></tr></thead>
            <tbody>{rows}</tbody>
        </table>
    }
}
