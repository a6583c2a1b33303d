//! Per-sample quality flags: where a wheel's estimate at a sample cannot be trusted, and
//! why.
//!
//! Contract:
//! - [`SampleFlags`] is a set of flags; an estimate without any is an ordinary one.
//! - The input flags (`missing_input`, `out_of_range`, `time_not_increasing`) mean the
//!   sample was skipped: it changed no state, and its estimate carries only the held
//!   identification. `mu_implausible` means μ was computed but is not physical
//!   ([`crate::limits::SignalLimits::max_abs_mu`]), so it stayed out of the recognition
//!   window. `held` means the identification shown was not updated at this sample.
//! - [`SampleFlags::names`] gives the flags' names in a fixed order (the CLI's `flags`
//!   column joins them with `|`); [`SampleFlags::from_names`] reads them back.

use bitflags::bitflags;

bitflags! {
    /// The flags of one wheel's estimate at one sample.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub struct SampleFlags: u16 {
        /// A signal the wheel needs was not finite, or a sentinel: the sample is skipped.
        const MISSING_INPUT = 1 << 0;
        /// A signal the wheel needs was outside its plausible range: the sample is skipped.
        const OUT_OF_RANGE = 1 << 1;
        /// The time did not increase: the sample is skipped.
        const TIME_NOT_INCREASING = 1 << 2;
        /// |μ| beyond what is physical: kept out of the recognition window.
        const MU_IMPLAUSIBLE = 1 << 3;
        /// The identification is held from an earlier sample.
        const HELD = 1 << 4;
    }
}

/// Each flag and its name, in the order [`SampleFlags::names`] gives them.
pub const FLAG_NAMES: [(SampleFlags, &str); 5] = [
    (SampleFlags::MISSING_INPUT, "missing_input"),
    (SampleFlags::OUT_OF_RANGE, "out_of_range"),
    (SampleFlags::TIME_NOT_INCREASING, "time_not_increasing"),
    (SampleFlags::MU_IMPLAUSIBLE, "mu_implausible"),
    (SampleFlags::HELD, "held"),
];

impl SampleFlags {
    /// The flags that mean the sample was skipped.
    pub const SKIPPED: SampleFlags = SampleFlags::MISSING_INPUT
        .union(SampleFlags::OUT_OF_RANGE)
        .union(SampleFlags::TIME_NOT_INCREASING);

    /// The names of the flags that are set, in [`FLAG_NAMES`] order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        FLAG_NAMES
            .into_iter()
            .filter(move |(flag, _)| self.contains(*flag))
            .map(|(_, name)| name)
    }

    /// The flags named in `text`, joined by `|` (empty: none); `None` for an unknown name.
    pub fn from_names(text: &str) -> Option<SampleFlags> {
        text.split('|').filter(|name| !name.is_empty()).try_fold(
            SampleFlags::empty(),
            |flags, name| {
                let (flag, _) = FLAG_NAMES.iter().find(|(_, n)| *n == name)?;
                Some(flags | *flag)
            },
        )
    }
}

/// How many of a wheel's samples carried each flag but `held`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FlagCounts {
    pub missing_input: u64,
    pub out_of_range: u64,
    pub time_not_increasing: u64,
    pub mu_implausible: u64,
}

impl FlagCounts {
    /// Counts one sample's flags.
    pub fn add(&mut self, flags: SampleFlags) {
        let one = |flag| u64::from(flags.contains(flag));
        self.missing_input += one(SampleFlags::MISSING_INPUT);
        self.out_of_range += one(SampleFlags::OUT_OF_RANGE);
        self.time_not_increasing += one(SampleFlags::TIME_NOT_INCREASING);
        self.mu_implausible += one(SampleFlags::MU_IMPLAUSIBLE);
    }

    /// The counts as (flag name, count), in [`FLAG_NAMES`] order.
    pub fn named(&self) -> [(&'static str, u64); 4] {
        let counts = [
            self.missing_input,
            self.out_of_range,
            self.time_not_increasing,
            self.mu_implausible,
        ];
        std::array::from_fn(|i| (FLAG_NAMES[i].1, counts[i]))
    }

    /// Samples skipped: those with an input flag.
    pub fn skipped(&self) -> u64 {
        self.missing_input + self.out_of_range + self.time_not_increasing
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn names_round_trip_and_unknown_names_are_refused() {
        let flags = SampleFlags::HELD | SampleFlags::OUT_OF_RANGE;
        let text: Vec<&str> = flags.names().collect();
        assert_eq!(text, ["out_of_range", "held"]);
        assert_eq!(SampleFlags::from_names(&text.join("|")), Some(flags));
        assert_eq!(SampleFlags::from_names(""), Some(SampleFlags::empty()));
        assert_eq!(SampleFlags::from_names("held|lockd"), None);
        // Every flag has one name, and every name one flag.
        let all = FLAG_NAMES
            .iter()
            .fold(SampleFlags::empty(), |all, (flag, _)| all | *flag);
        assert_eq!(all, SampleFlags::all());
        assert_eq!(all.names().count(), FLAG_NAMES.len());
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn counts_add_up() {
        let mut counts = FlagCounts::default();
        counts.add(SampleFlags::MISSING_INPUT | SampleFlags::OUT_OF_RANGE);
        counts.add(SampleFlags::MU_IMPLAUSIBLE | SampleFlags::HELD);
        counts.add(SampleFlags::TIME_NOT_INCREASING);
        assert_eq!(counts.skipped(), 3);
        assert_eq!(
            counts.named(),
            [
                ("missing_input", 1),
                ("out_of_range", 1),
                ("time_not_increasing", 1),
                ("mu_implausible", 1)
            ]
        );
    }
}
