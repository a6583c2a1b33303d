//! The workbench page: the shared state given by context, and the panels laid out.

use leptos::prelude::*;

use crate::browser::files;
use crate::domain::history::Shortcut;
use crate::ui::buttons::{ExportResultButton, ReportButton, ShareButton};
use crate::ui::channels::ChannelPanels;
use crate::ui::estimator::EstimatorPanel;
use crate::ui::hint::FirstVisitHint;
use crate::ui::log::LogPanel;
use crate::ui::metrics::MetricsPanel;
use crate::ui::parameter_set::ParameterSetPanel;
use crate::ui::plot::PlotPanel;
use crate::ui::replay::ReplayPanel;
use crate::ui::results::{ErrorBox, ResultTable, RunStatus};
use crate::ui::roads::RoadPanel;
use crate::ui::segments::SegmentTable;
use crate::ui::truth::TruthPanel;
use crate::ui::tuning::TuningPanel;
use crate::ui::vehicle::VehiclePanel;
use crate::ui::workbench::Workbench;
use crate::workers::pool::Analyser;

/// The workbench; `analyser` decides where the identification runs.
#[component]
pub fn App(analyser: Analyser) -> impl IntoView {
    let workbench = Workbench::new(analyser);
    workbench.provide();
    workbench.connect();
    workbench.open_from_url();
    let shortcuts = window_event_listener(leptos::ev::keydown, move |ev| {
        let in_text_field = ev.target().is_some_and(|t| is_text_field(&t));
        let command = ev.ctrl_key() || ev.meta_key();
        match Shortcut::of(&ev.key(), command, ev.shift_key(), in_text_field) {
            Some(Shortcut::Undo) => workbench.step(true),
            Some(Shortcut::Redo) => workbench.step(false),
            None => return,
        }
        ev.prevent_default();
    });
    on_cleanup(move || shortcuts.remove());
    view! {
        <header class="bar">
            <h1>"roadid"</h1>
            <span class="subtitle">"road friction identification by road type recognition"</span>
        </header>
        <main class="workbench" on:dragover=|ev: leptos::ev::DragEvent| ev.prevent_default()
            on:drop=move |ev| drop_file(workbench, ev)>
            <aside class="panel">
                <LogPanel />
                <ErrorBox />
                <TruthPanel />
                <ParameterSetPanel />
                <EstimatorPanel />
                <VehiclePanel />
            </aside>
            <section class="results">
                <FirstVisitHint />
                <div class="buttons">
                    <RunStatus />
                    <ReportButton />
                    <ExportResultButton />
                    <ShareButton />
                </div>
                <ResultTable />
                <PlotPanel />
                <ChannelPanels />
                <SegmentTable />
                <ReplayPanel />
                <MetricsPanel />
                <RoadPanel />
                <TuningPanel />
            </section>
        </main>
    }
}

/// Whether `target` is a field whose own text undo the browser keeps (an input that is
/// not a checkbox, radio or button; a text area).
fn is_text_field(target: &web_sys::EventTarget) -> bool {
    use wasm_bindgen::JsCast;
    if target.dyn_ref::<web_sys::HtmlTextAreaElement>().is_some() {
        return true;
    }
    target
        .dyn_ref::<web_sys::HtmlInputElement>()
        .is_some_and(|i| !matches!(i.type_().as_str(), "checkbox" | "radio" | "button" | "file"))
}

/// A log dropped anywhere on the page opens; DBC files dropped with it (or before it)
/// decode its CAN frames.
fn drop_file(workbench: Workbench, ev: leptos::ev::DragEvent) {
    ev.prevent_default();
    if let Some(list) = ev.data_transfer().and_then(|d| d.files()) {
        workbench.load_files(files::all(&list));
    }
}
