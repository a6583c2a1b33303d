//! The one way the page edits a number of the configuration.

use leptos::prelude::*;
use roadid_core::bounds::{bounds_of, Bounds};
use roadid_core::Config;

use crate::domain::fields::{in_page_words, Field};
use crate::domain::parameters::edit_number;
use crate::ui::workbench::use_workbench;

/// A number of the configuration, typed as text. It is written only if it is a number
/// within `bounds` (the core's for its field, [`roadid_core::bounds::bounds_of`]) and
/// the configuration it makes passes the core's validation; otherwise the field is marked
/// invalid, the reason shows beside it in the page's words
/// ([`crate::domain::fields::in_page_words`]), and the configuration in use stays. Each
/// field keeps its own reason, so two refused fields both say why. Once the configuration
/// changes (any edit, undo, an import) the field shows its value and is no longer marked.
#[component]
pub fn NumberField(
    id: String,
    label: String,
    bounds: Option<Bounds>,
    get: impl Fn(&Config) -> f64 + Copy + Send + Sync + 'static,
    set: impl Fn(&mut Config, f64) + Copy + 'static,
) -> impl IntoView {
    let workbench = use_workbench();
    let refused = RwSignal::new(None::<String>);
    let name = label.clone();
    let on_change = move |ev: leptos::ev::Event| {
        let config = workbench.config.get_untracked();
        match edit_number(&config, &name, &event_target_value(&ev), bounds, set) {
            Ok(next) => {
                workbench.apply(Ok(next));
            }
            Err(e) => refused.set(Some(in_page_words(&e))),
        }
    };
    // Any change of the configuration shows its value here, which is valid.
    Effect::new(move |_| {
        workbench.config.track();
        refused.set(None);
    });
    let value = move || workbench.config.with(|c| get(c)).to_string();
    let invalid = move || refused.with(Option::is_some);
    let reason_id = format!("{id}-error");
    view! {
        <input id=id type="text" inputmode="decimal" prop:value=value aria-label=label
            aria-invalid=move || invalid().to_string() class:invalid=invalid
            aria-describedby=reason_id.clone() on:change=on_change />
        <span class="field-error" id=reason_id role="alert" hidden=move || !invalid()>
            {move || refused.get()}
        </span>
    }
}

/// `fields` of the configuration's `section`, each a label and a [`NumberField`].
pub fn number_fields(section: &'static str, fields: &[Field]) -> impl IntoView {
    let fields = fields.iter().map(|f| {
        let unit = (!f.unit.is_empty()).then(|| view! { " "<span class="unit">{f.unit}</span> });
        view! {
            <label for=f.id>{f.label}{unit}</label>
            <NumberField id=f.id.to_string() label=f.label.to_string()
                bounds=bounds_of(section, f.key) get=f.get set=f.set />
        }
    });
    fields.collect_view()
}
