//! The four wheels of a vehicle, in the logs' order (fl, fr, rl, rr).
//!
//! Contract: a [`Wheel`] is one of four, so indexing a per-wheel array with
//! [`Wheel::index`] is always in range; [`Wheel::from_index`] is the one way back from a
//! number, and it refuses anything above 3.

/// The four wheels, in log order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Wheel {
    FrontLeft,
    FrontRight,
    RearLeft,
    RearRight,
}

impl Wheel {
    pub const ALL: [Wheel; 4] = [
        Wheel::FrontLeft,
        Wheel::FrontRight,
        Wheel::RearLeft,
        Wheel::RearRight,
    ];

    /// `fl`, `fr`, `rl` or `rr`, as in the CLI's `wheel` column and the log's channel names.
    pub fn code(self) -> &'static str {
        match self {
            Wheel::FrontLeft => "fl",
            Wheel::FrontRight => "fr",
            Wheel::RearLeft => "rl",
            Wheel::RearRight => "rr",
        }
    }

    /// The wheel whose [`Wheel::code`] is `code`, if any.
    pub fn from_code(code: &str) -> Option<Wheel> {
        Wheel::ALL.into_iter().find(|w| w.code() == code)
    }

    /// The wheel's place in per-wheel arrays (0 for fl … 3 for rr).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The wheel at `index` in per-wheel arrays, if there is one.
    pub fn from_index(index: usize) -> Option<Wheel> {
        Wheel::ALL.get(index).copied()
    }

    pub fn is_front(self) -> bool {
        matches!(self, Wheel::FrontLeft | Wheel::FrontRight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexes_go_both_ways() {
        for (i, w) in Wheel::ALL.into_iter().enumerate() {
            assert_eq!(w.index(), i);
            assert_eq!(Wheel::from_index(i), Some(w));
        }
        assert_eq!(Wheel::from_index(4), None);
    }
}
