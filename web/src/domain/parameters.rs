//! The parameters being edited: the one gate every edit goes through, and where the page
//! keeps configurations in `localStorage`.
//!
//! Contract:
//! - [`edit`] applies a change to a copy and keeps it only if the core's validation
//!   accepts the whole configuration; on error the caller keeps the old one, and the
//!   message is the core's, naming the field.
//! - [`edit_number`] is the gate for a typed-in number: not a number, or outside the
//!   core's bounds for its field ([`roadid_core::bounds`]), never reaches [`edit`].

use roadid_core::bounds::Bounds;
use roadid_core::Config;

use crate::error::WebError;

/// `config` with `change` applied, if the result is a valid configuration; otherwise the
/// core's own error (which names the field). The caller keeps the old one on error.
pub fn edit(config: &Config, change: impl FnOnce(&mut Config)) -> Result<Config, WebError> {
    let mut next = config.clone();
    change(&mut next);
    next.validate()?;
    Ok(next)
}

/// Reads a typed-in parameter; `bounds` is its valid range, where it has one.
pub fn parse_parameter(label: &str, text: &str, bounds: Option<Bounds>) -> Result<f64, WebError> {
    let not_a_number = || WebError::NotANumber {
        label: label.to_string(),
        text: text.to_string(),
    };
    let value: f64 = text.trim().parse().map_err(|_| not_a_number())?;
    if !value.is_finite() {
        return Err(not_a_number());
    }
    match bounds {
        Some(bounds) if !bounds.contains(value) => Err(WebError::OutOfBounds {
            label: label.to_string(),
            value,
            bounds,
        }),
        _ => Ok(value),
    }
}

/// `config` with the typed-in `text` written by `set`: a number within `bounds`, and a
/// valid configuration once written.
pub fn edit_number(
    config: &Config,
    label: &str,
    text: &str,
    bounds: Option<Bounds>,
    set: impl FnOnce(&mut Config, f64),
) -> Result<Config, WebError> {
    let value = parse_parameter(label, text, bounds)?;
    edit(config, |c| set(c, value))
}

/// The key the workbench keeps its configuration under in `localStorage`.
pub const STORAGE_KEY: &str = "roadid.config.v1";

/// A stored configuration, if it is still readable and valid (else the default is used:
/// a stale or hand-edited entry must not keep the page from opening).
pub fn stored_config(json: Option<&str>) -> Option<Config> {
    roadid_io::read_config(json?, "stored configuration").ok()
}

/// Named parameter sets live in `localStorage` under this prefix, one key each.
pub const SET_PREFIX: &str = "roadid.set.v1.";

/// The storage key of the set `name`, if the name is usable (not blank).
pub fn set_key(name: &str) -> Option<String> {
    let name = name.trim();
    (!name.is_empty()).then(|| format!("{SET_PREFIX}{name}"))
}

/// The set's name behind a storage key, if it is one.
pub fn set_name(key: &str) -> Option<&str> {
    key.strip_prefix(SET_PREFIX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use roadid_core::bounds::bounds_of;

    #[test]
    fn parameters_are_gated() {
        assert_eq!(
            parse_parameter("λ", " 0.97 ", Some(Bounds::closed(0.0, 1.0, ""))),
            Ok(0.97)
        );
        assert!(
            parse_parameter("λ", "1.5", Some(Bounds::closed(0.0, 1.0, "")))
                .unwrap_err()
                .to_string()
                .contains("outside")
        );
        assert!(
            parse_parameter("λ", "abc", Some(Bounds::closed(0.0, 1.0, "")))
                .unwrap_err()
                .to_string()
                .contains("not a number")
        );
        assert!(parse_parameter("λ", "NaN", Some(Bounds::closed(0.0, 1.0, ""))).is_err());
    }

    #[test]
    fn edits_are_validated_by_the_core() {
        let config = Config::default();
        let next = edit(&config, |c| c.roads[0].c1 = 0.1).unwrap();
        assert_eq!(next.roads[0].c1, 0.1);
        let err = edit(&config, |c| c.roads[0].c1 = -1.0)
            .unwrap_err()
            .to_string();
        assert!(err.contains("roads[0]") && err.contains("c1"), "{err}");
        let err = edit(&config, |c| c.roads.clear()).unwrap_err().to_string();
        assert!(err.contains("empty"), "{err}");
    }

    #[test]
    fn stored_configurations_round_trip_and_bad_ones_are_ignored() {
        let mut config = Config::default();
        config.roads[2].name = "gravel".into();
        let json = roadid_io::write_config(&config);
        assert_eq!(stored_config(Some(&json)), Some(config));
        assert_eq!(stored_config(Some("{not json")), None);
        assert_eq!(
            stored_config(Some(&json.replace("0.95", "1.5"))),
            None,
            "invalid λ"
        );
        assert_eq!(stored_config(None), None);
    }

    #[test]
    fn set_names_and_keys() {
        assert_eq!(
            set_key("  winter tyres "),
            Some("roadid.set.v1.winter tyres".into())
        );
        assert_eq!(set_key("   "), None);
        assert_eq!(set_name("roadid.set.v1.winter tyres"), Some("winter tyres"));
        assert_eq!(set_name(STORAGE_KEY), None);
    }

    #[test]
    fn a_number_is_gated_by_the_cores_bounds_then_by_the_whole_configuration() {
        let config = Config::default();
        let lambda = bounds_of("estimator", "forgetting_factor");
        let set = |c: &mut Config, v| c.estimator.forgetting_factor = v;
        let next = edit_number(&config, "forgetting factor λ", "0.9", lambda, set).unwrap();
        assert_eq!(next.estimator.forgetting_factor, 0.9);
        // (0, 1] is the core's range for λ: the message gives it as the core states it.
        let err = edit_number(&config, "forgetting factor λ", "1.5", lambda, set).unwrap_err();
        assert_eq!(
            err.to_string(),
            "forgetting factor λ: 1.5 is outside (0, 1]"
        );
        let err = edit_number(&config, "forgetting factor λ", "inf", lambda, set).unwrap_err();
        assert!(matches!(err, WebError::NotANumber { .. }), "{err}");
        // A road's coefficient has no bounds of its own: the road's validation decides.
        let c1 = |c: &mut Config, v| c.roads[0].c1 = v;
        let err = edit_number(&config, "road 1 c1", "-2", None, c1).unwrap_err();
        assert!(matches!(err, WebError::Config(_)), "{err}");
    }

    #[test]
    fn every_field_the_page_edits_has_the_cores_bounds() {
        for (section, field) in [
            ("estimator", "forgetting_time_s"),
            ("estimator", "forgetting_factor"),
            ("estimator", "window_s"),
            ("estimator", "min_slip"),
            ("estimator", "min_confidence"),
            ("estimator", "min_speed_m_s"),
            ("estimator", "max_band_width"),
            ("estimator", "force_balance_tolerance"),
            ("vehicle", "mass_kg"),
            ("vehicle", "wheelbase_m"),
            ("vehicle", "cg_to_front_axle_m"),
            ("vehicle", "cg_height_m"),
            ("vehicle", "wheel_radius_m"),
            ("vehicle", "wheel_inertia_kg_m2"),
            ("vehicle", "rolling_resistance_coeff"),
            ("vehicle", "drag_area_m2"),
        ] {
            assert!(bounds_of(section, field).is_some(), "{section}.{field}");
        }
    }
}
