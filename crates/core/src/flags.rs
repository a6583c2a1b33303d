//! Per-sample quality flags: where a wheel's estimate at a sample cannot be trusted, and
//! why.
//!
//! Contract:
//! - [`SampleFlags`] is a set of flags; an estimate without any is an ordinary one.
//! - The input flags ([`SampleFlags::SKIPPED`]: `missing_input`, `out_of_range`,
//!   `time_not_increasing`) mean the sample was skipped: it changed no state, and its
//!   estimate carries only the held identification.
//! - The flags in [`SampleFlags::NO_MU`] mean μ was computed but does not measure the
//!   road's friction: it stays out of the recognition window, and the sample does not
//!   identify. `mu_implausible`: |μ| is not physical
//!   ([`crate::limits::SignalLimits::max_abs_mu`]); `wheel_locked`: the wheel is locked
//!   or near lock, so the logged torque is the brake's, not the tyre's; `force_balance`:
//!   the four tyre forces do not add up to M·a_x + drag ([`crate::checks`]), so a torque
//!   gain, the mass or the wheel radius is wrong; `force_outlier`: the interval's
//!   force from the wheel model, (T − J·ω̇)/R, the measurement the RLS's innovation is
//!   made of, is beyond twice any tyre force (a wheel-speed dropout, a torque spike),
//!   so the RLS was not updated with it.
//! - The flags in [`SampleFlags::NO_IDENTIFICATION`] keep the sample from identifying
//!   but leave its μ in the window: `low_speed` (below `min_speed_m_s`: no slip),
//!   `stale_input` (the vehicle speed has not changed for longer than a sensor that
//!   works would hold it), `low_rate` (too few samples per window), `low_excitation`
//!   (the window cannot tell roads of different μmax apart: [`crate::window`]'s band),
//!   `ambiguous` (the window's two best roads fit within the ambiguity gate,
//!   `min_confidence`: either could be the road).
//! - `torque_scaled` says the wheels' torques were scaled by the force balance's fitted
//!   gain ([`crate::checks`]); it informs and blocks nothing.
//! - `held` means the identification shown was not updated at this sample.
//! - [`SampleFlags::names`] gives the flags' names in a fixed order (the CLI's `flags`
//!   column joins them with `|`); [`SampleFlags::from_names`] reads them back. The bits
//!   are a file format (Parquet's `flags` column): a flag keeps its bit.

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
        /// The wheel is locked or near lock: μ is the brake's torque, not the tyre's force.
        const WHEEL_LOCKED = 1 << 5;
        /// The tyre forces do not add up to M·a_x + drag.
        const FORCE_BALANCE = 1 << 6;
        /// Below the minimum speed: no slip ratio.
        const LOW_SPEED = 1 << 7;
        /// The vehicle speed is held (a slow or stale sensor).
        const STALE_INPUT = 1 << 8;
        /// Too few samples per recognition window.
        const LOW_RATE = 1 << 9;
        /// The window cannot tell roads of different μmax apart.
        const LOW_EXCITATION = 1 << 10;
        /// The torques were scaled by the force balance's fitted gain, more than the
        /// tolerance from 1.
        const TORQUE_SCALED = 1 << 11;
        /// The wheel model's force over the interval, the RLS's measurement, is beyond
        /// twice any tyre force: the RLS was not updated with it.
        const FORCE_OUTLIER = 1 << 12;
        /// The window's two best roads fit within the ambiguity gate: no identification.
        const AMBIGUOUS = 1 << 13;
    }
}

/// Each flag and its name, in the order [`SampleFlags::names`] gives them.
pub const FLAG_NAMES: [(SampleFlags, &str); 14] = [
    (SampleFlags::MISSING_INPUT, "missing_input"),
    (SampleFlags::OUT_OF_RANGE, "out_of_range"),
    (SampleFlags::TIME_NOT_INCREASING, "time_not_increasing"),
    (SampleFlags::MU_IMPLAUSIBLE, "mu_implausible"),
    (SampleFlags::HELD, "held"),
    (SampleFlags::WHEEL_LOCKED, "wheel_locked"),
    (SampleFlags::FORCE_BALANCE, "force_balance"),
    (SampleFlags::LOW_SPEED, "low_speed"),
    (SampleFlags::STALE_INPUT, "stale_input"),
    (SampleFlags::LOW_RATE, "low_rate"),
    (SampleFlags::LOW_EXCITATION, "low_excitation"),
    (SampleFlags::TORQUE_SCALED, "torque_scaled"),
    (SampleFlags::FORCE_OUTLIER, "force_outlier"),
    (SampleFlags::AMBIGUOUS, "ambiguous"),
];

/// The flags that are counted ([`FlagCounts`]): all but `held`, in [`FLAG_NAMES`] order.
pub const COUNTED: [(SampleFlags, &str); FLAG_NAMES.len() - 1] = {
    let mut counted = [FLAG_NAMES[0]; FLAG_NAMES.len() - 1];
    let (mut from, mut to) = (0, 0);
    while from < FLAG_NAMES.len() {
        if FLAG_NAMES[from].0.bits() != SampleFlags::HELD.bits() {
            counted[to] = FLAG_NAMES[from];
            to += 1;
        }
        from += 1;
    }
    counted
};

impl SampleFlags {
    /// The flags that mean the sample was skipped.
    pub const SKIPPED: SampleFlags = SampleFlags::MISSING_INPUT
        .union(SampleFlags::OUT_OF_RANGE)
        .union(SampleFlags::TIME_NOT_INCREASING);

    /// The flags that mean μ does not measure the road: kept out of the window.
    pub const NO_MU: SampleFlags = SampleFlags::MU_IMPLAUSIBLE
        .union(SampleFlags::WHEEL_LOCKED)
        .union(SampleFlags::FORCE_BALANCE)
        .union(SampleFlags::FORCE_OUTLIER);

    /// The flags that keep a sample from identifying.
    pub const NO_IDENTIFICATION: SampleFlags = SampleFlags::SKIPPED
        .union(SampleFlags::NO_MU)
        .union(SampleFlags::LOW_SPEED)
        .union(SampleFlags::STALE_INPUT)
        .union(SampleFlags::LOW_RATE)
        .union(SampleFlags::LOW_EXCITATION)
        .union(SampleFlags::AMBIGUOUS);

    /// The flags [`crate::checks::VehicleChecks`] raises for all four wheels.
    pub const VEHICLE: SampleFlags = SampleFlags::FORCE_BALANCE
        .union(SampleFlags::STALE_INPUT)
        .union(SampleFlags::LOW_RATE)
        .union(SampleFlags::TORQUE_SCALED);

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

/// How many of a wheel's samples carried each flag but `held`, in [`COUNTED`] order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FlagCounts {
    counts: [u64; COUNTED.len()],
}

impl FlagCounts {
    /// Counts one sample's flags.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    pub fn add(&mut self, flags: SampleFlags) {
        if flags.difference(SampleFlags::HELD).is_empty() {
            return;
        }
        for (count, (flag, _)) in self.counts.iter_mut().zip(COUNTED) {
            *count += u64::from(flags.contains(flag));
        }
    }

    /// How many samples carried `flag` (0 for `held`, which is not counted).
    pub fn of(&self, flag: SampleFlags) -> u64 {
        COUNTED
            .iter()
            .position(|(f, _)| *f == flag)
            .map_or(0, |i| self.counts[i])
    }

    /// The counts as (flag name, count), in [`COUNTED`] order.
    pub fn named(&self) -> [(&'static str, u64); COUNTED.len()] {
        std::array::from_fn(|i| (COUNTED[i].1, self.counts[i]))
    }

    /// Samples skipped: those with an input flag.
    pub fn skipped(&self) -> u64 {
        self.of(SampleFlags::MISSING_INPUT)
            + self.of(SampleFlags::OUT_OF_RANGE)
            + self.of(SampleFlags::TIME_NOT_INCREASING)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test(unsupported = test)]
    fn names_round_trip_and_unknown_names_are_refused() {
        let flags = SampleFlags::HELD | SampleFlags::OUT_OF_RANGE | SampleFlags::WHEEL_LOCKED;
        let text: Vec<&str> = flags.names().collect();
        assert_eq!(text, ["out_of_range", "held", "wheel_locked"]);
        assert_eq!(SampleFlags::from_names(&text.join("|")), Some(flags));
        assert_eq!(SampleFlags::from_names(""), Some(SampleFlags::empty()));
        assert_eq!(SampleFlags::from_names("held|lockd"), None);
        // Every flag has one name, and every name one flag.
        let all = FLAG_NAMES
            .iter()
            .fold(SampleFlags::empty(), |all, (flag, _)| all | *flag);
        assert_eq!(all, SampleFlags::all());
        assert_eq!(all.names().count(), FLAG_NAMES.len());
        // Every flag but `held` is counted, once.
        let counted: Vec<_> = COUNTED.iter().map(|(f, _)| *f).collect();
        let expected: Vec<_> = FLAG_NAMES
            .iter()
            .map(|(f, _)| *f)
            .filter(|f| *f != SampleFlags::HELD)
            .collect();
        assert_eq!(counted, expected);
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn counts_add_up() {
        let mut counts = FlagCounts::default();
        counts.add(SampleFlags::MISSING_INPUT | SampleFlags::OUT_OF_RANGE);
        counts.add(SampleFlags::MU_IMPLAUSIBLE | SampleFlags::HELD);
        counts.add(SampleFlags::TIME_NOT_INCREASING);
        counts.add(SampleFlags::HELD);
        counts.add(SampleFlags::WHEEL_LOCKED | SampleFlags::LOW_EXCITATION);
        assert_eq!(counts.skipped(), 3);
        assert_eq!(counts.of(SampleFlags::HELD), 0);
        assert_eq!(counts.of(SampleFlags::WHEEL_LOCKED), 1);
        let named = counts.named();
        assert_eq!(named[0], ("missing_input", 1));
        assert_eq!(named[3], ("mu_implausible", 1));
        assert_eq!(named[4], ("wheel_locked", 1));
        assert_eq!(named[9], ("low_excitation", 1));
        assert_eq!(named.iter().map(|(_, n)| n).sum::<u64>(), 6);
    }
}
