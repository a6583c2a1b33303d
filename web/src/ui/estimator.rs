//! The estimator's parameters: λ, T, the minimum slip, the ambiguity gate, the minimum
//! speed, and the two switches.

use leptos::prelude::*;
use roadid_core::Config;

use crate::domain::parameters::{bounds, edit};
use crate::ui::number::NumberField;
use crate::ui::workbench::use_workbench;

/// One estimator number: its id, label, unit, field (for the core's bounds) and access.
type Field = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    fn(&Config) -> f64,
    fn(&mut Config, f64),
);

const FIELDS: [Field; 5] = [
    (
        "forgetting-factor",
        "forgetting factor λ",
        "",
        "forgetting_factor",
        |c| c.estimator.forgetting_factor,
        |c, v| c.estimator.forgetting_factor = v,
    ),
    (
        "window",
        "window T",
        "s",
        "window_s",
        |c| c.estimator.window_s,
        |c, v| c.estimator.window_s = v,
    ),
    (
        "min-slip",
        "minimum slip",
        "",
        "min_slip",
        |c| c.estimator.min_slip,
        |c, v| c.estimator.min_slip = v,
    ),
    (
        "min-confidence",
        "ambiguity gate (min. confidence)",
        "",
        "min_confidence",
        |c| c.estimator.min_confidence,
        |c, v| c.estimator.min_confidence = v,
    ),
    (
        "min-speed",
        "minimum speed",
        "m/s",
        "min_speed_m_s",
        |c| c.estimator.min_speed_m_s,
        |c, v| c.estimator.min_speed_m_s = v,
    ),
];

#[component]
pub fn EstimatorPanel() -> impl IntoView {
    let fields = FIELDS.map(|(id, label, unit, field, get, set)| {
        view! {
            <label for=id>{label}" "<span class="unit">{unit}</span></label>
            <NumberField id=id.to_string() label=label.to_string()
                bounds=bounds("estimator", field) get=get set=set />
        }
    });
    view! {
        <fieldset>
            <legend>"Estimator"</legend>
            {fields.into_iter().collect_view()}
            <Switch id="continuous" label="continuous μmax (k·μmax)"
                get=|c| c.estimator.continuous_mu_max set=|c, on| c.estimator.continuous_mu_max = on />
            <Switch id="full-window" label="identify from a full window only"
                get=|c| c.estimator.require_full_window set=|c, on| c.estimator.require_full_window = on />
        </fieldset>
    }
}

/// A yes/no parameter, edited through the core's validation as every edit is.
#[component]
fn Switch(
    id: &'static str,
    label: &'static str,
    get: fn(&Config) -> bool,
    set: fn(&mut Config, bool),
) -> impl IntoView {
    let workbench = use_workbench();
    let change = move |ev: leptos::ev::Event| {
        let on = event_target_checked(&ev);
        let config = workbench.config.get_untracked();
        workbench.apply(edit(&config, |c| set(c, on)));
    };
    view! {
        <label class="check"><input id=id type="checkbox"
            prop:checked=move || workbench.config.with(get) on:change=change />{label}</label>
    }
}
