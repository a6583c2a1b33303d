//! The first visit's hint: what the demo is and what to try first, until dismissed (kept
//! dismissed in `localStorage`).

use leptos::prelude::*;

use crate::browser::storage;
use crate::domain::log::DEMO_SCENARIO;

/// Where the hint's dismissal is kept.
const DISMISSED: &str = "roadid.hint.dismissed";

#[component]
pub fn FirstVisitHint() -> impl IntoView {
    let shown = RwSignal::new(storage::load(DISMISSED).is_none());
    let demo = roadid_sim::scenario(DEMO_SCENARIO)
        .map(|s| s.description)
        .unwrap_or_default();
    let dismiss = move |_| {
        storage::save(DISMISSED, "1");
        shown.set(false);
    };
    view! {
        <section id="first-visit" class="hint-box" hidden=move || !shown.get() aria-label="What this is">
            <p>
                <strong>"This is a demo: "</strong>{format!("the simulator's {DEMO_SCENARIO} run. {demo}")}
                " The plot shows what roadid identifies, wheel by wheel, against the truth."
            </p>
            <p>
                "Try: open your own log (CSV or MDF4, or drop it on the page) and check the signal table; "
                "change the window T under Estimator and watch the metrics; press a segment's time below the plot, then mark the road you know under Known roads."
            </p>
            <button type="button" id="dismiss-hint" on:click=dismiss>"Got it"</button>
        </section>
    }
}
