//! Truth the engineer knows about the open log: time ranges of a known road, or of a known
//! μmax only, marked from the plot's view, listed, their ends edited, deleted, opened from
//! and saved to a `STEM.truth.json` file (what `roadid --truth FILE` reads). The metrics and
//! the tuning panel score against them.

use leptos::prelude::*;
use roadid_io::{read_truth_marks, write_truth_marks};

use crate::browser::{download, files};
use crate::domain::export::download_stem;
use crate::domain::truth::{describe, with_times, Known};
use crate::error::WebError;
use crate::ui::workbench::{use_workbench, Workbench};

#[component]
pub fn TruthPanel() -> impl IntoView {
    let workbench = use_workbench();
    let road = RwSignal::new(String::new());
    let mu_max = RwSignal::new(String::new());
    let roads = move || {
        workbench
            .config
            .with(|c| c.roads.iter().map(|r| r.name.clone()).collect::<Vec<_>>())
    };
    let options = move || {
        roads()
            .into_iter()
            .map(|r| view! { <option value=Known::choice(Some(&r))>{r.clone()}</option> })
            .collect_view()
    };
    let chosen = move || {
        let chosen = road.get();
        if chosen.is_empty() {
            Known::choice(roads().first().map(String::as_str))
        } else {
            chosen
        }
    };
    let mark = move |between_cursors: bool| {
        let typed = mu_max.get_untracked();
        match Known::of_choice(&chosen(), &typed) {
            Some(known) => workbench.mark_view(&known, between_cursors),
            None => workbench.fail(WebError::NotANumber {
                label: "known μmax".into(),
                text: typed,
            }),
        }
    };
    let by_mu = move || chosen() == Known::choice(None);
    let list = move || {
        let marks = workbench.marks.get().marks;
        marks
            .iter()
            .enumerate()
            .map(|(i, m)| {
                view! {
                    <li>{describe(m)} " "
                        {end_field(workbench, i, m.from_s, false)} "–" {end_field(workbench, i, m.to_s, true)} " s "
                        <button type="button" aria-label=format!("delete mark {}", i + 1)
                            on:click=move |_| delete(workbench, i)>"Delete"</button>
                    </li>
                }
            })
            .collect_view()
    };
    view! {
        <fieldset id="truth">
            <legend>"Known roads"</legend>
            <label for="mark-road">"The plot's view (zoom to it, or pick a segment), or A–B, is"</label>
            <select id="mark-road" on:change=move |ev| road.set(event_target_value(&ev))>
                {options}
                <option value=Known::choice(None)>"a μmax only (no road of the table)"</option>
            </select>
            <label for="mark-mu-max" hidden=move || !by_mu()>"its μmax"</label>
            <input id="mark-mu-max" type="text" inputmode="decimal" hidden=move || !by_mu()
                prop:value=move || mu_max.get() on:input=move |ev| mu_max.set(event_target_value(&ev)) />
            <button type="button" id="mark-view" on:click=move |_| mark(false)>"Mark"</button>
            <button type="button" id="mark-cursors" on:click=move |_| mark(true)
                disabled=move || workbench.cursor_a.get().is_none() || workbench.cursor_b.get().is_none()
                title="the range from cursor A (click) to cursor B (shift-click)">"Mark A–B"</button>
            <ul id="marks" aria-label="Time ranges of known road">{list}</ul>
            <div class="buttons">
                <label for="truth-file">"Open a truth file"</label>
                <input id="truth-file" type="file" accept=".json,application/json" on:change=move |ev| open(workbench, &ev) />
                <button type="button" id="save-truth" on:click=move |_| save(workbench)>"Save truth file"</button>
            </div>
        </fieldset>
    }
}

/// A mark's start (or, `end`, its end) as a field: a new time moves it.
fn end_field(workbench: Workbench, index: usize, at_s: f64, end: bool) -> impl IntoView {
    let (id, what) = if end {
        ("to", "end")
    } else {
        ("from", "start")
    };
    let change = move |ev: leptos::ev::Event| {
        let text = event_target_value(&ev);
        let Ok(t) = text.trim().parse::<f64>() else {
            let label = format!("mark {} {what} [s]", index + 1);
            return workbench.fail(WebError::NotANumber { label, text });
        };
        let marks = workbench.marks.get_untracked();
        let Some(m) = marks.marks.get(index) else {
            return;
        };
        let (from_s, to_s) = if end { (m.from_s, t) } else { (t, m.to_s) };
        workbench.set_marks(with_times(&marks, index, from_s, to_s));
    };
    view! {
        <input class="mark-time" id=format!("mark-{index}-{id}") type="text" inputmode="decimal"
            aria-label=format!("mark {} {what} [s]", index + 1) prop:value=format!("{at_s:.3}")
            on:change=change />
    }
}

fn delete(workbench: Workbench, index: usize) {
    let mut marks = workbench.marks.get_untracked();
    if index < marks.marks.len() {
        marks.marks.remove(index);
        workbench.set_marks(marks);
    }
}

fn open(workbench: Workbench, ev: &leptos::ev::Event) {
    let Some(file) = files::chosen_file(ev) else {
        return;
    };
    leptos::task::spawn_local(async move {
        let name = file.name();
        let roads = workbench.config.with_untracked(|c| c.roads.clone());
        let read = files::read_text(file)
            .await
            .and_then(|text| Ok(read_truth_marks(&text, &name, &roads)?));
        match read {
            Ok(marks) => workbench.set_marks(marks),
            Err(e) => workbench.fail(e),
        }
    });
}

/// Offers the marks as `STEM.truth.json`, STEM the log's file name without its extension.
fn save(workbench: Workbench) {
    let source = workbench
        .log
        .with_untracked(|l| l.as_ref().map(|l| l.source.clone()));
    let source = source.unwrap_or_default();
    let stem = download_stem(&source);
    let text = workbench.marks.with_untracked(write_truth_marks);
    if let Err(e) = download::download(
        "truth file",
        &format!("{stem}.truth.json"),
        &text,
        "application/json",
    ) {
        workbench.fail(e);
    }
}
