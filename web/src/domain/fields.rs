//! The numbers of the configuration as the page names them, and the core's refusals said
//! in those words.
//!
//! Contract:
//! - [`VEHICLE`] and [`ESTIMATOR`] list each number a panel edits: its element id, its
//!   label and unit as the page shows them, its key in the configuration's section (for the
//!   core's bounds), and how to read and write it.
//! - [`in_page_words`] writes an edit's error with the page's label for every field it
//!   names (`CG to rear axle l_r (wheelbase − l_f) [m]`, not `vehicle.cg_to_rear_axle_m`),
//!   its numbers without float noise ([`Shown`]); errors that name no field are the core's
//!   own text.

use roadid_core::bounds::{bounds_of, name_of, Rule, Shown};
use roadid_core::{Config, ConfigError};

use crate::error::WebError;

/// One number of a configuration section, as a panel lists it.
pub struct Field {
    pub id: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub key: &'static str,
    pub get: fn(&Config) -> f64,
    pub set: fn(&mut Config, f64),
}

pub const VEHICLE: [Field; 8] = [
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

pub const ESTIMATOR: [Field; 8] = [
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

/// The page's name of `section.key`, with its unit where the label has none.
pub fn page_name(section: &str, key: &str) -> String {
    let table: &[Field] = match section {
        "vehicle" => &VEHICLE,
        "estimator" => &ESTIMATOR,
        _ => &[],
    };
    match table.iter().find(|f| f.key == key) {
        Some(f) if f.unit.is_empty() => f.label.to_string(),
        Some(f) => format!("{} [{}]", f.label, f.unit),
        // Set by the page from the wheelbase and l_f, never typed.
        None if key == "cg_to_rear_axle_m" => "CG to rear axle l_r (wheelbase − l_f) [m]".into(),
        None => match (name_of(section, key), bounds_of(section, key)) {
            (Some(name), Some(b)) if !b.unit.is_empty() => format!("{name} [{}]", b.unit),
            (Some(name), _) => name.to_string(),
            (None, _) => key.replace('_', " "),
        },
    }
}

/// `error` in the page's words: the fields it names by their labels.
pub fn in_page_words(error: &WebError) -> String {
    let WebError::Config(config_error) = error else {
        return error.to_string();
    };
    match config_error.as_ref() {
        ConfigError::Parameter {
            section,
            field,
            value,
            rule,
        } => format!(
            "{} = {}: {}",
            page_name(section, field),
            Shown(*value),
            rule_in_page_words(section, rule)
        ),
        ConfigError::Road {
            index,
            name,
            field,
            value,
            rule,
        } => format!(
            "road {} ({name}) {field} = {}: {rule}",
            index + 1,
            Shown(*value)
        ),
        ConfigError::Wheelbase { sum, wheelbase } => format!(
            "l_f + l_r = {} m but the wheelbase is {} m; they must agree within 1 mm",
            Shown(*sum),
            Shown(*wheelbase)
        ),
        other => other.to_string(),
    }
}

fn rule_in_page_words(section: &str, rule: &Rule) -> String {
    match rule {
        Rule::AtLeast { field, value } => format!(
            "must be at least the {} ({})",
            page_name(section, field),
            Shown(*value)
        ),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::parameters::edit_number;

    fn field(id: &str) -> &'static Field {
        VEHICLE
            .iter()
            .chain(&ESTIMATOR)
            .find(|f| f.id == id)
            .expect("a field")
    }

    fn typed(id: &str, text: &str) -> String {
        let f = field(id);
        let section = if VEHICLE.iter().any(|v| v.id == id) {
            "vehicle"
        } else {
            "estimator"
        };
        let err = edit_number(
            &Config::default(),
            f.label,
            text,
            bounds_of(section, f.key),
            f.set,
        )
        .expect_err("refused");
        in_page_words(&err)
    }

    /// The case: a wheelbase shorter than l_f makes l_r negative. The message
    /// names l_r as the page does, and its value is the difference as a person writes it.
    #[test]
    fn a_short_wheelbase_names_l_r_without_float_noise() {
        let config = Config::default();
        let wheelbase = config.vehicle.cg_to_front_axle_m - 0.15;
        let message = typed("wheelbase", &wheelbase.to_string());
        assert!(
            message.starts_with("CG to rear axle l_r (wheelbase − l_f) [m] = -0.15: must be in"),
            "{message}"
        );
        assert!(
            !message.contains("cg_to_rear_axle_m") && !message.contains("0000"),
            "{message}"
        );
    }

    #[test]
    fn a_number_outside_its_range_is_named_by_its_label() {
        assert_eq!(
            typed("forgetting-factor", "1.5"),
            "forgetting factor λ: 1.5 is outside (0, 1]"
        );
        let height = typed("cg-height", "1e9");
        assert!(
            height.starts_with("CG height [m]: 1e9 is outside [0.05, 5] m"),
            "{height}"
        );
        assert_eq!(
            typed("mass", "heavy"),
            "mass [kg]: \"heavy\" is not a number"
        );
    }

    #[test]
    fn every_field_has_the_cores_bounds_and_reads_back_what_it_writes() {
        for (section, table) in [("vehicle", &VEHICLE), ("estimator", &ESTIMATOR)] {
            for f in table.iter() {
                assert!(bounds_of(section, f.key).is_some(), "{section}.{}", f.key);
                let mut c = Config::default();
                let v = (f.get)(&c);
                (f.set)(&mut c, v);
                assert_eq!((f.get)(&c), v, "{}", f.id);
                assert!(page_name(section, f.key).starts_with(f.label), "{}", f.key);
            }
        }
        // A number no panel shows is named as the core names it.
        assert_eq!(
            page_name("estimator", "initial_gain"),
            "RLS initial gain P(0)"
        );
        assert_eq!(
            page_name("estimator", "min_speed_m_s"),
            "minimum speed [m/s]"
        );
    }

    #[test]
    fn a_road_error_counts_from_one_as_the_table_does() {
        let mut config = Config::default();
        config.roads[1].c1 = -1.0;
        let err = WebError::from(config.validate().expect_err("refused"));
        let message = in_page_words(&err);
        assert!(
            message.starts_with(&format!("road 2 ({}) c1 = -1: ", config.roads[1].name)),
            "{message}"
        );
    }
}
