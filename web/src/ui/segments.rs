//! The plotted wheel's road segments, in time order: when the road changed, to what, with
//! its μmax, band, s_op and the flags in force. A segment's button zooms the plot to it
//! (exactly: marking the view as a known road then marks the segment).

use std::sync::Arc;

use leptos::prelude::*;
use roadid_report::segments::{segments, Segment, CELLS, SHOWN};
use roadid_report::Analysis;

use crate::ui::workbench::{use_workbench, Workbench};

#[component]
pub fn SegmentTable() -> impl IntoView {
    let workbench = use_workbench();
    let shown = move || {
        let a = workbench.runs.with(|r| r.result())?;
        let wheel = workbench.plotted.get().figures_wheel();
        let all = segments(&a.wheels[wheel.index()], &a.time_s);
        Some((a, wheel, all))
    };
    let body = move || {
        let (a, wheel, all) = shown()?;
        let more = all.len().saturating_sub(SHOWN);
        let rows = all
            .into_iter()
            .take(SHOWN)
            .map(|s| segment_row(workbench, &a, &s))
            .collect_view();
        let caption = format!(
            "Road segments, wheel {}{}",
            wheel.code(),
            if more > 0 {
                format!(" (the first {SHOWN}; {more} more: roadid segments prints them all)")
            } else {
                String::new()
            }
        );
        Some(view! {
            <caption>{caption}</caption>
            <thead><tr>{CELLS.iter().map(|h| view! { <th scope="col">{*h}</th> }).collect_view()}</tr></thead>
            <tbody>{rows}</tbody>
        })
    };
    view! { <div class="segments"><table id="segments" class="summary">{body}</table></div> }
}

/// One segment's row; its first cell is a button that zooms the plot to it.
fn segment_row(workbench: Workbench, a: &Arc<Analysis>, s: &Segment) -> impl IntoView {
    let [from, to, road, mu_max, band, s_op, sliding, flags] = s.cells(&a.roads);
    let span = zoomed(s, (a.time_s.first().copied(), a.time_s.last().copied()));
    let label = format!("zoom the plot to {from}–{to} s");
    view! {
        <tr>
            <td><button type="button" class="link" aria-label=label
                on:click=move |_| workbench.view_s.set(Some(span))>{from}</button></td>
            <td>{to}</td>
            <td class="road">{road}</td>
            <td>{mu_max}</td>
            <td>{band}</td>
            <td>{s_op}</td>
            <td>{sliding}</td>
            <td class="flags">{flags}</td>
        </tr>
    }
}

/// The view that shows segment `s` exactly (so that marking the view marks the segment),
/// or, for the last sample's segment of no length, the last 0.1 s of the log.
fn zoomed(s: &Segment, (first, last): (Option<f64>, Option<f64>)) -> (f64, f64) {
    if s.to_s > s.from_s {
        (s.from_s, s.to_s)
    } else {
        let last = last.unwrap_or(s.to_s);
        ((last - 0.1).max(first.unwrap_or(last - 0.1)), last)
    }
}
