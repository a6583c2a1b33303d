//! "Export report", "Export result" and "Share link".

use leptos::prelude::*;

use crate::browser::{download, url};
use crate::domain::export::{self, ExportFormat};
use crate::domain::log::report_html;
use crate::domain::share;
use crate::ui::workbench::use_workbench;
use crate::workers::pool::ExportDone;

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

/// "Export result" in the format chosen beside it: the identification of the log on show
/// as the file `roadid identify LOG --out NAME.csv` (or `.mf4`, `.parquet`) writes with the
/// same parameters, made in a worker (Parquet in the export worker).
#[component]
pub fn ExportResultButton() -> impl IntoView {
    let workbench = use_workbench();
    let busy = RwSignal::new(false);
    let format = RwSignal::new(ExportFormat::Csv);
    let export = move |_| {
        let Some(log) = workbench.log.get_untracked() else {
            return;
        };
        let format = format.get_untracked();
        let name = export::file_name(&log.source, format);
        busy.set(true);
        let done: ExportDone = Box::new(move |file| {
            busy.set(false);
            let offered = file.and_then(|bytes| {
                download::download_bytes("result", &name, &bytes, format.media_type())
            });
            if let Err(e) = offered {
                workbench.fail(e);
            }
        });
        let config = workbench.config.get_untracked();
        let with_truth = workbench.marks.with_untracked(|m| !m.marks.is_empty());
        workbench
            .analyser
            .with_value(|a| a.export(&log, &config, (format, with_truth), done));
    };
    let choose = move |ev: leptos::ev::Event| {
        let chosen = ExportFormat::from_extension(&event_target_value(&ev));
        format.set(chosen.unwrap_or(ExportFormat::Csv));
    };
    let options =
        ExportFormat::ALL.map(|f| view! { <option value=f.extension()>{f.label()}</option> });
    view! {
        <button type="button" id="export-result" disabled=move || busy.get() || workbench.log.with(Option::is_none)
            on:click=export>{move || if busy.get() { "Exporting…" } else { "Export result" }}</button>
        <select id="export-format" aria-label="result file format" on:change=choose>{options}</select>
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
            panels: Some(workbench.channel_layout.get_untracked()),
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
    let copied = RwSignal::new(false);
    let copy = move |_| {
        let clipboard = web_sys::window().map(|w| w.navigator().clipboard());
        if let Some(clipboard) = clipboard {
            // The promise is the browser's; the button says it was asked.
            let _ = clipboard.write_text(&link.get_untracked());
            copied.set(true);
        }
    };
    view! {
        <button type="button" id="share" on:click=move |ev| { copied.set(false); share_now(ev) }>"Share link"</button>
        <input id="share-link" type="text" readonly aria-label="share link"
            hidden=move || link.get().is_empty() prop:value=move || link.get()
            title=hint on:focus=|ev| {
                let input: web_sys::HtmlInputElement = event_target(&ev);
                input.select();
            } />
        <button type="button" id="copy-share-link" hidden=move || link.get().is_empty()
            on:click=copy>{move || if copied.get() { "Copied" } else { "Copy" }}</button>
        <span class="hint" id="share-hint" hidden=move || link.get().is_empty()>{hint}</span>
    }
}
