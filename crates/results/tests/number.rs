//! The significant-digit writer against the standard library's exactly rounded
//! `{:.Ne}`, an independent implementation, over random numbers of every magnitude.
//!
//! Tolerance: the digits and exponent are equal, except where `x` lies within four of
//! its units in the last place of a tie between two p-digit values, where the fast
//! path's one rounded product may round the other way (the module's contract). Read back, a text
//! lies within half a unit of its p-th digit of `x`, plus the `f64` spacing there.

use proptest::prelude::*;
use roadid_results::{push_number, Precision};

fn written(x: f64, p: u8) -> String {
    let mut out = Vec::new();
    push_number(&mut out, x, Precision::Significant(p));
    String::from_utf8(out).expect("ASCII")
}

/// The digits (trailing zeros dropped) and decimal exponent of a `%g`-style text.
fn digits_and_exponent(text: &str) -> (String, i32) {
    let text = text.trim_start_matches('-');
    let (mantissa, exponent) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().expect("an exponent")),
        None => (text, 0),
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let all = format!("{whole}{fraction}");
    let leading = all.len() - all.trim_start_matches('0').len();
    let digits = all
        .trim_start_matches('0')
        .trim_end_matches('0')
        .to_string();
    (digits, exponent + whole.len() as i32 - 1 - leading as i32)
}

/// The standard library's digits and exponent of `x` at `p` significant digits.
fn std_digits(x: f64, p: u8) -> (String, i32) {
    let text = format!("{:.*e}", usize::from(p) - 1, x.abs());
    let (mantissa, exponent) = text.split_once('e').expect("an exponent");
    let digits = mantissa.replace('.', "").trim_end_matches('0').to_string();
    (digits, exponent.parse().expect("an exponent"))
}

/// Whether `x` lies within four of its units in the last place of a tie between two
/// p-digit values.
fn near_tie(x: f64, p: u8) -> bool {
    let text = format!("{:.*e}", usize::from(p) + 20, x.abs());
    let (mantissa, exponent) = text.split_once('e').expect("an exponent");
    let digits = mantissa.replace('.', "");
    let rest: f64 = format!("0.{}", &digits[usize::from(p)..])
        .parse()
        .expect("a fraction");
    let unit = 10f64.powi(exponent.parse::<i32>().expect("an exponent") - i32::from(p) + 1);
    (rest - 0.5).abs() * unit <= 4.0 * x.abs() * f64::EPSILON
}

fn magnitude() -> impl Strategy<Value = f64> {
    (-1.0f64..1.0, -30i32..30).prop_map(|(m, e)| m * 10f64.powi(e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn digits_are_the_exactly_rounded_ones(x in magnitude(), p in 1u8..=17) {
        prop_assume!(x != 0.0);
        let text = written(x, p);
        let ours = digits_and_exponent(&text);
        let exact = std_digits(x, p);
        if ours != exact {
            prop_assert!(near_tie(x, p), "{x} at {p}: wrote {text}, exact {exact:?}");
        }
        prop_assert_eq!(text.starts_with('-'), x < 0.0);
        let back: f64 = text.parse().expect("a number");
        let unit = 10f64.powi(exact.1 - i32::from(p) + 1);
        // Half a unit of the p-th digit, and the f64 spacing the text reads back into.
        let spacing = x.abs() * f64::EPSILON;
        prop_assert!((back - x).abs() <= 0.5 * unit + spacing, "{x} at {p}: {text}");
    }

    #[test]
    fn any_bits_give_a_number_that_reads_back(bits in any::<u64>(), p in 1u8..=17) {
        let x = f64::from_bits(bits);
        let text = written(x, p);
        let back: f64 = text.parse().expect("a number");
        if x.is_finite() {
            // Rounded up past f64::MAX, both texts read back as infinite.
            let exact: f64 = format!("{:.*e}", usize::from(p) - 1, x).parse().expect("a number");
            prop_assert_eq!(back.is_finite(), exact.is_finite(), "{} {}", x, text);
            if exact.is_finite() {
                // One unit of the p-th digit (a near-tie may round the other way: the
                // contract), and the f64 spacing of the two texts read back.
                let unit = exact.abs() * 10f64.powi(1 - i32::from(p));
                let spacing = 2.0 * exact.abs() * f64::EPSILON;
                prop_assert!((back - exact).abs() <= unit + spacing, "{x}: {text}");
            }
        } else {
            prop_assert_eq!(back.is_nan(), x.is_nan());
        }
    }

    #[test]
    fn full_precision_round_trips(bits in any::<u64>()) {
        let x = f64::from_bits(bits);
        prop_assume!(x.is_finite());
        let mut out = Vec::new();
        push_number(&mut out, x, Precision::Full);
        let back: f64 = std::str::from_utf8(&out).expect("ASCII").parse().expect("a number");
        prop_assert!(back == x || (x == 0.0 && back == 0.0));
    }
}
