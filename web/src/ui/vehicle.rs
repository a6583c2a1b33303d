//! The vehicle's parameters. The wheelbase and the CG's distance to the front axle set
//! the distance to the rear axle.

use leptos::prelude::*;

use crate::ui::number::{number_fields, Field};

const FIELDS: [Field; 8] = [
    Field {
        id: "mass",
        label: "mass [kg]",
        unit: "",
        key: "mass_kg",
        get: |c| c.vehicle.mass_kg,
        set: |c, x| c.vehicle.mass_kg = x,
    },
    Field {
        id: "wheelbase",
        label: "wheelbase [m] (l_r follows)",
        unit: "",
        key: "wheelbase_m",
        get: |c| c.vehicle.wheelbase_m,
        set: |c, x| {
            c.vehicle.wheelbase_m = x;
            c.vehicle.cg_to_rear_axle_m = x - c.vehicle.cg_to_front_axle_m;
        },
    },
    Field {
        id: "cg-front",
        label: "CG to front axle l_f [m] (l_r follows)",
        unit: "",
        key: "cg_to_front_axle_m",
        get: |c| c.vehicle.cg_to_front_axle_m,
        set: |c, x| {
            c.vehicle.cg_to_front_axle_m = x;
            c.vehicle.cg_to_rear_axle_m = c.vehicle.wheelbase_m - x;
        },
    },
    Field {
        id: "cg-height",
        label: "CG height [m]",
        unit: "",
        key: "cg_height_m",
        get: |c| c.vehicle.cg_height_m,
        set: |c, x| c.vehicle.cg_height_m = x,
    },
    Field {
        id: "wheel-radius",
        label: "wheel radius [m]",
        unit: "",
        key: "wheel_radius_m",
        get: |c| c.vehicle.wheel_radius_m,
        set: |c, x| c.vehicle.wheel_radius_m = x,
    },
    Field {
        id: "wheel-inertia",
        label: "wheel inertia [kg·m²]",
        unit: "",
        key: "wheel_inertia_kg_m2",
        get: |c| c.vehicle.wheel_inertia_kg_m2,
        set: |c, x| c.vehicle.wheel_inertia_kg_m2 = x,
    },
    Field {
        id: "rolling",
        label: "rolling resistance f_r",
        unit: "",
        key: "rolling_resistance_coeff",
        get: |c| c.vehicle.rolling_resistance_coeff,
        set: |c, x| c.vehicle.rolling_resistance_coeff = x,
    },
    Field {
        id: "drag-area",
        label: "drag area C_d·A [m²] (force balance)",
        unit: "",
        key: "drag_area_m2",
        get: |c| c.vehicle.drag_area_m2,
        set: |c, x| c.vehicle.drag_area_m2 = x,
    },
];

#[component]
pub fn VehiclePanel() -> impl IntoView {
    view! {
        <fieldset>
            <legend>"Vehicle"</legend>
            {number_fields("vehicle", &FIELDS)}
        </fieldset>
    }
}
