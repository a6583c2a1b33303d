//! The channel panels under the plot: a searchable list of the log's channels (with
//! units), panels of them on the plot's time axis, each with its own y range, and the
//! measurement cursors' table (the value of every shown channel at cursor A and B, B − A,
//! and min, max, mean and RMS between them). A click on a panel sets cursor A, shift-click
//! cursor B, as on the plot; the mouse wheel zooms the shared time axis.

use std::sync::Arc;

use leptos::html;
use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;
use roadid_report::channels::{draw_channels, ChannelPanel, ChannelSeries, PANEL_HEIGHT_PX};
use roadid_report::format::significant;
use roadid_report::plot::time_range;
use roadid_report::Analysis;

use crate::browser::canvas::{time_under, Canvas};
use crate::domain::channels::{available, channel_name, cursor_rows, search, ChannelIndex, Layout};
use crate::domain::log::LoadedLog;
use crate::domain::view::zoom;
use crate::error::WebError;
use crate::ui::workbench::{use_workbench, Workbench};

/// At most this many channels are listed for a search.
const LISTED: usize = 40;

impl Workbench {
    /// The identification the channel panels take their `result:` series from.
    fn whole_result(self) -> Option<Arc<Analysis>> {
        self.runs.with(|r| r.result())
    }

    /// The time range the plot shows.
    fn shown_view(self) -> Option<(f64, f64)> {
        let log = self.log.get()?;
        Some(
            self.view_s
                .get()
                .unwrap_or_else(|| time_range(&log.log.time_s)),
        )
    }
}

#[component]
pub fn ChannelPanels() -> impl IntoView {
    view! {
        <div class="channels">
            <h3>"Channels"</h3>
            <ChannelSearch />
            <PanelList />
            <ChannelCanvas />
            <CursorTable />
        </div>
    }
}

/// The search field and the channels it finds, each with buttons to plot it.
#[component]
fn ChannelSearch() -> impl IntoView {
    let workbench = use_workbench();
    let query = RwSignal::new(String::new());
    let channels = Memo::new(move |_| {
        (workbench.log.get())
            .map(|l| available(&l))
            .unwrap_or_default()
    });
    let add = move |key: String, panel: Option<usize>| {
        let layout = workbench.channel_layout.get_untracked();
        workbench.set_layout(layout.with_channel(&key, panel));
    };
    let rows = move || {
        let all = channels.get();
        let found = search(&all, &query.get());
        let last = workbench
            .channel_layout
            .with(|l| l.panels.len())
            .checked_sub(1);
        (found.into_iter().take(LISTED).cloned())
            .map(|c| {
                let (key, again) = (c.key.clone(), c.key.clone());
                let unit = if c.unit.is_empty() {
                    String::new()
                } else {
                    format!(" [{}]", c.unit)
                };
                view! {
                    <li>
                        <span class="channel">{c.label}{unit}</span>
                        <button type="button" class="link" disabled=last.is_none()
                            on:click=move |_| add(key.clone(), last)>"+ last panel"</button>
                        <button type="button" class="link"
                            on:click=move |_| add(again.clone(), None)>"+ new panel"</button>
                    </li>
                }
            })
            .collect_view()
    };
    view! {
        <label for="channel-search">"Search"</label>
        <input id="channel-search" type="search" placeholder="name or unit, e.g. brake bar"
            prop:value=move || query.get()
            on:input=move |ev| query.set(event_target_value(&ev))/>
        <ul id="channel-list" class="channel-list">{rows}</ul>
    }
}

/// The panels' channels, each removable, and their y ranges.
#[component]
fn PanelList() -> impl IntoView {
    let workbench = use_workbench();
    let panels = move || {
        let layout = workbench.channel_layout.get();
        (layout.panels.iter().enumerate())
            .map(|(p, spec)| {
                let chips = (spec.keys.iter().cloned())
                    .map(|key| {
                        let label = channel_name(&key).to_string();
                        let remove = move |_| {
                            let layout = workbench.channel_layout.get_untracked();
                            workbench.set_layout(layout.without_channel(p, &key));
                        };
                        view! {
                            <span class="chip">{label.clone()}
                                <button type="button" class="link" aria-label=format!("remove {label}")
                                    on:click=remove>"×"</button></span>
                        }
                    })
                    .collect_view();
                view! {
                    <div class="panel-spec" data-panel=p.to_string()>
                        <span>{format!("panel {}: ", p + 1)}</span>{chips}
                        <YRange panel=p y=spec.y />
                    </div>
                }
            })
            .collect_view()
    };
    view! { <div id="channel-panels">{panels}</div> }
}

/// A panel's y range: two fields, both empty for automatic.
#[component]
fn YRange(panel: usize, y: Option<(f64, f64)>) -> impl IntoView {
    let workbench = use_workbench();
    let (lo, hi) = (NodeRef::<html::Input>::new(), NodeRef::<html::Input>::new());
    let text = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let set = move |_| {
        let read =
            |r: NodeRef<html::Input>| r.get_untracked().map(|i| i.value()).unwrap_or_default();
        let (a, b) = (read(lo), read(hi));
        let range = if a.trim().is_empty() && b.trim().is_empty() {
            Some(None)
        } else {
            a.trim().parse().ok().zip(b.trim().parse().ok()).map(Some)
        };
        let layout = workbench.channel_layout.get_untracked();
        match range.and_then(|r| layout.with_y(panel, r)) {
            Some(next) => workbench.set_layout(next),
            None => workbench.fail(WebError::YRange { panel: panel + 1 }),
        }
    };
    view! {
        <label>" y from "<input type="text" class="y-range" node_ref=lo value=text(y.map(|r| r.0)) on:change=set/></label>
        <label>" to "<input type="text" class="y-range" node_ref=hi value=text(y.map(|r| r.1)) on:change=set/></label>
    }
}

/// The panels drawn on the plot's time axis, redrawn when anything they show changes.
#[component]
fn ChannelCanvas() -> impl IntoView {
    let workbench = use_workbench();
    let canvas = NodeRef::<html::Canvas>::new();
    Effect::new(move |_| {
        let (Some(element), Some(log), Some(view)) =
            (canvas.get(), workbench.log.get(), workbench.shown_view())
        else {
            return;
        };
        let layout = workbench.channel_layout.get();
        let analysis = workbench.whole_result();
        let cursors = [workbench.cursor_a.get(), workbench.cursor_b.get()];
        // Drawn as wide as the plot, so that the time axes line up.
        element.set_width(workbench.plot_width.get());
        element.set_height(PANEL_HEIGHT_PX * layout.panels.len().max(1) as u32);
        draw(&element, &log, analysis.as_ref(), &layout, view, cursors);
    });
    let time_at = move |ev: &leptos::ev::MouseEvent| {
        time_under(&canvas.get_untracked()?, ev, workbench.shown_view()?)
    };
    let click = move |ev: leptos::ev::MouseEvent| {
        let cursor = if ev.shift_key() {
            workbench.cursor_b
        } else {
            workbench.cursor_a
        };
        cursor.set(time_at(&ev));
    };
    let wheel = move |ev: leptos::ev::WheelEvent| {
        let (Some(at), Some(view), Some(log)) = (
            time_at(&ev),
            workbench.shown_view(),
            workbench.log.get_untracked(),
        ) else {
            return;
        };
        ev.prevent_default();
        let factor = if ev.delta_y() > 0.0 { 1.25 } else { 0.8 };
        workbench
            .view_s
            .set(Some(zoom(view, time_range(&log.log.time_s), at, factor)));
    };
    let hidden = move || workbench.channel_layout.with(|l| l.panels.is_empty());
    view! {
        <canvas id="channels-plot" node_ref=canvas width="1000" height=PANEL_HEIGHT_PX.to_string()
            class:hidden=hidden aria-label="channel panels; click: cursor A, shift-click: cursor B"
            on:click=click on:wheel=wheel></canvas>
    }
}

/// Draws the layout's channels; a failure is left on the canvas as `data-error`.
fn draw(
    element: &web_sys::HtmlCanvasElement,
    log: &LoadedLog,
    analysis: Option<&Arc<Analysis>>,
    layout: &Layout,
    view: (f64, f64),
    cursors: [Option<f64>; 2],
) {
    let index = ChannelIndex { log, analysis };
    let panels: Vec<ChannelPanel<'_>> = (layout.panels.iter())
        .map(|spec| ChannelPanel {
            series: (spec.keys.iter())
                .filter_map(|k| {
                    let (values, unit) = index.values(k)?;
                    let name = channel_name(k);
                    Some(ChannelSeries { name, unit, values })
                })
                .collect(),
            y: spec.y,
        })
        .collect();
    let Some(backend) = Canvas::new(element.clone()) else {
        return;
    };
    let root = backend.into_drawing_area();
    match draw_channels(&root, &log.log.time_s, &panels, view, cursors) {
        Err(e) => element.set_attribute("data-error", &e.to_string()).ok(),
        Ok(()) => element
            .set_attribute("data-drawn", &panels.len().to_string())
            .ok(),
    };
}

/// The cursors' table: every shown channel at A and B, B − A, and the statistics between.
#[component]
fn CursorTable() -> impl IntoView {
    let workbench = use_workbench();
    let rows = move || {
        let log = workbench.log.get()?;
        let analysis = workbench.whole_result();
        let layout = workbench.channel_layout.get();
        let (a, b) = (workbench.cursor_a.get(), workbench.cursor_b.get());
        let index = ChannelIndex {
            log: &log,
            analysis: analysis.as_ref(),
        };
        let rows = cursor_rows(&index, &layout, a, b);
        (!rows.is_empty()).then(|| {
            let at = |c: Option<f64>| c.map_or("–".to_string(), |t| format!("{t:.3} s"));
            let head = format!("A {} · B {} · Δt {}", at(a), at(b),
                a.zip(b).map_or("–".into(), |(a, b)| format!("{:.3} s", b - a)));
            let body = rows.into_iter().map(|r| {
                let n = |v: Option<f64>| significant(v, 5);
                let s = r.stats;
                view! {
                    <tr>
                        <th scope="row">{r.label.clone()}</th><td>{r.unit.clone()}</td>
                        <td>{n(r.at_a)}</td><td>{n(r.at_b)}</td><td>{n(r.delta())}</td>
                        <td>{n(s.map(|s| s.min))}</td><td>{n(s.map(|s| s.max))}</td>
                        <td>{n(s.map(|s| s.mean))}</td><td>{n(s.map(|s| s.rms))}</td>
                    </tr>
                }
            }).collect_view();
            view! {
                <table id="cursor-table" class="summary"
                    data-a=a.map(|t| t.to_string()) data-b=b.map(|t| t.to_string())>
                    <caption>{head}</caption>
                    <thead><tr><th>"channel"</th><th>"unit"</th><th>"at A"</th><th>"at B"</th>
                        <th>"B − A"</th><th>"min"</th><th>"max"</th><th>"mean"</th><th>"RMS"</th></tr></thead>
                    <tbody>{body}</tbody>
                </table>
            }
        })
    };
    view! { <div class="cursors">{rows}</div> }
}
