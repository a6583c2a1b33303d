//! The vehicle's parameters. The wheelbase and the CG's distance to the front axle set
//! the distance to the rear axle.

use leptos::prelude::*;
use roadid_core::Config;

use crate::domain::parameters::bounds;
use crate::ui::number::NumberField;

/// One vehicle number: its id, label, field (for the core's bounds) and access.
type Field = (
    &'static str,
    &'static str,
    &'static str,
    fn(&Config) -> f64,
    fn(&mut Config, f64),
);

const FIELDS: [Field; 7] = [
    (
        "mass",
        "mass [kg]",
        "mass_kg",
        |c| c.vehicle.mass_kg,
        |c, x| c.vehicle.mass_kg = x,
    ),
    (
        "wheelbase",
        "wheelbase [m] (l_r follows)",
        "wheelbase_m",
        |c| c.vehicle.wheelbase_m,
        |c, x| {
            c.vehicle.wheelbase_m = x;
            c.vehicle.cg_to_rear_axle_m = x - c.vehicle.cg_to_front_axle_m;
        },
    ),
    (
        "cg-front",
        "CG to front axle l_f [m] (l_r follows)",
        "cg_to_front_axle_m",
        |c| c.vehicle.cg_to_front_axle_m,
        |c, x| {
            c.vehicle.cg_to_front_axle_m = x;
            c.vehicle.cg_to_rear_axle_m = c.vehicle.wheelbase_m - x;
        },
    ),
    (
        "cg-height",
        "CG height [m]",
        "cg_height_m",
        |c| c.vehicle.cg_height_m,
        |c, x| c.vehicle.cg_height_m = x,
    ),
    (
        "wheel-radius",
        "wheel radius [m]",
        "wheel_radius_m",
        |c| c.vehicle.wheel_radius_m,
        |c, x| c.vehicle.wheel_radius_m = x,
    ),
    (
        "wheel-inertia",
        "wheel inertia [kg·m²]",
        "wheel_inertia_kg_m2",
        |c| c.vehicle.wheel_inertia_kg_m2,
        |c, x| c.vehicle.wheel_inertia_kg_m2 = x,
    ),
    (
        "rolling",
        "rolling resistance f_r",
        "rolling_resistance_coeff",
        |c| c.vehicle.rolling_resistance_coeff,
        |c, x| c.vehicle.rolling_resistance_coeff = x,
    ),
];

#[component]
pub fn VehiclePanel() -> impl IntoView {
    let fields = FIELDS.map(|(id, label, field, get, set)| {
        view! {
            <label for=id>{label}</label>
            <NumberField id=id.to_string() label=label.to_string()
                bounds=bounds("vehicle", field) get=get set=set />
        }
    });
    view! {
        <fieldset>
            <legend>"Vehicle"</legend>
            {fields.into_iter().collect_view()}
        </fieldset>
    }
}
