//! The vehicle's parameters. The wheelbase and the CG's distance to the front axle set
//! the distance to the rear axle.

use leptos::prelude::*;

use crate::domain::fields::VEHICLE;
use crate::ui::number::number_fields;

#[component]
pub fn VehiclePanel() -> impl IntoView {
    view! {
        <fieldset>
            <legend>"Vehicle"</legend>
            {number_fields("vehicle", &VEHICLE)}
        </fieldset>
    }
}
