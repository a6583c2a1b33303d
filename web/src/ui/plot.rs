//! The identification plot with a linked time axis: mouse wheel zooms about the pointer,
//! drag pans, double-click resets; keys `+` `-` zoom, arrows pan, `0` resets. Moving over
//! the time panels sets the cursor, shown on every panel and read out below; the μ-s plane
//! then shows the window at the cursor. A click sets measurement cursor A, shift-click
//! cursor B (the read-out's delta reference); the channel panels show both.

use std::sync::Arc;

use leptos::html;
use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;
use roadid_report::plot::{draw_identification_over, Overlay, SecondLog};
use roadid_report::plot::{full_range, Plotted};
use roadid_report::Analysis;

use crate::browser::canvas::{time_under, Canvas};
use crate::domain::view::{pan, plot_height_px, plot_width_px, readout, zoom};
use crate::ui::second::SecondLogControls;
use crate::ui::workbench::use_workbench;

/// What the plot shows and the engineer's view of it.
#[derive(Clone, Copy)]
struct PlotState {
    canvas: NodeRef<html::Canvas>,
    /// The analysis on show for the plotted wheel (the run's preview while it is ahead).
    shown: Signal<Option<Arc<Analysis>>>,
    /// The identification before the last edit, drawn dashed.
    before: Signal<Option<Arc<Analysis>>>,
    /// A second log's identification, its shift and name, drawn dotted.
    second: Signal<Option<Second>>,
    plotted: RwSignal<Plotted>,
    /// The zoomed time range; `None`: the whole log.
    view_s: RwSignal<Option<(f64, f64)>>,
    cursor_s: RwSignal<Option<f64>>,
    /// Cursor A (click) and B (shift-click, the delta reference).
    cursor_a: RwSignal<Option<f64>>,
    reference_s: RwSignal<Option<f64>>,
    /// Where a drag started: the time under the pointer and the view then.
    drag_from: StoredValue<Option<(f64, (f64, f64))>>,
    /// The view when the mouse button went down: a click that did not pan sets cursor A.
    down_view: StoredValue<Option<(f64, f64)>>,
}

/// A second log on the plot: its analysis, its shift onto the open log's axis \[s\] and
/// its name.
type Second = (Arc<Analysis>, f64, String);

/// What was drawn last, to skip a redraw of the same picture (a preview's result in). It
/// holds the analyses, so that no other can take their addresses.
#[derive(Clone)]
struct Picture {
    analysis: Arc<Analysis>,
    before: Option<Arc<Analysis>>,
    second: Option<Second>,
    plotted: Plotted,
    view: (f64, f64),
    cursor: Option<f64>,
    measure: [Option<f64>; 2],
    width: u32,
}

impl Picture {
    fn same(&self, other: &Picture) -> bool {
        let before = match (&self.before, &other.before) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        let second = match (&self.second, &other.second) {
            (Some(a), Some(b)) => Arc::ptr_eq(&a.0, &b.0) && a.1 == b.1,
            (None, None) => true,
            _ => false,
        };
        Arc::ptr_eq(&self.analysis, &other.analysis)
            && before
            && second
            && (
                self.plotted,
                self.view,
                self.cursor,
                self.measure,
                self.width,
            ) == (
                other.plotted,
                other.view,
                other.cursor,
                other.measure,
                other.width,
            )
    }
}

impl PlotState {
    /// Keeps `width` at what the plot's column offers: once laid out, and on every resize
    /// of the window.
    fn follow_the_column_width(self, width: RwSignal<u32>) {
        let measure = move || {
            let column = self.canvas.get_untracked()?.parent_element()?;
            // The column's content box: its width less its padding (0.5rem each side).
            let style = web_sys::window()?.get_computed_style(&column).ok()??;
            let padding = |side: &str| {
                let text = style.get_property_value(side).unwrap_or_default();
                text.trim_end_matches("px").parse::<f64>().unwrap_or(0.0)
            };
            let inner = f64::from(column.client_width())
                - padding("padding-left")
                - padding("padding-right");
            let next = plot_width_px(inner);
            (width.get_untracked() != next).then(|| width.set(next))
        };
        Effect::new(move |_| {
            if self.canvas.get().is_some() {
                measure();
            }
        });
        let resized = window_event_listener(leptos::ev::resize, move |_| {
            measure();
        });
        on_cleanup(move || resized.remove());
    }

    fn full(self) -> (f64, f64) {
        untrack(|| self.shown.get()).map_or((0.0, 1.0), |a| full_range(&a))
    }

    fn view(self) -> (f64, f64) {
        self.view_s.get().unwrap_or_else(|| self.full())
    }

    /// The time under the mouse, if it is over the time panels (the canvas may be scaled
    /// by CSS).
    fn time_at(self, ev: &leptos::ev::MouseEvent) -> Option<f64> {
        time_under(&self.canvas.get_untracked()?, ev, self.view())
    }

    fn on_wheel(self, ev: leptos::ev::WheelEvent) {
        let Some(at) = self.time_at(&ev) else { return };
        ev.prevent_default();
        let factor = if ev.delta_y() > 0.0 { 1.25 } else { 0.8 };
        self.view_s
            .set(Some(zoom(self.view(), self.full(), at, factor)));
    }

    fn on_move(self, ev: leptos::ev::MouseEvent) {
        let at = self.time_at(&ev);
        if let (Some((from, start)), Some(at)) = (self.drag_from.get_value(), at) {
            if ev.buttons() & 1 == 1 {
                // The time under the pointer stays put: shift by what it moved, in the start view.
                self.view_s.set(Some(pan(start, self.full(), from - at)));
                return;
            }
        }
        self.cursor_s.set(at);
    }

    fn on_key(self, ev: leptos::ev::KeyboardEvent) {
        let (v, full) = (self.view(), self.full());
        let middle = (v.0 + v.1) / 2.0;
        let step = (v.1 - v.0) / 10.0;
        let next = match ev.key().as_str() {
            "+" | "=" => Some(zoom(
                v,
                full,
                self.cursor_s.get_untracked().unwrap_or(middle),
                0.8,
            )),
            "-" => Some(zoom(v, full, middle, 1.25)),
            "ArrowLeft" => Some(pan(v, full, -step)),
            "ArrowRight" => Some(pan(v, full, step)),
            "0" => None,
            _ => return,
        };
        ev.prevent_default();
        self.view_s.set(next);
    }

    /// Shift-click sets cursor B, the delta reference; a click that did not pan sets
    /// cursor A. Either off the time panels clears it.
    fn on_click(self, ev: leptos::ev::MouseEvent) {
        let at = self.time_at(&ev);
        if ev.shift_key() {
            self.reference_s.update(|r| {
                *r = if r.is_some() && at.is_none() {
                    None
                } else {
                    at
                }
            });
        } else if self.down_view.get_value() == Some(self.view()) {
            self.cursor_a.set(at);
        }
    }

    fn on_down(self, ev: &leptos::ev::MouseEvent) {
        let view = self.view();
        self.down_view.set_value(Some(view));
        self.drag_from
            .set_value(self.time_at(ev).map(|t| (t, view)));
    }

    /// Draws the plot whenever what it shows changes, unless it is the picture on screen.
    fn draw_on_change(self) {
        let drawn: StoredValue<Option<Picture>> = StoredValue::new(None);
        Effect::new(move |_| {
            let (Some(element), Some(analysis)) = (self.canvas.get(), self.shown.get()) else {
                return;
            };
            let picture = Picture {
                analysis,
                before: self.before.get(),
                second: self.second.get(),
                plotted: self.plotted.get(),
                view: self.view(),
                cursor: self.cursor_s.get(),
                measure: [self.cursor_a.get(), self.reference_s.get()],
                width: use_workbench().plot_width.get(),
            };
            if drawn.with_value(|d| d.as_ref().is_some_and(|d| d.same(&picture))) {
                return;
            }
            if element.width() != picture.width {
                element.set_width(picture.width);
                element.set_height(plot_height_px(picture.width));
            }
            let Some(backend) = Canvas::new(element.clone()) else {
                return;
            };
            let root = backend.into_drawing_area();
            let p = &picture;
            let second = p
                .second
                .as_ref()
                .map(|(analysis, shift_s, name)| SecondLog {
                    analysis,
                    shift_s: *shift_s,
                    name,
                });
            let overlay = Overlay {
                cursors: p.measure,
                before: p.before.as_deref(),
                second,
            };
            match draw_identification_over(&root, &p.analysis, p.plotted, p.view, p.cursor, overlay)
            {
                Err(e) => element.set_attribute("data-error", &e.to_string()).ok(),
                Ok(()) => {
                    let v = p.view;
                    element
                        .set_attribute("data-view", &format!("{:.4} {:.4}", v.0, v.1))
                        .ok();
                    let before = p.before.is_some().to_string();
                    element.set_attribute("data-before", &before).ok();
                    let second = p
                        .second
                        .as_ref()
                        .map_or("none".into(), |s| format!("{:.3}", s.1));
                    element.set_attribute("data-second", &second).ok();
                    drawn.set_value(Some(picture));
                    element.set_attribute("data-drawn", "true").ok()
                }
            };
        });
    }

    /// A new result (another log, another edit) keeps the view if it still fits.
    fn keep_view_if_it_fits(self) {
        Effect::new(move |_| {
            self.shown.track();
            if let Some(v) = self.view_s.get_untracked() {
                let f = self.full();
                if v.0 < f.0 || v.1 > f.1 {
                    self.view_s.set(None);
                }
            }
        });
    }

    fn readout(self) -> Option<String> {
        let (a, cursor) = (self.shown.get()?, self.cursor_s.get()?);
        let wheel = self.plotted.get().figures_wheel();
        readout(&a, wheel, cursor, self.reference_s.get())
    }
}

#[component]
pub fn PlotPanel() -> impl IntoView {
    let workbench = use_workbench();
    let (runs, plotted) = (workbench.runs, workbench.plotted);
    let show_before = RwSignal::new(true);
    let state = PlotState {
        canvas: NodeRef::new(),
        shown: Signal::derive(move || runs.with(|r| r.shown(plotted.get()))),
        before: Signal::derive(move || {
            let shown = show_before.get();
            runs.with(|r| r.figures(plotted.get()).and_then(|(_, before)| before))
                .filter(|_| shown)
        }),
        second: Signal::derive(move || workbench.second_overlay()),
        plotted,
        view_s: workbench.view_s,
        cursor_s: RwSignal::new(None),
        cursor_a: workbench.cursor_a,
        reference_s: workbench.cursor_b,
        drag_from: StoredValue::new(None),
        down_view: StoredValue::new(None),
    };
    state.keep_view_if_it_fits();
    state.draw_on_change();
    state.follow_the_column_width(workbench.plot_width);
    // The options' values are their places in `Plotted::ALL`: 0–3 a wheel, 4 all four.
    let choose = move |ev: leptos::ev::Event| {
        let at = event_target_value(&ev).parse().unwrap_or(0);
        plotted.set(Plotted::ALL.get(at).copied().unwrap_or(Plotted::ALL[0]));
    };
    let options = Plotted::ALL.into_iter().enumerate().map(|(i, p)| {
        let label = if p == Plotted::AllFour {
            "all four"
        } else {
            p.code()
        };
        view! { <option value=i.to_string()>{label}</option> }
    });
    view! {
        <div class="plot">
            <label for="wheel">"Wheel"</label>
            <select id="wheel" on:change=choose>{options.collect_view()}</select>
            <label><input type="checkbox" id="show-before" prop:checked=move || show_before.get()
                on:change=move |ev| show_before.set(event_target_checked(&ev))/>
                " before the last edit (dashed)"</label>
            <span class="hint">"wheel: zoom · drag: pan · double-click or 0: reset · + − ← → · click: cursor A · shift-click: cursor B (delta reference)"</span>
            <canvas id="plot" node_ref=state.canvas width="1000" height="800" tabindex="0"
                aria-label="identification plot; arrows pan, plus and minus zoom, 0 resets"
                on:wheel=move |ev| state.on_wheel(ev)
                on:mousedown=move |ev| state.on_down(&ev)
                on:mousemove=move |ev| state.on_move(ev)
                on:mouseup=move |_| state.drag_from.set_value(None)
                on:mouseleave=move |_| { state.drag_from.set_value(None); state.cursor_s.set(None) }
                on:dblclick=move |_| state.view_s.set(None)
                on:click=move |ev| state.on_click(ev)
                on:keydown=move |ev| state.on_key(ev)></canvas>
            <p id="readout" class="readout">{move || state.readout()}</p>
            <SecondLogControls />
        </div>
    }
}
