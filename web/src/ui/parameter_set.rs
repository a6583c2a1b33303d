//! Undo and redo, named parameter sets in `localStorage` (each with the truth marks of the
//! open file, restored when the set is loaded on that file), and the parameter set as a
//! file: JSON (the format of `roadid config default`), DCM or CDFX, exported by the same
//! code as `roadid config export`. An imported DCM or CDFX file changes the parameters it
//! names; a report gives the configuration it was made with.

use leptos::prelude::*;
use roadid_exchange::Format;

use crate::browser::{download, files, storage};
use crate::domain::parameters::set_key;
use crate::domain::truth::SetMarks;
use crate::error::WebError;
use crate::ui::workbench::{use_workbench, Workbench};

#[component]
pub fn ParameterSetPanel() -> impl IntoView {
    let workbench = use_workbench();
    let export = move |format: Format, file: &str| {
        let written = roadid_exchange::export(&workbench.config.get_untracked(), format)
            .map_err(|e| WebError::Export(Box::new(e)))
            .and_then(|text| download::download("export", file, &text, download::mime_of(format)));
        if let Err(e) = written {
            workbench.fail(e);
        }
    };
    let import = move |ev: leptos::ev::Event| {
        let Some(file) = files::chosen_file(&ev) else {
            return;
        };
        leptos::task::spawn_local(async move {
            let name = file.name();
            let read = files::read_text(file).await.and_then(|text| {
                let current = workbench.config.get_untracked();
                Ok(roadid_report::html::read_parameter_file(
                    &current, &name, &text,
                )?)
            });
            workbench.apply(read);
        });
    };
    let undo = workbench.undo;
    view! {
        <fieldset>
            <legend>"Parameter set"</legend>
            <NamedSets />
            <div class="buttons">
                <button type="button" id="undo" disabled=move || !undo.with(|u| u.can_undo())
                    on:click=move |_| workbench.step(true)>"undo"</button>
                <button type="button" id="redo" disabled=move || !undo.with(|u| u.can_redo())
                    on:click=move |_| workbench.step(false)>"redo"</button>
            </div>
            <div class="buttons">
                <button type="button" id="export-config" on:click=move |_| export(Format::Json, "roadid-parameters.json")>"export JSON"</button>
                <button type="button" id="export-dcm" on:click=move |_| export(Format::Dcm, "roadid-parameters.dcm")>"export DCM"</button>
                <button type="button" id="export-cdfx" on:click=move |_| export(Format::Cdfx, "roadid-parameters.cdfx")>"export CDFX"</button>
            </div>
            <label for="import-config">"Import a parameter set (JSON, DCM, CDFX, or a roadid report)"</label>
            <input id="import-config" type="file" accept=".json,.dcm,.DCM,.cdfx,.CDFX,.xml,.html,application/json" on:change=import />
        </fieldset>
    }
}

/// The current set saved under a name, and a saved one loaded or deleted.
#[component]
fn NamedSets() -> impl IntoView {
    let workbench = use_workbench();
    let names = RwSignal::new(storage::stored_set_names());
    let name = RwSignal::new(String::new());
    let chosen = RwSignal::new(String::new());
    let save = move |_| {
        if let Err(e) = save_set(workbench, &name.get_untracked()) {
            return workbench.fail(e);
        }
        names.set(storage::stored_set_names());
        chosen.set(name.get_untracked().trim().to_string());
        workbench.clear_error();
    };
    let load = move |_| {
        let Some(key) = set_key(&chosen.get_untracked()) else {
            return;
        };
        let text = storage::load(&key).unwrap_or_default();
        let source = format!("parameter set {:?}", chosen.get_untracked());
        let loaded =
            workbench.apply(roadid_io::read_config(&text, &source).map_err(WebError::from));
        if loaded {
            restore_marks(workbench, &chosen.get_untracked());
        }
    };
    let delete = move |_| {
        if let Some(key) = set_key(&chosen.get_untracked()) {
            storage::remove(&key);
            storage::remove(&SetMarks::storage_key(&chosen.get_untracked()));
        }
        names.set(storage::stored_set_names());
        chosen.set(String::new());
    };
    let options = move || {
        let options = names.get().into_iter().map(|n| {
            let selected = n == chosen.get();
            view! { <option value=n.clone() selected=selected>{n.clone()}</option> }
        });
        options.collect_view()
    };
    view! {
        <div class="buttons">
            <input id="set-name" type="text" placeholder="name" aria-label="name of the parameter set"
                prop:value=move || name.get() on:input=move |ev| name.set(event_target_value(&ev)) />
            <button type="button" id="save-set" on:click=save>"save"</button>
        </div>
        <div class="buttons">
            <select id="sets" aria-label="saved parameter sets" on:change=move |ev| chosen.set(event_target_value(&ev))>
                <option value="" selected=move || chosen.get().is_empty()>"saved sets…"</option>
                {options}
            </select>
            <button type="button" id="load-set" on:click=load>"load"</button>
            <button type="button" id="delete-set" on:click=delete>"delete"</button>
        </div>
    }
}

/// Saves the configuration in use under `name`, and the open file's truth marks with it
/// (a scenario's, which has no file, are not kept).
fn save_set(workbench: Workbench, name: &str) -> Result<(), WebError> {
    let key = set_key(name).ok_or(WebError::UnnamedSet)?;
    // Where storage refuses, the set is not kept; the list below shows what is.
    storage::save(
        &key,
        &roadid_io::write_config(&workbench.config.get_untracked()),
    );
    let sha = workbench
        .log
        .with_untracked(|l| l.as_ref().and_then(|l| l.sha256.clone()));
    let marks = workbench.marks.get_untracked();
    let marks_key = SetMarks::storage_key(name);
    match sha {
        Some(log_sha256) if !marks.marks.is_empty() => {
            let saved = SetMarks { log_sha256, marks };
            storage::save(
                &marks_key,
                &serde_json::to_string(&saved).unwrap_or_default(),
            );
        }
        _ => storage::remove(&marks_key),
    }
    Ok(())
}

/// The marks saved with the set `name`, if the open file is the one they were marked on.
fn restore_marks(workbench: Workbench, name: &str) {
    let saved = storage::load(&SetMarks::storage_key(name))
        .and_then(|text| serde_json::from_str::<SetMarks>(&text).ok());
    let sha = workbench
        .log
        .with_untracked(|l| l.as_ref().and_then(|l| l.sha256.clone()));
    if let Some(marks) = saved.and_then(|s| s.for_log(sha.as_deref())) {
        workbench.set_marks(marks);
    }
}
