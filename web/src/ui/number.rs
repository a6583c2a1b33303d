//! The one way the page edits a number of the configuration.

use leptos::prelude::*;
use roadid_core::bounds::{bounds_of, Bounds};
use roadid_core::Config;

use crate::domain::parameters::edit_number;
use crate::ui::workbench::use_workbench;

/// A number of the configuration, typed as text. It is written only if it is a number
/// within `bounds` (the core's for its field, [`roadid_core::bounds::bounds_of`]) and
/// the configuration it makes passes the core's validation; otherwise the field is marked
/// invalid, the error shows, and the configuration in use stays. Once the configuration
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
    let invalid = RwSignal::new(false);
    let name = label.clone();
    let on_change = move |ev: leptos::ev::Event| {
        let config = workbench.config.get_untracked();
        let next = edit_number(&config, &name, &event_target_value(&ev), bounds, set);
        invalid.set(!workbench.apply(next));
    };
    // Any change of the configuration shows its value here, which is valid.
    Effect::new(move |_| {
        workbench.config.track();
        invalid.set(false);
    });
    let value = move || workbench.config.with(|c| get(c)).to_string();
    view! {
        <input id=id type="text" inputmode="decimal" prop:value=value aria-label=label
            aria-invalid=move || invalid.get().to_string() class:invalid=move || invalid.get()
            on:change=on_change />
    }
}

/// One number of a configuration section, as a panel lists it: its element id, its label
/// and unit, its key in the section (for the core's bounds), and how to read and write it.
pub struct Field {
    pub id: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub key: &'static str,
    pub get: fn(&Config) -> f64,
    pub set: fn(&mut Config, f64),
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
