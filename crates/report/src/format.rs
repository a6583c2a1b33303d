//! Figures as people read them, in the page and the report alike.
//!
//! Contract: a value that is absent or not finite (NaN marks "none" in the series) is
//! shown as "–"; every other is shown with the digits asked for.

/// `v` with `digits` decimals, or "–".
pub fn fixed(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite())
        .map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// The share `v` (1 is all) as a percentage with `digits` decimals, or "–".
pub fn percent(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite())
        .map_or("–".into(), |x| format!("{:.digits$} %", 100.0 * x))
}

/// Flag counts as `name n, name n`, or "none".
pub fn flagged(counts: &[(String, usize)]) -> String {
    if counts.is_empty() {
        return "none".into();
    }
    counts
        .iter()
        .map(|(name, n)| format!("{name} {n}"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flag_counts_read_as_a_list() {
        assert_eq!(flagged(&[]), "none");
        let counts = [
            ("wheel_locked".to_string(), 12),
            ("low_speed".to_string(), 3),
        ];
        assert_eq!(flagged(&counts), "wheel_locked 12, low_speed 3");
    }

    #[test]
    fn absent_and_not_finite_are_a_dash() {
        assert_eq!(fixed(Some(0.30049), 3), "0.300");
        assert_eq!(fixed(Some(-1.0), 0), "-1");
        assert_eq!(fixed(None, 2), "–");
        assert_eq!(fixed(Some(f64::NAN), 2), "–");
        assert_eq!(fixed(Some(f64::INFINITY), 2), "–");
        assert_eq!(percent(Some(0.755), 1), "75.5 %");
        assert_eq!(percent(Some(1.0), 0), "100 %");
        assert_eq!(percent(Some(f64::NAN), 0), "–");
    }
}
