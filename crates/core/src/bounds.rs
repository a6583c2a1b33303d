//! Physical ranges, in one place: the range each configuration number must lie in.
//!
//! Contract:
//! - [`Bounds`] is a physical range with its unit. [`PARAMETERS`] gives every number of
//!   the configuration its bounds (a car's mass is not 1e308 kg); [`crate::Config::validate`]
//!   checks them through [`within`] and names the field, the value and the broken
//!   [`Rule`]. The CLI and the workbench show the same ranges ([`bounds_of`]).
//! - [`name_of`] gives each number and switch ([`SWITCHES`]) the name an engineer knows
//!   it by, the same in the page, the report and the CLI.
//! - [`Shown`] writes a number for a message, without float noise.
//! - The ranges of a log's samples are derived from these and the vehicle in
//!   [`crate::limits`].

use std::fmt;

/// Standard gravity [m/s²].
pub const GRAVITY_M_S2: f64 = 9.80665;

/// A range of a physical quantity: `low` to `high`, each end open or closed, and its unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub low: f64,
    pub high: f64,
    pub low_open: bool,
    pub high_open: bool,
    /// The unit as a person writes it (`kg`, `m/s`), or "" for a ratio.
    pub unit: &'static str,
}

impl Bounds {
    /// `[low, high]`.
    pub const fn closed(low: f64, high: f64, unit: &'static str) -> Self {
        Self {
            low,
            high,
            low_open: false,
            high_open: false,
            unit,
        }
    }

    /// `(low, high]`: above `low`, up to `high`.
    pub const fn above(low: f64, high: f64, unit: &'static str) -> Self {
        Self {
            low_open: true,
            ..Self::closed(low, high, unit)
        }
    }

    /// `[low, high)`.
    pub const fn below(low: f64, high: f64, unit: &'static str) -> Self {
        Self {
            high_open: true,
            ..Self::closed(low, high, unit)
        }
    }

    /// Whether `v` is finite and inside.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn contains(&self, v: f64) -> bool {
        let low_ok = if self.low_open {
            v > self.low
        } else {
            v >= self.low
        };
        let high_ok = if self.high_open {
            v < self.high
        } else {
            v <= self.high
        };
        v.is_finite() && low_ok && high_ok
    }
}

impl fmt::Display for Bounds {
    /// `(0, 1]`, `[50, 100000] kg`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.low_open { '(' } else { '[' };
        let close = if self.high_open { ')' } else { ']' };
        write!(f, "{open}{}, {}{close}", Shown(self.low), Shown(self.high))?;
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A number as a person reads it in a message: at most six significant digits, without
/// the float noise of its last bits (`-0.15`, not `-0.15000000000000002`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if !v.is_finite() || v == 0.0 {
            return write!(f, "{v}");
        }
        let magnitude = v.abs().log10().floor();
        if !(-4.0..6.0).contains(&magnitude) {
            let text = format!("{v:.5e}");
            let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
            return write!(f, "{}e{exponent}", trim_zeros(mantissa));
        }
        let decimals = (5.0 - magnitude).max(0.0) as usize;
        write!(f, "{}", trim_zeros(&format!("{v:.decimals$}")))
    }
}

fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

/// One configuration number's bounds: its section, its key, the name an engineer knows it
/// by (the page's, the report's and the CLI's) and its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterBounds {
    pub section: &'static str,
    pub field: &'static str,
    pub name: &'static str,
    pub bounds: Bounds,
}

const fn p(
    section: &'static str,
    field: &'static str,
    name: &'static str,
    bounds: Bounds,
) -> ParameterBounds {
    ParameterBounds {
        section,
        field,
        name,
        bounds,
    }
}

/// Every number of the configuration and its physical range. Wide enough for anything
/// from a light quadricycle to a loaded truck, and for every estimator setting that can
/// give a meaningful result; narrow enough that no product of them overflows.
pub const PARAMETERS: [ParameterBounds; 34] = [
    p(
        "vehicle",
        "mass_kg",
        "mass",
        Bounds::closed(50.0, 100_000.0, "kg"),
    ),
    p(
        "vehicle",
        "wheelbase_m",
        "wheelbase",
        Bounds::closed(0.5, 20.0, "m"),
    ),
    p(
        "vehicle",
        "cg_to_front_axle_m",
        "CG to front axle l_f",
        Bounds::above(0.0, 20.0, "m"),
    ),
    p(
        "vehicle",
        "cg_to_rear_axle_m",
        "CG to rear axle l_r",
        Bounds::above(0.0, 20.0, "m"),
    ),
    p(
        "vehicle",
        "cg_height_m",
        "CG height",
        Bounds::closed(0.05, 5.0, "m"),
    ),
    p(
        "vehicle",
        "wheel_radius_m",
        "wheel radius",
        Bounds::closed(0.05, 2.0, "m"),
    ),
    p(
        "vehicle",
        "wheel_inertia_kg_m2",
        "wheel inertia J",
        Bounds::above(0.0, 200.0, "kg·m²"),
    ),
    p(
        "vehicle",
        "rolling_resistance_coeff",
        "rolling resistance f_r",
        Bounds::below(0.0, 0.5, ""),
    ),
    p(
        "vehicle",
        "drag_area_m2",
        "drag area C_d·A",
        Bounds::closed(0.0, 20.0, "m²"),
    ),
    p(
        "estimator",
        "forgetting_factor",
        "forgetting factor λ (per sample)",
        Bounds::above(0.0, 1.0, ""),
    ),
    p(
        "estimator",
        "forgetting_time_s",
        "forgetting time τ",
        Bounds::closed(0.0, 60.0, "s"),
    ),
    p(
        "estimator",
        "window_s",
        "window T",
        Bounds::above(0.0, 60.0, "s"),
    ),
    p(
        "estimator",
        "min_slip",
        "minimum slip",
        Bounds::below(0.0, 1.0, ""),
    ),
    p(
        "estimator",
        "min_speed_m_s",
        "minimum speed",
        Bounds::above(0.0, 100.0, "m/s"),
    ),
    p(
        "estimator",
        "initial_force_n",
        "RLS initial force F̂x(0)",
        Bounds::closed(-1e6, 1e6, "N"),
    ),
    p(
        "estimator",
        "initial_gain",
        "RLS initial gain P(0)",
        Bounds::above(0.0, 1e12, ""),
    ),
    p(
        "estimator",
        "max_gain",
        "RLS largest gain",
        Bounds::above(0.0, 1e15, ""),
    ),
    p(
        "estimator",
        "min_confidence",
        "ambiguity gate (min. confidence)",
        Bounds::closed(0.0, 1.0, ""),
    ),
    p(
        "estimator",
        "continuous_min_excitation",
        "continuous μmax: least excitation",
        Bounds::closed(0.0, 10.0, ""),
    ),
    p(
        "estimator",
        "force_balance_tolerance",
        "force-balance tolerance",
        Bounds::closed(0.0, 10.0, ""),
    ),
    p(
        "estimator",
        "max_band_width",
        "widest μmax band identified",
        Bounds::closed(0.0, 10.0, ""),
    ),
    p("road", "c1", "Burckhardt c1", Bounds::above(0.0, 5.0, "")),
    p(
        "road",
        "c2",
        "Burckhardt c2",
        Bounds::above(0.0, 10_000.0, ""),
    ),
    p("road", "c3", "Burckhardt c3", Bounds::closed(0.0, 10.0, "")),
    p(
        "input",
        "driveline.gear_ratios",
        "gear ratios",
        Bounds::above(0.0, 50.0, ""),
    ),
    p(
        "input",
        "driveline.final_drive_ratio",
        "final drive ratio",
        Bounds::above(0.0, 50.0, ""),
    ),
    p(
        "input",
        "driveline.efficiency",
        "driveline efficiency",
        Bounds::above(0.0, 1.0, ""),
    ),
    p(
        "input",
        "brakes.front_nm_per_bar",
        "front brake gain",
        Bounds::above(0.0, 10_000.0, "N·m/bar"),
    ),
    p(
        "input",
        "brakes.rear_nm_per_bar",
        "rear brake gain",
        Bounds::above(0.0, 10_000.0, "N·m/bar"),
    ),
    p(
        "input",
        "limits.top_speed_m_s",
        "top speed",
        Bounds::above(0.0, 200.0, "m/s"),
    ),
    p(
        "input",
        "limits.reverse_speed_m_s",
        "reverse speed",
        Bounds::closed(0.0, 50.0, "m/s"),
    ),
    p(
        "input",
        "limits.max_accel_m_s2",
        "largest acceleration",
        Bounds::above(0.0, 100.0, "m/s²"),
    ),
    p(
        "input",
        "limits.torque_margin",
        "torque margin",
        Bounds::closed(1.0, 100.0, ""),
    ),
    p(
        "input",
        "limits.mu_margin",
        "μ margin",
        Bounds::closed(1.0, 100.0, ""),
    ),
];

/// The configuration's yes/no settings: section, key and name.
pub const SWITCHES: [(&str, &str, &str); 4] = [
    ("estimator", "continuous_mu_max", "continuous μmax (k·μmax)"),
    (
        "estimator",
        "require_full_window",
        "identify from a full window only",
    ),
    (
        "estimator",
        "plausibility_rules",
        "act on the plausibility flags",
    ),
    (
        "estimator",
        "adapt_torque_timing",
        "the torque's timing from the log",
    ),
];

/// The name an engineer knows `section.field` by (`"forgetting factor λ (per sample)"`),
/// a number's or a switch's; `None` if it is neither.
pub fn name_of(section: &str, field: &str) -> Option<&'static str> {
    let number = PARAMETERS
        .iter()
        .find(|b| b.section == section && b.field == field)
        .map(|b| b.name);
    number.or_else(|| {
        SWITCHES
            .iter()
            .find(|(s, f, _)| *s == section && *f == field)
            .map(|(_, _, name)| *name)
    })
}

/// The most roads a table may have: every sample evaluates every road's curve.
pub const MAX_ROADS: usize = 64;

/// The most sentinel values `input.limits.sentinels` may list.
pub const MAX_SENTINELS: usize = 16;

/// The bounds of `section.field` (`"vehicle"`, `"mass_kg"`), if it is a number of the
/// configuration.
pub fn bounds_of(section: &str, field: &str) -> Option<Bounds> {
    PARAMETERS
        .iter()
        .find(|b| b.section == section && b.field == field)
        .map(|b| b.bounds)
}

/// `section.field = value` against its bounds in [`PARAMETERS`]; the broken rule if not.
pub fn within(section: &str, field: &str, value: f64) -> Result<(), Rule> {
    // Every field the configuration checks is listed there (a test validates each in
    // turn); were one not, its value would be refused as having no finite range.
    let bounds = bounds_of(section, field).unwrap_or(Bounds::closed(0.0, 0.0, ""));
    if bounds.contains(value) {
        Ok(())
    } else {
        Err(Rule::Within(bounds))
    }
}

/// What a configuration number must satisfy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Its physical range ([`PARAMETERS`]).
    Within(Bounds),
    /// At least another field's value.
    AtLeast { field: &'static str, value: f64 },
    /// Finite.
    Finite,
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rule::Within(bounds) => write!(f, "must be in {bounds}"),
            Rule::AtLeast { field, value } => {
                write!(f, "must be finite and at least {field} ({})", Shown(*value))
            }
            Rule::Finite => write!(f, "must be a finite number"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// Every key of the vehicle and estimator sections, as the configuration serialises
    /// them, has a name, and no two keys of a section share one.
    #[wasm_bindgen_test(unsupported = test)]
    fn every_setting_has_its_own_name() {
        let json = serde_json::to_value(crate::Config::default()).expect("serialises");
        for section in ["vehicle", "estimator"] {
            let keys = json[section].as_object().expect("a section");
            let mut names: Vec<&str> = keys
                .keys()
                .map(|k| name_of(section, k).unwrap_or_else(|| panic!("{section}.{k}")))
                .collect();
            let count = names.len();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), count, "{section}");
        }
        assert_eq!(name_of("estimator", "window_s"), Some("window T"));
        assert_eq!(name_of("vehicle", "window_s"), None);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn bounds_read_as_written() {
        let b = Bounds::above(0.0, 1.0, "");
        assert!(!b.contains(0.0) && b.contains(1e-9) && b.contains(1.0));
        assert!(!b.contains(f64::NAN) && !b.contains(f64::INFINITY));
        assert_eq!(b.to_string(), "(0, 1]");
        assert_eq!(
            Bounds::below(0.0, 0.5, "").to_string(),
            "[0, 0.5)",
            "half-open at the top"
        );
        assert_eq!(
            Bounds::closed(50.0, 100_000.0, "kg").to_string(),
            "[50, 100000] kg"
        );
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn shown_numbers_drop_float_noise() {
        let cases = [
            (-0.15000000000000002, "-0.15"),
            (0.9030699999999999, "0.90307"),
            (1230.0, "1230"),
            (1e308, "1e308"),
            (3.4028234663852886e38, "3.40282e38"),
            (1.5e-7, "1.5e-7"),
            (0.0, "0"),
            (123456.7, "123457"),
        ];
        for (v, text) in cases {
            assert_eq!(Shown(v).to_string(), text, "{v}");
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn every_bound_holds_the_defaults() {
        // Each default number lies inside its own bounds (checked by hand below for the
        // ones that are not a plain field), and every section.field is listed once.
        let mut seen = std::collections::HashSet::new();
        for b in PARAMETERS {
            assert!(
                seen.insert((b.section, b.field)),
                "{}.{} twice",
                b.section,
                b.field
            );
            assert!(b.bounds.low < b.bounds.high, "{}.{}", b.section, b.field);
        }
        crate::Config::default().validate().unwrap();
    }
}
