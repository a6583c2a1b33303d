//! "Export report" and "Share link".

use leptos::prelude::*;

use crate::browser::{download, url};
use crate::domain::log::report_html;
use crate::domain::share;
use crate::ui::workbench::use_workbench;

/// "Export report": the static HTML report of the result on screen, as `roadid report`
/// writes it.
#[component]
pub fn ReportButton() -> impl IntoView {
    let workbench = use_workbench();
    let result = move || workbench.runs.with(|r| r.result());
    let export = move |_| {
        let (Some(analysis), Some(l)) = (untrack(result), workbench.log.get_untracked()) else {
            return;
        };
        let now_s = (js_sys::Date::now() / 1000.0) as i64;
        let html = report_html(&l, &analysis, &workbench.config.get_untracked(), now_s);
        let stem = l
            .source
            .rsplit_once('.')
            .map_or(l.source.as_str(), |(s, _)| s);
        let name = format!("roadid-report-{}.html", stem.replace(' ', "-"));
        if let Err(e) = download::download("report", &name, &html, "text/html") {
            workbench.fail(e);
        }
    };
    view! {
        <button type="button" id="export-report" disabled=move || result().is_none()
            on:click=export>"Export report"</button>
    }
}

/// "Share link": the configuration, and the log's URL when it came from one, in the
/// page's URL fragment; shown to copy, and put in the address bar.
#[component]
pub fn ShareButton() -> impl IntoView {
    let workbench = use_workbench();
    let link = RwSignal::new(String::new());
    let share_now = move |_| {
        let state = share::SharedState {
            config: workbench.config.get_untracked(),
            log_url: workbench.log.get_untracked().and_then(|l| l.url.clone()),
        };
        link.set(url::publish(&share::encode(&state)).unwrap_or_default());
    };
    let hint = move || {
        let from_url = workbench.log.get().is_some_and(|l| l.url.is_some());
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
