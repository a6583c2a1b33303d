//! The estimator's parameters: the RLS's forgetting (τ, or λ per sample where τ is 0), T,
//! the minimum slip, the ambiguity gate, the minimum speed, the plausibility rules' band
//! width and force-balance tolerance, and the switches.

use leptos::prelude::*;
use roadid_core::Config;

use crate::domain::parameters::edit;
use crate::ui::number::{number_fields, Field};
use crate::ui::workbench::use_workbench;

const FIELDS: [Field; 8] = [
    Field {
        id: "forgetting-time",
        label: "forgetting time τ (0: λ per sample below)",
        unit: "s",
        key: "forgetting_time_s",
        get: |c| c.estimator.forgetting_time_s,
        set: |c, v| c.estimator.forgetting_time_s = v,
    },
    Field {
        id: "forgetting-factor",
        label: "forgetting factor λ",
        unit: "",
        key: "forgetting_factor",
        get: |c| c.estimator.forgetting_factor,
        set: |c, v| c.estimator.forgetting_factor = v,
    },
    Field {
        id: "window",
        label: "window T",
        unit: "s",
        key: "window_s",
        get: |c| c.estimator.window_s,
        set: |c, v| c.estimator.window_s = v,
    },
    Field {
        id: "min-slip",
        label: "minimum slip",
        unit: "",
        key: "min_slip",
        get: |c| c.estimator.min_slip,
        set: |c, v| c.estimator.min_slip = v,
    },
    Field {
        id: "min-confidence",
        label: "ambiguity gate (min. confidence)",
        unit: "",
        key: "min_confidence",
        get: |c| c.estimator.min_confidence,
        set: |c, v| c.estimator.min_confidence = v,
    },
    Field {
        id: "min-speed",
        label: "minimum speed",
        unit: "m/s",
        key: "min_speed_m_s",
        get: |c| c.estimator.min_speed_m_s,
        set: |c, v| c.estimator.min_speed_m_s = v,
    },
    Field {
        id: "max-band-width",
        label: "widest μmax band identified (0: any)",
        unit: "",
        key: "max_band_width",
        get: |c| c.estimator.max_band_width,
        set: |c, v| c.estimator.max_band_width = v,
    },
    Field {
        id: "force-balance",
        label: "force-balance tolerance (0: off)",
        unit: "",
        key: "force_balance_tolerance",
        get: |c| c.estimator.force_balance_tolerance,
        set: |c, v| c.estimator.force_balance_tolerance = v,
    },
];

#[component]
pub fn EstimatorPanel() -> impl IntoView {
    view! {
        <fieldset>
            <legend>"Estimator"</legend>
            {number_fields("estimator", &FIELDS)}
            <Switch id="continuous" label="continuous μmax (k·μmax)"
                get=|c| c.estimator.continuous_mu_max set=|c, on| c.estimator.continuous_mu_max = on />
            <Switch id="full-window" label="identify from a full window only"
                get=|c| c.estimator.require_full_window set=|c, on| c.estimator.require_full_window = on />
            <Switch id="plausibility" label="act on the plausibility flags"
                get=|c| c.estimator.plausibility_rules set=|c, on| c.estimator.plausibility_rules = on />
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
