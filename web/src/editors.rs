//! Editors of the configuration: the road table and the vehicle. Every edit goes through
//! [`crate::state::edit`], so an invalid value never reaches the core and the page keeps
//! the last valid configuration (and its result) while it shows why.

use leptos::prelude::*;
use roadid_core::{paper_road_table, Config, Road};
use roadid_exchange::Format;

use crate::state::{edit, parse_parameter, set_key, set_name, History};

/// A text input for one number of the configuration; `apply` writes it into a candidate.
#[component]
pub fn ConfigNumber(
    id: String,
    label: String,
    value: Signal<f64>,
    config: RwSignal<Config>,
    error: RwSignal<Option<String>>,
    apply: impl Fn(&mut Config, f64) + Copy + 'static,
) -> impl IntoView {
    let invalid = RwSignal::new(false);
    let name = label.clone();
    let on_change = move |ev: leptos::ev::Event| {
        let result = parse_parameter(&name, &event_target_value(&ev), (f64::MIN, f64::MAX))
            .and_then(|v| edit(&config.get_untracked(), |c| apply(c, v)));
        match result {
            Ok(next) => {
                invalid.set(false);
                error.set(None);
                config.set(next);
            }
            Err(e) => {
                invalid.set(true);
                error.set(Some(e));
            }
        }
    };
    view! {
        <input id=id type="text" inputmode="decimal" prop:value=move || value.get().to_string() aria-label=label
            aria-invalid=move || invalid.get().to_string() class:invalid=move || invalid.get()
            on:change=on_change />
    }
}

#[component]
pub fn RoadPanel(config: RwSignal<Config>, error: RwSignal<Option<String>>) -> impl IntoView {
    let change = move |f: Box<dyn FnOnce(&mut Config)>| match edit(&config.get_untracked(), f) {
        Ok(next) => {
            error.set(None);
            config.set(next);
        }
        Err(e) => error.set(Some(e)),
    };
    let rows = move || {
        let roads = config.get().roads;
        roads
            .into_iter()
            .enumerate()
            .map(|(i, road)| {
                let peak = road.peak();
                let n = i + 1;
                view! {
                    <tr data-road=i.to_string()>
                        <td><input type="text" value=road.name.clone() aria-label=format!("road {n} name")
                            on:change=move |ev| {
                                let name = event_target_value(&ev);
                                change(Box::new(move |c| if let Some(r) = c.roads.get_mut(i) { r.name = name }))
                            } /></td>
                        <td><ConfigNumber id=format!("road-{i}-c1") label=format!("road {n} c1") value=Signal::stored(road.c1)
                            config=config error=error apply=move |c: &mut Config, v| { if let Some(r) = c.roads.get_mut(i) { r.c1 = v } } /></td>
                        <td><ConfigNumber id=format!("road-{i}-c2") label=format!("road {n} c2") value=Signal::stored(road.c2)
                            config=config error=error apply=move |c: &mut Config, v| { if let Some(r) = c.roads.get_mut(i) { r.c2 = v } } /></td>
                        <td><ConfigNumber id=format!("road-{i}-c3") label=format!("road {n} c3") value=Signal::stored(road.c3)
                            config=config error=error apply=move |c: &mut Config, v| { if let Some(r) = c.roads.get_mut(i) { r.c3 = v } } /></td>
                        <td class="derived mu-max">{format!("{:.3}", peak.mu_max)}</td>
                        <td class="derived s-op">{format!("{:.3}", peak.optimal_slip)}</td>
                        <td class="actions">
                            <button type="button" aria-label=format!("move road {n} up") disabled=i == 0
                                on:click=move |_| change(Box::new(move |c| c.roads.swap(i, i.saturating_sub(1))))>"↑"</button>
                            <button type="button" aria-label=format!("remove road {n}")
                                on:click=move |_| change(Box::new(move |c| { c.roads.remove(i); }))>"✕"</button>
                        </td>
                    </tr>
                }
            })
            .collect_view()
    };
    view! {
        <fieldset>
            <legend>"Road table"</legend>
            <table id="roads" class="roads">
                <thead><tr><th>"name"</th><th>"c1"</th><th>"c2"</th><th>"c3"</th><th>"μmax"</th><th>"s_op"</th><th></th></tr></thead>
                <tbody>{rows}</tbody>
            </table>
            <button type="button" id="add-road" on:click=move |_| change(Box::new(|c| {
                let name = format!("road {}", c.roads.len() + 1);
                c.roads.push(Road::new(name, 1.0, 25.0, 0.5));
            }))>"add road"</button>
            <button type="button" id="reset-roads" on:click=move |_| change(Box::new(|c| c.roads = paper_road_table()))>
                "reset to paper"</button>
        </fieldset>
    }
}

#[component]
pub fn VehiclePanel(config: RwSignal<Config>, error: RwSignal<Option<String>>) -> impl IntoView {
    let field = |id: &str, label: &str, get: fn(&Config) -> f64, apply: fn(&mut Config, f64)| {
        let value = Signal::derive(move || get(&config.get()));
        view! {
            <label for=id.to_string()>{label.to_string()}</label>
            <ConfigNumber id=id.to_string() label=label.to_string() value=value config=config error=error apply=apply />
        }
    };
    view! {
        <fieldset>
            <legend>"Vehicle"</legend>
            {field("mass", "mass [kg]", |c| c.vehicle.mass_kg, |c, x| c.vehicle.mass_kg = x)}
            {field("wheelbase", "wheelbase [m] (l_r follows)", |c| c.vehicle.wheelbase_m, |c, x| {
                c.vehicle.wheelbase_m = x;
                c.vehicle.cg_to_rear_axle_m = x - c.vehicle.cg_to_front_axle_m;
            })}
            {field("cg-front", "CG to front axle l_f [m] (l_r follows)", |c| c.vehicle.cg_to_front_axle_m, |c, x| {
                c.vehicle.cg_to_front_axle_m = x;
                c.vehicle.cg_to_rear_axle_m = c.vehicle.wheelbase_m - x;
            })}
            {field("cg-height", "CG height [m]", |c| c.vehicle.cg_height_m, |c, x| c.vehicle.cg_height_m = x)}
            {field("wheel-radius", "wheel radius [m]", |c| c.vehicle.wheel_radius_m, |c, x| c.vehicle.wheel_radius_m = x)}
            {field("wheel-inertia", "wheel inertia [kg·m²]", |c| c.vehicle.wheel_inertia_kg_m2, |c, x| c.vehicle.wheel_inertia_kg_m2 = x)}
            {field("rolling", "rolling resistance f_r", |c| c.vehicle.rolling_resistance_coeff, |c, x| c.vehicle.rolling_resistance_coeff = x)}
        </fieldset>
    }
}

/// Undo and redo over every applied configuration, and the parameter set as a file: JSON
/// (the format of `roadid config default`), DCM or CDFX, exported by the same code as
/// `roadid config export`. An imported DCM or CDFX file changes the parameters it names.
#[component]
pub fn ParameterSetPanel(
    config: RwSignal<Config>,
    history: RwSignal<History>,
    navigating: StoredValue<bool>,
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    let step = move |back: bool| {
        let current = config.get_untracked();
        let target = history
            .try_update(|h| {
                if back {
                    h.undo(current)
                } else {
                    h.redo(current)
                }
            })
            .flatten();
        if let Some(target) = target {
            navigating.set_value(true);
            config.set(target);
            error.set(None);
        }
    };
    let export = move |format: Format, file: &str| {
        let written = roadid_exchange::export(&config.get_untracked(), format)
            .map_err(|e| e.to_string())
            .and_then(|text| download(file, &text, mime_of(format)));
        if let Err(e) = written {
            error.set(Some(format!("export: {e}")));
        }
    };
    let import = move |ev: leptos::ev::Event| {
        let input: web_sys::HtmlInputElement = event_target(&ev);
        let Some(file) = input.files().and_then(|f| f.get(0)) else {
            return;
        };
        let name = file.name();
        leptos::task::spawn_local(async move {
            let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
            let parsed = text
                .ok()
                .and_then(|t| t.as_string())
                .ok_or_else(|| format!("{name}: the browser could not read the file"))
                .and_then(|t| read_parameter_file(&config.get_untracked(), &name, &t));
            match parsed {
                Ok(next) => {
                    config.set(next);
                    error.set(None);
                }
                Err(e) => error.set(Some(e)),
            }
        });
    };
    // Named sets in localStorage: save the current one under a name, load or delete one.
    let names = RwSignal::new(stored_set_names());
    let name = RwSignal::new(String::new());
    let chosen = RwSignal::new(String::new());
    let save = move |_| {
        let Some(key) = set_key(&name.get_untracked()) else {
            error.set(Some("parameter set: give it a name".into()));
            return;
        };
        if let Some(s) = storage() {
            s.set_item(&key, &roadid_io::write_config(&config.get_untracked()))
                .ok();
        }
        names.set(stored_set_names());
        chosen.set(name.get_untracked().trim().to_string());
        error.set(None);
    };
    let load = move |_| {
        let Some(key) = set_key(&chosen.get_untracked()) else {
            return;
        };
        let text = storage()
            .and_then(|s| s.get_item(&key).ok().flatten())
            .unwrap_or_default();
        match roadid_io::read_config(
            &text,
            &format!("parameter set {:?}", chosen.get_untracked()),
        ) {
            Ok(next) => {
                config.set(next);
                error.set(None);
            }
            Err(e) => error.set(Some(e)),
        }
    };
    let delete = move |_| {
        if let (Some(key), Some(s)) = (set_key(&chosen.get_untracked()), storage()) {
            s.remove_item(&key).ok();
        }
        names.set(stored_set_names());
        chosen.set(String::new());
    };
    view! {
        <fieldset>
            <legend>"Parameter set"</legend>
            <div class="buttons">
                <input id="set-name" type="text" placeholder="name" aria-label="name of the parameter set"
                    prop:value=move || name.get() on:input=move |ev| name.set(event_target_value(&ev)) />
                <button type="button" id="save-set" on:click=save>"save"</button>
            </div>
            <div class="buttons">
                <select id="sets" aria-label="saved parameter sets" on:change=move |ev| chosen.set(event_target_value(&ev))>
                    <option value="" selected=move || chosen.get().is_empty()>"saved sets…"</option>
                    {move || names.get().into_iter().map(|n| {
                        let selected = n == chosen.get();
                        view! { <option value=n.clone() selected=selected>{n.clone()}</option> }
                    }).collect_view()}
                </select>
                <button type="button" id="load-set" on:click=load>"load"</button>
                <button type="button" id="delete-set" on:click=delete>"delete"</button>
            </div>
            <div class="buttons">
                <button type="button" id="undo" disabled=move || !history.get().can_undo() on:click=move |_| step(true)>"undo"</button>
                <button type="button" id="redo" disabled=move || !history.get().can_redo() on:click=move |_| step(false)>"redo"</button>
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

/// The browser's `localStorage`, where it is available.
pub(crate) fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

/// The names of the parameter sets in `localStorage`, sorted.
fn stored_set_names() -> Vec<String> {
    let Some(s) = storage() else {
        return Vec::new();
    };
    let mut names: Vec<String> = (0..s.length().unwrap_or(0))
        .filter_map(|i| s.key(i).ok().flatten())
        .filter_map(|k| set_name(&k).map(str::to_string))
        .collect();
    names.sort();
    names
}

fn mime_of(format: Format) -> &'static str {
    match format {
        Format::Json => "application/json",
        Format::Dcm => "text/plain",
        Format::Cdfx => "application/xml",
    }
}

/// A parameter file the engineer opened: a roadid report (its embedded configuration),
/// JSON, or DCM and CDFX onto the current set.
pub(crate) fn read_parameter_file(
    current: &Config,
    name: &str,
    text: &str,
) -> Result<Config, String> {
    if roadid_report::html::is_report(name, text) {
        roadid_report::html::config_from_report(text, name)
    } else {
        roadid_exchange::import_onto(current, name, text)
    }
}

/// Offers `text` to the user as a file download.
pub(crate) fn download(name: &str, text: &str, mime: &str) -> Result<(), String> {
    use wasm_bindgen::JsCast;
    let parts = js_sys::Array::of1(&wasm_bindgen::JsValue::from_str(text));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)
        .map_err(|_| "the browser refused to make the file".to_string())?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)
        .map_err(|_| "no object URL".to_string())?;
    let anchor: web_sys::HtmlAnchorElement = document()
        .create_element("a")
        .map_err(|_| "no document".to_string())?
        .unchecked_into();
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    web_sys::Url::revoke_object_url(&url).ok();
    Ok(())
}
