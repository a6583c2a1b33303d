//! The estimator's parameters: the RLS's forgetting (τ, or λ per sample where τ is 0), T,
//! the minimum slip, the ambiguity gate, the minimum speed, the plausibility rules' band
//! width and force-balance tolerance, and the switches (the torque's timing among them).

use leptos::prelude::*;
use roadid_core::Config;

use crate::domain::fields::ESTIMATOR;
use crate::domain::parameters::edit;
use crate::ui::number::number_fields;
use crate::ui::workbench::use_workbench;

#[component]
pub fn EstimatorPanel() -> impl IntoView {
    view! {
        <fieldset>
            <legend>"Estimator"</legend>
            {number_fields("estimator", &ESTIMATOR)}
            <Switch id="continuous" label=switch_name("continuous_mu_max")
                get=|c| c.estimator.continuous_mu_max set=|c, on| c.estimator.continuous_mu_max = on />
            <Switch id="full-window" label=switch_name("require_full_window")
                get=|c| c.estimator.require_full_window set=|c, on| c.estimator.require_full_window = on />
            <Switch id="plausibility" label=switch_name("plausibility_rules")
                get=|c| c.estimator.plausibility_rules set=|c, on| c.estimator.plausibility_rules = on />
            <Switch id="torque-timing" label=switch_name("adapt_torque_timing")
                get=|c| c.estimator.adapt_torque_timing set=|c, on| c.estimator.adapt_torque_timing = on />
        </fieldset>
    }
}

/// The name the core gives an estimator switch ([`roadid_core::bounds::SWITCHES`]), as
/// its messages and the report say it; the key itself if the core has none.
fn switch_name(key: &'static str) -> &'static str {
    roadid_core::bounds::name_of("estimator", key).unwrap_or(key)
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
