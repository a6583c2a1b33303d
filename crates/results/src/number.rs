//! Numbers as CSV text, appended to a byte buffer: no allocation per number.
//!
//! Contract:
//! - [`Precision::Significant`]`(p)`, 1 ≤ p ≤ 17, writes `x` rounded to `p` significant
//!   digits as C's and Python's `%.{p}g` do: trailing zeros dropped; fixed notation when
//!   the decimal exponent `e` of the rounded value is -4 ≤ e < p, else `d.ddde±XX` (at
//!   least two exponent digits). Rounding is to nearest. For p ≤ 15 the value is scaled
//!   by an exact power of ten in one rounded product, so where `x` lies within a few
//!   units in its last place of a tie between two p-digit values it may round either
//!   way; that is 10⁻¹⁵ of the value, below any sensor's resolution. Larger `p`, and
//!   magnitudes whose scale needs a power beyond 10²², go through the standard
//!   library's exact formatting.
//! - [`Precision::Full`] writes the shortest text that reads back as the same `f64`
//!   (`ryu`).
//! - Zero is `0` (negative zero too); not finite is `NaN`, `inf` or `-inf`.

use std::fmt::Write as _;

/// How many digits a number is written with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// Rounded to this many significant digits (1 to 17).
    Significant(u8),
    /// The shortest text that reads back as the same number.
    Full,
}

impl Precision {
    /// The default: six significant digits, more than any vehicle sensor resolves.
    pub const DEFAULT: Precision = Precision::Significant(6);
    /// The most significant digits an `f64` has.
    pub const MAX_DIGITS: u8 = 17;

    /// `"full"` or a digit count from 1 to 17; `None` for anything else.
    pub fn parse(text: &str) -> Option<Precision> {
        if text.eq_ignore_ascii_case("full") {
            return Some(Precision::Full);
        }
        let p: u8 = text.parse().ok()?;
        (1..=Self::MAX_DIGITS)
            .contains(&p)
            .then_some(Precision::Significant(p))
    }
}

/// Powers of ten that an `f64` holds exactly.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Appends `x` written at `precision`.
pub fn push_number(out: &mut Vec<u8>, x: f64, precision: Precision) {
    let start = out.len();
    let len = push_number_in_room(out, x, precision);
    out.truncate(start + len);
}

/// Bytes made room for after `out`'s end by [`push_number_in_room`]: more than any
/// number's text (24 bytes).
pub(crate) const ROOM: usize = Placed::ROOM;

/// Writes `x` at `precision` into [`ROOM`] bytes appended to `out`, and gives its length:
/// the text is `out[start..start + len]`, then filler. The caller truncates; meanwhile it
/// may copy the whole room at once, a fixed-size copy where the text's length varies.
pub(crate) fn push_number_in_room(out: &mut Vec<u8>, x: f64, precision: Precision) -> usize {
    let start = out.len();
    out.resize(start + ROOM, 0);
    let mut text = Placed {
        bytes: &mut out[start..],
        len: 0,
    };
    if !x.is_finite() {
        text.extend(match x {
            x if x.is_nan() => b"NaN",
            x if x > 0.0 => b"inf",
            _ => b"-inf",
        });
    } else if x == 0.0 {
        text.push(b'0');
    } else {
        match precision {
            Precision::Full => text.extend(ryu::Buffer::new().format_finite(x).as_bytes()),
            Precision::Significant(p) => place_significant(&mut text, x, u32::from(p.clamp(1, 17))),
        }
    }
    text.len
}

/// `x` (finite, not zero) rounded to `p` significant digits, `%g`-style.
fn place_significant(text: &mut Placed<'_>, x: f64, p: u32) {
    let (mut mantissa, exponent) = match scaled(x.abs(), p) {
        Some(parts) => parts,
        None => exact_digits(x.abs(), p),
    };
    while mantissa % 10 == 0 && mantissa > 0 {
        mantissa /= 10; // trailing zeros are dropped
    }
    let mut digits = itoa::Buffer::new();
    // Written in place in the room made for the longest text: no copy through the stack.
    if x < 0.0 {
        text.push(b'-');
    }
    place(text, digits.format(mantissa).as_bytes(), exponent, p as i32);
}

/// `a` as `m · 10^(e - p + 1)` with `m` a `p`-digit integer, by one scaled product; `None`
/// where that product is not exact enough (p > 15, or a power beyond 10²²).
fn scaled(a: f64, p: u32) -> Option<(u64, i32)> {
    if p > 15 {
        return None;
    }
    let mut e = decimal_exponent_estimate(a);
    let low = 10u64.pow(p - 1);
    for _ in 0..3 {
        // Round half up (the cast truncates); the scaled value is below 10¹⁶, where
        // adding ½ is exact enough.
        let m = (times_pow10(a, p as i32 - 1 - e)? + 0.5) as u64;
        if m < low {
            e -= 1;
        } else if m >= low * 10 {
            e += 1; // the estimate was low, or rounding carried (9.9999995 → 10.0000)
        } else {
            return Some((m, e));
        }
    }
    None
}

/// ⌊log10 a⌋ or one less, from the binary exponent alone (⌊e₂·log10 2⌋ as
/// `e₂·78913 >> 18`, exact for |e₂| < 2¹⁷); subnormals come out too low.
fn decimal_exponent_estimate(a: f64) -> i32 {
    let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    (e2 * 78913) >> 18
}

/// `a · 10^k` in one rounded operation, for |k| ≤ 22.
fn times_pow10(a: f64, k: i32) -> Option<f64> {
    let power = *POW10.get(k.unsigned_abs() as usize)?;
    Some(if k >= 0 { a * power } else { a / power })
}

/// The standard library's exactly rounded `p`-digit mantissa and exponent of `a`.
fn exact_digits(a: f64, p: u32) -> (u64, i32) {
    let mut text = StackText::default();
    // `{:.Ne}` writes `d.ddde-7`: p digits in all, then the exponent.
    let _ = write!(text, "{:.*e}", p as usize - 1, a);
    let s = text.as_str();
    let (digits, exponent) = s.split_once('e').unwrap_or((s, "0"));
    let mantissa = digits
        .bytes()
        .filter(u8::is_ascii_digit)
        .fold(0u64, |m, d| m * 10 + u64::from(d - b'0'));
    (mantissa, exponent.parse().unwrap_or(0))
}

/// A formatter target on the stack, large enough for any `{:.16e}` of an `f64` (24 bytes).
#[derive(Default)]
struct StackText {
    bytes: [u8; 32],
    len: usize,
}

impl StackText {
    fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl std::fmt::Write for StackText {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let end = self.len + s.len();
        let slot = self.bytes.get_mut(self.len..end).ok_or(std::fmt::Error)?;
        slot.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// A number's text as it is placed, in the room made for it.
struct Placed<'a> {
    bytes: &'a mut [u8],
    len: usize,
}

impl Placed<'_> {
    /// At most 17 digits, a sign, a point, four leading zeros and `e-308`: 29 bytes.
    const ROOM: usize = 32;

    fn push(&mut self, b: u8) {
        if let Some(slot) = self.bytes.get_mut(self.len) {
            *slot = b;
            self.len += 1;
        }
    }

    fn extend(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.push(b);
        }
    }

    fn zeros(&mut self, n: usize) {
        for _ in 0..n {
            self.push(b'0');
        }
    }
}

/// `0.ddd`, `ddd.dd`, `ddd00` or `d.dde±XX`, as `%g` places digits `d` of exponent `e`.
fn place(out: &mut Placed<'_>, digits: &[u8], e: i32, p: i32) {
    let n = digits.len() as i32;
    if e < -4 || e >= p {
        out.push(digits[0]);
        if n > 1 {
            out.push(b'.');
            out.extend(&digits[1..]);
        }
        out.push(b'e');
        out.push(if e < 0 { b'-' } else { b'+' });
        let abs = e.unsigned_abs();
        if abs >= 100 {
            out.push(b'0' + (abs / 100) as u8);
        }
        out.push(b'0' + (abs / 10 % 10) as u8);
        out.push(b'0' + (abs % 10) as u8);
    } else if e >= 0 {
        let whole = (e + 1) as usize;
        if digits.len() <= whole {
            out.extend(digits);
            out.zeros(whole - digits.len());
        } else {
            out.extend(&digits[..whole]);
            out.push(b'.');
            out.extend(&digits[whole..]);
        }
    } else {
        out.extend(b"0.");
        out.zeros((-e - 1) as usize);
        out.extend(digits);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(x: f64, precision: Precision) -> String {
        let mut out = Vec::new();
        push_number(&mut out, x, precision);
        String::from_utf8(out).unwrap()
    }

    /// Hand-worked `%.6g` (as C's printf and Python print them).
    #[test]
    fn six_digits_as_printf_writes_them() {
        let six = Precision::DEFAULT;
        let cases = [
            (0.0011842164201878004, "0.00118422"),
            (3678.6930796585066, "3678.69"),
            (-9.592182611884851, "-9.59218"),
            (0.17000515307168793, "0.170005"),
            (1.0, "1"),
            (100.0, "100"),
            (123456.0, "123456"),
            (1234567.0, "1.23457e+06"),
            (0.0001, "0.0001"),
            (0.00001234, "1.234e-05"),
            (9.9999996, "10"),
            (0.99999996, "1"),
            (-0.0, "0"),
            (1e300, "1e+300"),
            (2.5e-310, "2.5e-310"),
        ];
        for (x, want) in cases {
            assert_eq!(text(x, six), want, "{x}");
        }
        assert_eq!(text(f64::NAN, six), "NaN");
        assert_eq!(text(f64::NEG_INFINITY, six), "-inf");
    }

    #[test]
    fn full_precision_reads_back_exactly() {
        for x in [0.1, 1.0 / 3.0, -1e-7, 600.001, 5e-324] {
            assert_eq!(text(x, Precision::Full).parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn precision_parses_digits_and_full_only() {
        assert_eq!(Precision::parse("3"), Some(Precision::Significant(3)));
        assert_eq!(Precision::parse("FULL"), Some(Precision::Full));
        for bad in ["0", "18", "-1", "six", ""] {
            assert_eq!(Precision::parse(bad), None, "{bad}");
        }
    }
}
