//! Truth the engineer knows about the open log: time ranges of a known road, marked from
//! the plot's view, listed, deleted, opened from and saved to a `STEM.truth.json` file
//! (what `roadid --truth FILE` reads). The metrics and the tuning panel score against them.

use leptos::prelude::*;
use roadid_io::{read_truth_marks, write_truth_marks};

use crate::browser::{download, files};
use crate::domain::truth::describe;
use crate::ui::workbench::{use_workbench, Workbench};

#[component]
pub fn TruthPanel() -> impl IntoView {
    let workbench = use_workbench();
    let road = RwSignal::new(String::new());
    let roads = move || {
        workbench
            .config
            .with(|c| c.roads.iter().map(|r| r.name.clone()).collect::<Vec<_>>())
    };
    let options = move || {
        roads()
            .into_iter()
            .map(|r| view! { <option value=r.clone()>{r.clone()}</option> })
            .collect_view()
    };
    let mark = move |_| {
        let chosen = road.get_untracked();
        let name = if chosen.is_empty() {
            roads().into_iter().next().unwrap_or_default()
        } else {
            chosen
        };
        workbench.mark_view(&name);
    };
    let list = move || {
        let marks = workbench.marks.get().marks;
        marks
            .iter()
            .enumerate()
            .map(|(i, m)| {
                view! {
                    <li>{describe(m)} " "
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
            <label for="mark-road">"The plot's view (zoom to it, or pick a segment) is"</label>
            <select id="mark-road" on:change=move |ev| road.set(event_target_value(&ev))>{options}</select>
            <button type="button" id="mark-view" on:click=mark>"Mark"</button>
            <ul id="marks" aria-label="Time ranges of known road">{list}</ul>
            <div class="buttons">
                <label for="truth-file">"Open a truth file"</label>
                <input id="truth-file" type="file" accept=".json,application/json" on:change=move |ev| open(workbench, &ev) />
                <button type="button" id="save-truth" on:click=move |_| save(workbench)>"Save truth file"</button>
            </div>
        </fieldset>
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
    let name = source.strip_prefix("scenario ").unwrap_or(&source);
    let stem = name.rsplit_once('.').map_or(name, |(stem, _)| stem);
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
