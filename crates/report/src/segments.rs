//! The identification as road segments: per wheel, in time order, each run of one
//! recognised road (or of none), so that an engineer reads when the road changed.
//!
//! Contract:
//! - A segment is a maximal run of consecutive samples with the same recognised road, or
//!   with none ("not identified"). It starts at its first sample's time and ends where the
//!   next segment starts (the last one at the log's last sample), so the segments tile the
//!   log.
//! - Its μmax, band and s_op are the medians (nearest rank) of its samples' values; NaN
//!   for a segment without an identification. Its sliding μ is the median of the
//!   samples that carry one (a locked wheel's); NaN where none does.
//! - Its flags are the counts of each flag over its samples ([`FlagCounts`]: `held` is not
//!   counted; a held identification's segment is its road's).
//! - [`csv`] writes the table with [`HEADER`]'s columns, as `roadid segments` prints it.

use std::fmt::Write as _;

use roadid_core::{FlagCounts, Road, SampleFlags, Wheel};

use crate::analysis::Analysis;
use crate::series::WheelSeries;

/// One run of one recognised road on one wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub from_s: f64,
    pub to_s: f64,
    /// The road's index in the road table; `None`: not identified.
    pub road: Option<usize>,
    pub samples: usize,
    pub mu_max: f64,
    pub mu_max_lo: f64,
    pub mu_max_hi: f64,
    pub optimal_slip: f64,
    pub mu_sliding: f64,
    pub flags: FlagCounts,
}

impl Segment {
    /// Its length \[s\].
    pub fn duration_s(&self) -> f64 {
        self.to_s - self.from_s
    }

    /// The flags raised in it, `name:count` separated by spaces, in the flags' order.
    pub fn flags_text(&self) -> String {
        let named = self.flags.named();
        let raised = named.iter().filter(|(_, n)| *n > 0);
        raised
            .map(|(name, n)| format!("{name}:{n}"))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The columns of [`Segment::cells`], as the page's and the report's tables head them.
pub const CELLS: [&str; 8] = [
    "from (s)",
    "to (s)",
    "road",
    "μmax",
    "μmax band",
    "s_op",
    "sliding μ (locked)",
    "flags",
];

/// At most this many segments a wheel are shown in a table (the page's, the report's);
/// `roadid segments` prints them all.
pub const SHOWN: usize = 200;

impl Segment {
    /// The segment as a table's cells ([`CELLS`]), its road named from `roads`: times to
    /// the millisecond, μ and slip to 3 decimals, "–" where there is none.
    pub fn cells(&self, roads: &[Road]) -> [String; 8] {
        let road = self.road.and_then(|r| roads.get(r));
        let value = |x: f64| crate::format::fixed(x.is_finite().then_some(x), 3);
        let band = if self.mu_max_lo.is_finite() && self.mu_max_hi.is_finite() {
            format!("{}–{}", value(self.mu_max_lo), value(self.mu_max_hi))
        } else {
            "–".into()
        };
        let flags = self.flags_text();
        [
            format!("{:.3}", self.from_s),
            format!("{:.3}", self.to_s),
            road.map_or_else(|| "not identified".into(), |r| r.name.clone()),
            value(self.mu_max),
            band,
            value(self.optimal_slip),
            value(self.mu_sliding),
            if flags.is_empty() {
                "–".into()
            } else {
                flags
            },
        ]
    }
}

/// The segments of one wheel's `series` over the log's `time_s`.
pub fn segments(series: &WheelSeries, time_s: &[f64]) -> Vec<Segment> {
    let n = series.road.len().min(time_s.len());
    let road_at = |i: usize| {
        let r = series.road[i];
        (!r.is_nan()).then_some(r as usize)
    };
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=n {
        if i == n || road_at(i) != road_at(start) {
            let to_s = time_s[i.min(n - 1)];
            out.push(segment(
                series,
                time_s[start],
                to_s,
                start..i,
                road_at(start),
            ));
            start = i;
        }
    }
    out
}

fn segment(
    series: &WheelSeries,
    from_s: f64,
    to_s: f64,
    samples: std::ops::Range<usize>,
    road: Option<usize>,
) -> Segment {
    let median = |column: &[f64]| {
        // A column shorter than the road's (none kept) has no values.
        let values = column.get(samples.clone()).unwrap_or(&[]);
        let mut values: Vec<f64> = values.iter().copied().filter(|v| !v.is_nan()).collect();
        let [m] = crate::metrics::quantiles(&mut values, [0.5]);
        m.unwrap_or(f64::NAN)
    };
    let mut flags = FlagCounts::default();
    for &bits in &series.flags[samples.clone()] {
        flags.add(SampleFlags::from_bits_truncate(bits as u16));
    }
    Segment {
        from_s,
        to_s,
        road,
        samples: samples.len(),
        mu_max: median(&series.mu_max),
        mu_max_lo: median(&series.mu_max_lo),
        mu_max_hi: median(&series.mu_max_hi),
        optimal_slip: median(&series.optimal_slip),
        mu_sliding: median(&series.mu_sliding),
        flags,
    }
}

/// The segment table's columns.
pub const HEADER: &str =
    "wheel,from_s,to_s,road,mu_max_median,mu_max_lo,mu_max_hi,s_op_median,mu_sliding_median,samples,flags";

/// Every wheel's segments of `analysis` as CSV (a header, then a row a segment, wheel by
/// wheel); μ and slip to 4 decimals, times to the microsecond, empty for none.
pub fn csv(analysis: &Analysis) -> String {
    let mut out = format!("{HEADER}\n");
    for wheel in Wheel::ALL {
        let series = &analysis.wheels[wheel.index()];
        for s in segments(series, &analysis.time_s) {
            let road = s.road.and_then(|r| analysis.roads.get(r));
            let number = |x: f64| {
                if x.is_finite() {
                    format!("{x:.4}")
                } else {
                    String::new()
                }
            };
            let _ = writeln!(
                out,
                "{},{:.6},{:.6},{},{},{},{},{},{},{},{}",
                wheel.code(),
                s.from_s,
                s.to_s,
                road.map_or("", |r| r.name.as_str()),
                number(s.mu_max),
                number(s.mu_max_lo),
                number(s.mu_max_hi),
                number(s.optimal_slip),
                number(s.mu_sliding),
                s.samples,
                s.flags_text(),
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    const NAN: f64 = f64::NAN;

    #[wasm_bindgen_test(unsupported = test)]
    fn segments_by_hand() {
        // Not identified twice, road 0 three times, road 1 twice, then not identified.
        let time: Vec<f64> = (0..8).map(|i| f64::from(i) / 10.0).collect();
        let low_speed = f64::from(SampleFlags::LOW_SPEED.bits());
        let held_low = f64::from((SampleFlags::HELD | SampleFlags::LOW_EXCITATION).bits());
        let series = WheelSeries {
            road: vec![NAN, NAN, 0.0, 0.0, 0.0, 1.0, 1.0, NAN],
            mu_max: vec![NAN, NAN, 0.8, 0.9, 0.85, 0.3, 0.31, NAN],
            mu_max_lo: vec![NAN, NAN, 0.7, 0.8, 0.75, 0.2, 0.21, NAN],
            mu_max_hi: vec![NAN, NAN, 0.9, 1.0, 0.95, 0.4, 0.41, NAN],
            optimal_slip: vec![NAN, NAN, 0.17, 0.17, 0.13, 0.06, 0.06, NAN],
            mu_sliding: vec![NAN, NAN, NAN, NAN, NAN, 0.35, NAN, 0.4],
            flags: vec![0.0, low_speed, 0.0, 0.0, held_low, 0.0, 0.0, 0.0],
            ..WheelSeries::default()
        };
        let s = segments(&series, &time);
        let spans: Vec<(f64, f64, Option<usize>, usize)> = s
            .iter()
            .map(|s| (s.from_s, s.to_s, s.road, s.samples))
            .collect();
        assert_eq!(
            spans,
            [
                (0.0, 0.2, None, 2),
                (0.2, 0.5, Some(0), 3),
                (0.5, 0.7, Some(1), 2),
                (0.7, 0.7, None, 1)
            ]
        );
        // Medians by nearest rank: of 0.8, 0.9, 0.85 the second smallest; of 0.3, 0.31
        // the smaller.
        assert_eq!(
            (s[1].mu_max, s[1].mu_max_lo, s[1].mu_max_hi),
            (0.85, 0.75, 0.95)
        );
        assert_eq!((s[1].optimal_slip, s[2].mu_max), (0.17, 0.3));
        assert!(s[0].mu_max.is_nan() && s[3].optimal_slip.is_nan());
        // A sliding μ where a sample has one.
        assert!(s[1].mu_sliding.is_nan());
        assert_eq!((s[2].mu_sliding, s[3].mu_sliding), (0.35, 0.4));
        // Flags counted per segment; `held` is not.
        assert_eq!(s[0].flags_text(), "low_speed:1");
        assert_eq!(s[1].flags_text(), "low_excitation:1");
        assert_eq!(s[2].flags_text(), "");
        assert!(segments(&WheelSeries::default(), &[]).is_empty());
    }

    /// The simulator's joint braking (dry asphalt, wet asphalt, snow): the segments tile
    /// the log, and those of 0.3 s or more follow the truth's roads in order, each change
    /// within 0.5 s after the truth's (the identification's latency).
    #[test]
    fn the_joint_braking_segments_follow_the_truth() {
        let sim = roadid_sim::simulate(
            &roadid_sim::scenario("paper-joint-braking").unwrap(),
            roadid_sim::SimOptions::default(),
        );
        let truth = sim.truth();
        let config = roadid_core::Config::default();
        let analysis = crate::analyse(&sim.log, &truth, &config).unwrap();
        let time = &analysis.time_s;
        for wheel in Wheel::ALL {
            let s = segments(&analysis.wheels[wheel.index()], time);
            assert_eq!(s.first().map(|s| s.from_s), time.first().copied());
            assert_eq!(s.last().map(|s| s.to_s), time.last().copied());
            assert!(s.windows(2).all(|p| p[0].to_s == p[1].from_s));
            assert_eq!(s.iter().map(|s| s.samples).sum::<usize>(), time.len());
            // The truth's changes: (time, road name).
            let labels = truth.road[wheel.index()].as_ref().unwrap();
            let mut changes: Vec<(f64, &str)> = Vec::new();
            for (i, &t) in time.iter().enumerate() {
                let road = labels.get(i).unwrap();
                if changes.last().is_none_or(|c| c.1 != road) {
                    changes.push((t, road));
                }
            }
            let long: Vec<(f64, &str)> = (s.iter())
                .filter(|s| s.duration_s() >= 0.3)
                .filter_map(|s| Some((s.from_s, analysis.roads.get(s.road?)?.name.as_str())))
                .collect();
            let names: Vec<&str> = long.iter().map(|c| c.1).collect();
            let want: Vec<&str> = changes.iter().map(|c| c.1).collect();
            assert_eq!(names, want, "{wheel:?}");
            for ((got, _), (truth, _)) in long.iter().zip(&changes).skip(1) {
                assert!(
                    got - truth >= 0.0 && got - truth <= 0.5,
                    "{wheel:?}: {got} vs {truth}"
                );
            }
        }
        let csv = csv(&analysis);
        assert!(csv.starts_with(HEADER));
        assert!(csv.contains("\nfl,") && csv.contains(",snow,"), "{csv}");
    }
}
