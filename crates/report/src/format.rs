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

/// `v` to `digits` significant digits in plain decimals (`1234.6`, `0.051234`, `-3.0000`),
/// or "–"; beyond 10⁹ or below 10⁻⁶ in magnitude, in exponent form (`1.2346e10`).
pub fn significant(v: Option<f64>, digits: usize) -> String {
    let Some(x) = v.filter(|x| x.is_finite()) else {
        return "–".into();
    };
    let digits = digits.max(1);
    if x == 0.0 {
        return format!("{:.*}", digits - 1, 0.0);
    }
    let magnitude = x.abs().log10().floor();
    if !(-6.0..9.0).contains(&magnitude) {
        return format!("{:.*e}", digits - 1, x);
    }
    let decimals = (digits as i32 - 1 - magnitude as i32).max(0) as usize;
    format!("{x:.decimals$}")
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
    fn significant_digits_by_hand() {
        assert_eq!(significant(Some(1234.56), 5), "1234.6");
        assert_eq!(significant(Some(0.0512344), 5), "0.051234");
        assert_eq!(significant(Some(-3.0), 5), "-3.0000");
        assert_eq!(significant(Some(0.0), 3), "0.00");
        assert_eq!(significant(Some(123456.0), 3), "123456");
        assert_eq!(significant(Some(1.23456e10), 5), "1.2346e10");
        assert_eq!(significant(Some(f64::NAN), 5), "–");
        assert_eq!(significant(None, 5), "–");
    }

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
