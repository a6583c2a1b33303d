//! The plausibility screen at the log's edge: each of the estimator's signals is checked
//! once, as the log is mapped, against the core's limits ([`roadid_core::limits`]).
//!
//! Contract:
//! - A value that is missing (not finite, or a sentinel such as float32's largest) or
//!   outside its plausible range becomes NaN, so that derived signals, plots and the
//!   estimator all treat it as missing (the estimator skips and flags such samples). Each
//!   signal's counts and its first bad sample (index, CSV line, time, value) are kept in
//!   a [`SignalCheck`].
//! - A measured channel that holds one and the same value at every sample of a log of at
//!   least [`DEAD_MIN_SAMPLES`] samples is dead (a sensor that reports nothing): all of
//!   its samples become NaN, and the check says so. Derived signals are not judged dead:
//!   a non-driven wheel's derived torque is 0 throughout by construction.
//! - Linear in the samples; nothing is allocated per sample.

use std::fmt;

use roadid_core::bounds::{Bounds, Shown};
use roadid_core::limits::{Reading, SignalKind, SignalLimits};

/// A measured channel constant over at least this many samples is dead.
pub const DEAD_MIN_SAMPLES: usize = 100;

/// The first sample a check found bad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstBad {
    /// 0-based sample index.
    pub sample: usize,
    /// Its line in a CSV file.
    pub line: Option<u64>,
    pub time_s: f64,
    /// The value as read, in SI.
    pub value: f64,
}

/// What the screen found in one signal.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalCheck {
    pub signal: &'static str,
    pub bounds: Bounds,
    /// Samples that were not finite in the log.
    pub non_finite: usize,
    /// Samples equal to a sentinel: read as missing.
    pub sentinels: usize,
    /// Finite samples outside [`SignalCheck::bounds`].
    pub out_of_range: usize,
    /// The first sentinel or out-of-range sample.
    pub first: Option<FirstBad>,
    /// The value of a dead channel (the same at every sample).
    pub dead: Option<f64>,
}

impl SignalCheck {
    /// Whether the screen changed anything in this signal.
    pub fn has_findings(&self) -> bool {
        self.sentinels > 0 || self.out_of_range > 0 || self.dead.is_some()
    }
}

impl fmt::Display for SignalCheck {
    /// One line for a person: what was found, where first, and what was done.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unit = self.bounds.unit;
        if let Some(value) = self.dead {
            return write!(
                f,
                "{}: {} {unit} at every sample, a dead sensor or an unexcited wheel; \
                 its samples are not used",
                self.signal,
                Shown(value)
            );
        }
        write!(f, "{}:", self.signal)?;
        if self.out_of_range > 0 {
            write!(
                f,
                " {} sample(s) outside the plausible {}",
                self.out_of_range, self.bounds
            )?;
        }
        if self.sentinels > 0 {
            let and = if self.out_of_range > 0 { " and" } else { "" };
            write!(
                f,
                "{and} {} sentinel value(s) (read as missing)",
                self.sentinels
            )?;
        }
        if let Some(first) = self.first {
            write!(f, "; first at t = {} s", Shown(first.time_s))?;
            if let Some(line) = first.line {
                write!(f, " (line {line})")?;
            }
            write!(f, ": {} {unit}", Shown(first.value))?;
        }
        write!(f, "; skipped as missing")
    }
}

/// Where the screen looks a signal's samples up: their times and CSV lines.
pub struct Axis<'a> {
    pub time_s: &'a [f64],
    pub lines: &'a [u64],
}

/// Screens `values` of `signal` (a signal of `kind`) in place; `measured` says whether
/// they came from a log channel (only those can be dead).
pub fn screen(
    signal: &'static str,
    kind: SignalKind,
    values: &mut [f64],
    measured: bool,
    limits: &SignalLimits,
    axis: &Axis,
) -> SignalCheck {
    let mut check = SignalCheck {
        signal,
        bounds: limits.bounds(kind),
        non_finite: 0,
        sentinels: 0,
        out_of_range: 0,
        first: None,
        dead: None,
    };
    if measured {
        check.dead = dead_value(values);
        if check.dead.is_some() {
            values.fill(f64::NAN);
            return check;
        }
    }
    for (i, v) in values.iter_mut().enumerate() {
        match limits.check(kind, *v) {
            Reading::Plausible => continue,
            Reading::Missing if !v.is_finite() => {
                check.non_finite += 1;
                continue;
            }
            Reading::Missing => check.sentinels += 1,
            Reading::OutOfRange => check.out_of_range += 1,
        }
        check.first.get_or_insert(FirstBad {
            sample: i,
            line: axis.lines.get(i).copied(),
            time_s: axis.time_s.get(i).copied().unwrap_or(f64::NAN),
            value: *v,
        });
        *v = f64::NAN;
    }
    check
}

/// The one value of a channel that holds it at every one of at least
/// [`DEAD_MIN_SAMPLES`] samples.
fn dead_value(values: &[f64]) -> Option<f64> {
    let first = *values.first()?;
    (values.len() >= DEAD_MIN_SAMPLES && first.is_finite() && values.iter().all(|&v| v == first))
        .then_some(first)
}

#[cfg(test)]
mod tests {
    use super::*;
    use roadid_core::Config;

    fn axis(n: usize) -> (Vec<f64>, Vec<u64>) {
        (
            (0..n).map(|i| i as f64 * 0.01).collect(),
            (0..n as u64).map(|i| i + 2).collect(),
        )
    }

    #[test]
    fn a_spike_and_a_sentinel_become_missing_and_are_counted() {
        let limits = SignalLimits::new(&Config::default());
        let (time_s, lines) = axis(200);
        let axis = Axis {
            time_s: &time_s,
            lines: &lines,
        };
        let mut torque: Vec<f64> = (0..200).map(|i| -100.0 - i as f64).collect();
        torque[10] = 1e20;
        torque[20] = f64::from(f32::MAX);
        torque[30] = f64::NAN;
        let check = screen(
            "torque_fl",
            SignalKind::WheelTorque,
            &mut torque,
            true,
            &limits,
            &axis,
        );
        assert_eq!(
            (check.out_of_range, check.sentinels, check.non_finite),
            (1, 1, 1)
        );
        let first = check.first.unwrap();
        assert_eq!(
            (first.sample, first.line, first.value),
            (10, Some(12), 1e20)
        );
        assert!(torque[10].is_nan() && torque[20].is_nan() && torque[30].is_nan());
        assert_eq!(torque[11], -111.0, "the others are untouched");
        let text = check.to_string();
        assert!(text.contains("1 sample(s) outside the plausible"), "{text}");
        assert!(text.contains("(line 12): 1e20 N·m"), "{text}");
    }

    #[test]
    fn a_constant_measured_channel_is_dead_but_a_derived_one_is_not() {
        let limits = SignalLimits::new(&Config::default());
        let (time_s, lines) = axis(150);
        let axis = Axis {
            time_s: &time_s,
            lines: &lines,
        };
        let mut zeros = vec![0.0; 150];
        let check = screen(
            "torque_fl",
            SignalKind::WheelTorque,
            &mut zeros,
            true,
            &limits,
            &axis,
        );
        assert_eq!(check.dead, Some(0.0));
        assert!(zeros.iter().all(|v| v.is_nan()));
        assert!(check.to_string().contains("at every sample"));
        let mut derived = vec![0.0; 150];
        let check = screen(
            "torque_rl",
            SignalKind::WheelTorque,
            &mut derived,
            false,
            &limits,
            &axis,
        );
        assert!(!check.has_findings());
        assert!(derived.iter().all(|&v| v == 0.0));
        // A short log is too short to call a channel dead.
        let mut short = vec![0.0; DEAD_MIN_SAMPLES - 1];
        let check = screen(
            "torque_fl",
            SignalKind::WheelTorque,
            &mut short,
            true,
            &limits,
            &axis,
        );
        assert_eq!(check.dead, None);
    }

    #[test]
    fn negative_wheel_speeds_are_out_of_range() {
        let limits = SignalLimits::new(&Config::default());
        let (time_s, lines) = axis(120);
        let axis = Axis {
            time_s: &time_s,
            lines: &lines,
        };
        let mut omega: Vec<f64> = (0..120).map(|i| -80.0 - 0.1 * i as f64).collect();
        let check = screen(
            "omega_fl",
            SignalKind::WheelSpeed,
            &mut omega,
            true,
            &limits,
            &axis,
        );
        assert_eq!(check.out_of_range, 120);
    }
}
