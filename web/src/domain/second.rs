//! A second log overlaid on the plot: its identification's μmax, on the open log's time
//! axis, shifted so that the two line up at their starts or at their first braking, or by
//! a shift the engineer types.
//!
//! Contract:
//! - [`Align`] is how the second log lines up; [`shift_s`] is the time added to the second
//!   log's to draw it on the open log's axis, `None` where the event is in neither log, or
//!   the typed shift is no number.
//! - [`first_braking`] is the first time a log's a_x is at most [`BRAKING_M_S2`] and stays
//!   there for [`BRAKING_HOLD_S`]: a braking, not one noisy sample.

use roadid_core::Log;

/// The deceleration that marks a braking \[m/s²\].
pub const BRAKING_M_S2: f64 = -2.0;
/// How long it must last to count \[s\].
pub const BRAKING_HOLD_S: f64 = 0.05;

/// How the second log lines up with the open one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Align {
    /// Its first sample at the open log's first sample.
    Start,
    /// Its first braking at the open log's first braking.
    FirstBraking,
    /// Its times plus this shift \[s\].
    Shift(f64),
}

impl Align {
    /// The select's value: `start`, `braking` or `shift`.
    pub fn choice(self) -> &'static str {
        match self {
            Align::Start => "start",
            Align::FirstBraking => "braking",
            Align::Shift(_) => "shift",
        }
    }

    /// What a choice and the shift typed beside it say; `None` if the shift is no number.
    pub fn of_choice(choice: &str, shift_text: &str) -> Option<Align> {
        match choice {
            "start" => Some(Align::Start),
            "braking" => Some(Align::FirstBraking),
            _ => shift_text
                .trim()
                .parse()
                .ok()
                .filter(|s: &f64| s.is_finite())
                .map(Align::Shift),
        }
    }
}

/// The time added to `second`'s to draw it on `open`'s axis, as `align` lines them up.
pub fn shift_s(open: &Log, second: &Log, align: Align) -> Option<f64> {
    match align {
        Align::Start => Some(open.time_s.first()? - second.time_s.first()?),
        Align::FirstBraking => Some(first_braking(open)? - first_braking(second)?),
        Align::Shift(s) => Some(s),
    }
}

/// The first time `log` brakes: a_x at most [`BRAKING_M_S2`] for [`BRAKING_HOLD_S`].
pub fn first_braking(log: &Log) -> Option<f64> {
    let (t, ax) = (&log.time_s, &log.longitudinal_accel_m_s2);
    let mut since: Option<f64> = None;
    for (&t, &a) in t.iter().zip(ax) {
        if a <= BRAKING_M_S2 {
            let start = *since.get_or_insert(t);
            if t - start >= BRAKING_HOLD_S {
                return Some(start);
            }
        } else {
            since = None;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log at 100 Hz from `t0` whose a_x is `ax(t)`.
    fn log(t0: f64, ax: impl Fn(f64) -> f64) -> Log {
        let time_s: Vec<f64> = (0..500).map(|k| t0 + k as f64 * 0.01).collect();
        Log {
            longitudinal_accel_m_s2: time_s.iter().map(|&t| ax(t)).collect(),
            vehicle_speed_m_s: vec![20.0; time_s.len()],
            wheel_speed_rad_s: std::array::from_fn(|_| vec![60.0; time_s.len()]),
            wheel_torque_nm: std::array::from_fn(|_| vec![0.0; time_s.len()]),
            time_s,
        }
    }

    #[test]
    fn two_logs_line_up_at_their_start_or_first_braking() {
        // Open: brakes from 2.0 s; second: from 10 s in, brakes from 13.5 s, after a
        // single noisy sample at 11 s that is no braking.
        let open = log(0.0, |t| if t >= 2.0 { -6.0 } else { 0.0 });
        let second = log(10.0, |t| {
            if (t - 11.0).abs() < 0.005 || t >= 13.5 {
                -6.0
            } else {
                0.0
            }
        });
        assert_eq!(shift_s(&open, &second, Align::Start), Some(-10.0));
        let braking = first_braking(&second).unwrap();
        assert!((braking - 13.5).abs() < 1e-9, "{braking}");
        let shift = shift_s(&open, &second, Align::FirstBraking).unwrap();
        assert!((shift - (2.0 - 13.5)).abs() < 1e-9, "{shift}");
        assert_eq!(shift_s(&open, &second, Align::Shift(0.25)), Some(0.25));
        let calm = log(0.0, |_| 0.0);
        assert_eq!(shift_s(&calm, &second, Align::FirstBraking), None);
    }

    #[test]
    fn choices_read_back() {
        assert_eq!(Align::of_choice("start", ""), Some(Align::Start));
        assert_eq!(Align::of_choice("braking", "x"), Some(Align::FirstBraking));
        assert_eq!(
            Align::of_choice("shift", " -1.5 "),
            Some(Align::Shift(-1.5))
        );
        assert_eq!(Align::of_choice("shift", "later"), None);
        assert_eq!(Align::of_choice("shift", "inf"), None);
        for a in [Align::Start, Align::FirstBraking, Align::Shift(1.0)] {
            assert_eq!(
                Align::of_choice(a.choice(), "1").map(Align::choice),
                Some(a.choice())
            );
        }
    }
}
