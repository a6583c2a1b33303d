//! How well an identification did: the figures an engineer tunes against.
//!
//! Contract: [`crate::metrics()`] is pure arithmetic over an [`crate::Analysis`], for one wheel;
//! [`wheel_metrics`] the same over that wheel's parts alone ([`WheelParts`]), as a Web
//! Worker has them (a test checks the two agree). The figures serialise (serde), to travel
//! from a worker.
//! - Always: the share of samples identified, the number of road switches, and the time
//!   spent on each road (a sample counts for the interval to the next one).
//! - With truth (`mu_max_true`, and `road_true` for the road figures):
//!   - the share of samples whose recognised road is the true one (by name; a true road
//!     that is not in the table is never "correct", and then μmax error is the figure);
//!   - |μmax − true μmax| over identified samples: median and 95th percentile;
//!   - per change of the true road: the latency from the change to the first sample
//!     recognising the new road before the next change (`None`: not recognised);
//!   - false switches: switches to a road that is not the true one at that sample.

use roadid_core::{FlagCounts, Road, SampleFlags, Wheel};
use roadid_io::{Labels, Truth};
use serde::{Deserialize, Serialize};

use crate::series::WheelSeries;

/// One road change of the truth and how long the identification took to follow it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChangeLatency {
    pub time_s: f64,
    pub road: String,
    pub latency_s: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TruthMetrics {
    pub correct_road_share: Option<f64>,
    pub mu_max_error_median: Option<f64>,
    pub mu_max_error_p95: Option<f64>,
    pub changes: Vec<ChangeLatency>,
    pub false_switches: Option<usize>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WheelMetrics {
    pub identified_share: f64,
    pub switches: usize,
    /// (road name, seconds recognised), in table order, roads never recognised left out.
    pub time_per_road_s: Vec<(String, f64)>,
    /// `None` when the log has no truth for this wheel.
    pub truth: Option<TruthMetrics>,
    /// (flag name, samples) for each quality flag but `held` that some sample carries,
    /// in `roadid_core::flags::COUNTED` order.
    #[serde(default)]
    pub flagged: Vec<(String, usize)>,
}

/// How many of `flags`' samples (bits as f64) carry each counted flag, those that some do.
fn flag_counts(flags: &[f64]) -> Vec<(String, usize)> {
    let mut counts = FlagCounts::default();
    for &bits in flags {
        counts.add(SampleFlags::from_bits_truncate(bits as u16));
    }
    counts
        .named()
        .into_iter()
        .filter(|&(_, n)| n > 0)
        .map(|(name, n)| (name.to_string(), n as usize))
        .collect()
}

/// The quantiles `qs` (ascending, nearest rank) of `values`, which it reorders: the
/// values a sort would put at those ranks, found by selection in O(n) rather than a sort
/// in O(n log n): every re-run on a log with truth computes them for every wheel. Each is
/// selected among the values above the one before, so the second costs what is left of
/// the first's selection, not a second pass over everything.
pub(crate) fn quantiles<const N: usize>(values: &mut [f64], qs: [f64; N]) -> [Option<f64>; N] {
    let n = values.len();
    let mut from = 0;
    qs.map(|q| {
        let rank = ((q * n as f64).ceil() as usize).clamp(1, n.max(1)) - 1;
        if rank >= n {
            return None;
        }
        // Everything from `from` on is at least every value selected so far.
        let at = if rank < from {
            values[from - 1]
        } else {
            let (_, &mut at, _) =
                values[from..].select_nth_unstable_by(rank - from, f64::total_cmp);
            at
        };
        from = from.max(rank + 1);
        Some(at)
    })
}

/// What one wheel's metrics are computed from: its series, the log's time, the road table
/// and the wheel's truth. A Web Worker that has just computed the series has them all.
pub struct WheelParts<'a> {
    pub series: &'a WheelSeries,
    pub time_s: &'a [f64],
    pub roads: &'a [Road],
    pub true_road: Option<&'a Labels>,
    pub true_mu_max: Option<&'a [f64]>,
}

impl<'a> WheelParts<'a> {
    /// Wheel `wheel`'s parts, its truth taken from the log's `truth`.
    pub fn new(
        series: &'a WheelSeries,
        time_s: &'a [f64],
        roads: &'a [Road],
        truth: &'a Truth,
        wheel: Wheel,
    ) -> Self {
        let w = wheel.index();
        Self {
            series,
            time_s,
            roads,
            true_road: truth.road[w].as_ref(),
            true_mu_max: truth.mu_max[w].as_deref(),
        }
    }
}

/// [`crate::metrics()`] of one wheel from its parts.
pub fn wheel_metrics(parts: &WheelParts) -> WheelMetrics {
    let s = parts.series;
    let t = parts.time_s;
    let n = s.road.len().min(t.len());
    let road = |i: usize| Some(s.road[i]).filter(|r| !r.is_nan()).map(|r| r as usize);
    let name = |j: usize| parts.roads.get(j).map(|r| r.name.as_str());
    let dt = |i: usize| if i + 1 < n { t[i + 1] - t[i] } else { 0.0 };

    let mut seconds = vec![0.0; parts.roads.len()];
    let mut switch_at = Vec::new();
    let mut last = None;
    for i in 0..n {
        if let Some(j) = road(i) {
            if let Some(s) = seconds.get_mut(j) {
                *s += dt(i);
            }
            if last.is_some_and(|l| l != j) {
                switch_at.push(i);
            }
            last = Some(j);
        }
    }
    let identified = (0..n).filter(|&i| road(i).is_some()).count();
    let time_per_road_s = seconds
        .iter()
        .enumerate()
        .filter(|(_, &s)| s > 0.0)
        .filter_map(|(j, &s)| Some((name(j)?.to_string(), s)))
        .collect();

    let (true_road, true_mu) = (parts.true_road, parts.true_mu_max);
    // Each table road's label in the truth, if it has one: the names are compared once
    // per road, and then each sample's codes (the labels are distinct, so the names are
    // equal exactly when the codes are).
    let labels = true_road.map_or(&[][..], Labels::labels);
    let label_of_road: Vec<Option<u32>> = parts
        .roads
        .iter()
        .map(|r| labels.iter().position(|l| *l == r.name).map(|k| k as u32))
        .collect();
    let truth = (true_road.is_some() || true_mu.is_some()).then(|| {
        let is_true = |i: usize| -> bool {
            let truth = true_road.and_then(|r| r.codes().get(i));
            let label = road(i).and_then(|j| label_of_road.get(j).copied().flatten());
            label.is_some_and(|k| Some(&k) == truth)
        };
        let mut errors: Vec<f64> = true_mu.map_or(Vec::new(), |mu| {
            (0..n)
                .filter_map(|i| {
                    Some((s.mu_max.get(i)? - mu.get(i)?).abs()).filter(|e| e.is_finite())
                })
                .collect()
        });
        let [median, p95] = quantiles(&mut errors, [0.5, 0.95]);
        // A sample whose true road is an empty label has none known (truth marked on part
        // of a log): it is left out of the share, the switches and the changes.
        let known = |i: usize| true_road.is_some_and(|r| known_road(r, i));
        let known_samples = (0..n).filter(|&i| known(i)).count();
        TruthMetrics {
            correct_road_share: true_road.and_then(|_| {
                let right = (0..n).filter(|&i| is_true(i)).count();
                (known_samples > 0).then(|| right as f64 / known_samples as f64)
            }),
            mu_max_error_median: median,
            mu_max_error_p95: p95,
            changes: true_road.map_or(Vec::new(), |r| latencies(t, r, n, &is_true)),
            false_switches: true_road.map(|_| {
                let false_switch = |i: usize| known(i) && !is_true(i);
                switch_at.iter().filter(|&&i| false_switch(i)).count()
            }),
        }
    });
    WheelMetrics {
        identified_share: identified as f64 / n.max(1) as f64,
        switches: switch_at.len(),
        time_per_road_s,
        truth,
        flagged: flag_counts(&s.flags),
    }
}

/// Whether sample `i` has a known true road: its label is not empty (truth marked on part
/// of a log leaves the rest empty).
fn known_road(truth: &Labels, i: usize) -> bool {
    truth.get(i).is_some_and(|l| !l.is_empty())
}

fn latencies(
    t: &[f64],
    truth: &Labels,
    n: usize,
    is_true: &dyn Fn(usize) -> bool,
) -> Vec<ChangeLatency> {
    let codes = truth.codes();
    let n = n.min(codes.len());
    // A change is where a known road starts that differs from the last known one before it
    // (samples of no known road, an empty label, between them or not).
    let known = |i: usize| known_road(truth, i);
    let mut changes: Vec<usize> = Vec::new();
    let mut last_known = (0..n).find(|&i| known(i)).map(|i| codes[i]);
    for (i, &code) in codes.iter().enumerate().take(n).skip(1) {
        if known(i) {
            if Some(code) != last_known {
                changes.push(i);
            }
            last_known = Some(code);
        }
    }
    changes
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let end = changes.get(k + 1).copied().unwrap_or(n);
            ChangeLatency {
                time_s: t[i],
                road: truth.get(i).unwrap_or_default().to_string(),
                latency_s: (i..end).find(|&j| is_true(j)).map(|j| t[j] - t[i]),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{metrics, Analysis};
    use roadid_core::paper_road_table;

    const NONE: f64 = f64::NAN;

    /// Ten samples 0.1 s apart; truth snow for 5 then ice; ice is road 0, snow road 1.
    fn analysis() -> Analysis {
        let mut a = Analysis {
            time_s: (0..10).map(|i| i as f64 * 0.1).collect(),
            vehicle_speed_m_s: vec![10.0; 10].into(),
            wheels: Default::default(),
            roads: paper_road_table(),
            window_s: 0.2,
            derived: Default::default(),
            truth: Default::default(),
            skipped: [0; 4],
        };
        //                 0     1    2    3    4    5    6    7    8    9
        let fl = std::sync::Arc::make_mut(&mut a.wheels[0]);
        fl.road = vec![NONE, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
        fl.mu_max = vec![NONE, 0.2, 0.05, 0.2, 0.2, 0.2, 0.2, 0.05, 0.05, 0.06];
        let truth_road: Vec<&str> = (0..10)
            .map(|i| if i < 5 { "snow" } else { "ice" })
            .collect();
        let truth = std::sync::Arc::make_mut(&mut a.truth);
        truth.road[0] = Some(Labels::from_texts(&truth_road));
        truth.mu_max[0] = Some((0..10).map(|i| if i < 5 { 0.19 } else { 0.05 }).collect());
        a
    }

    #[test]
    fn figures_by_hand() {
        let m = metrics(&analysis(), Wheel::FrontLeft);
        assert!((m.identified_share - 0.9).abs() < 1e-12);
        // snow → ice (2) → snow (3) → ice (7): three switches.
        assert_eq!(m.switches, 3);
        // ice at 2, 7, 8, 9 (the last sample counts for no time): 0.3 s; snow at 1, 3–6: 0.5 s.
        let times: Vec<(String, f64)> = m
            .time_per_road_s
            .iter()
            .map(|(n, s)| (n.clone(), (s * 1e9).round() / 1e9))
            .collect();
        assert_eq!(times, [("ice".to_string(), 0.3), ("snow".to_string(), 0.5)]);
        let t = m.truth.unwrap();
        // Correct: 1, 3, 4 (snow) and 7, 8, 9 (ice): 6 of 10.
        assert_eq!(t.correct_road_share, Some(0.6));
        // Errors at 1–9: 0.01, 0.14, 0.01, 0.01, 0.15, 0.15, 0, 0, 0.01 → median 0.01, p95 0.15.
        assert!((t.mu_max_error_median.unwrap() - 0.01).abs() < 1e-12);
        assert!((t.mu_max_error_p95.unwrap() - 0.15).abs() < 1e-12);
        // The truth changes to ice at 0.5 s; ice is recognised at 0.7 s.
        assert_eq!(t.changes.len(), 1);
        assert_eq!(t.changes[0].road, "ice");
        assert!((t.changes[0].latency_s.unwrap() - 0.2).abs() < 1e-12);
        // Switches at 2 (to ice, truth snow: false), 3 (to snow, true), 7 (to ice, true).
        assert_eq!(t.false_switches, Some(1));
    }

    /// Truth known on part of the log only (marked by an engineer): samples 0, 1 and 5
    /// have none (an empty label) and are left out of the share and the switches.
    #[test]
    fn figures_by_hand_with_truth_on_part_of_the_log() {
        let mut a = analysis();
        let road = [
            "", "", "snow", "snow", "snow", "", "ice", "ice", "ice", "ice",
        ];
        std::sync::Arc::make_mut(&mut a.truth).road[0] = Some(Labels::from_texts(&road));
        let t = metrics(&a, Wheel::FrontLeft).truth.unwrap();
        // Known: 2–4 and 6–9 (7 samples); right: 3, 4 (snow), 7, 8, 9 (ice).
        assert_eq!(t.correct_road_share, Some(5.0 / 7.0));
        // One change, to ice at 0.6 s (from snow, the last known road before it); ice is
        // recognised at 0.7 s.
        assert_eq!(t.changes.len(), 1);
        // (Time 6 × 0.1 in f64.)
        assert_eq!(
            (t.changes[0].time_s, t.changes[0].road.as_str()),
            (6.0 * 0.1, "ice")
        );
        assert!((t.changes[0].latency_s.unwrap() - 0.1).abs() < 1e-12);
        // Switches at 2 (truth snow: false), 3 and 7 (true).
        assert_eq!(t.false_switches, Some(1));
        // No sample with a known road: no share.
        let none = [""; 10];
        std::sync::Arc::make_mut(&mut a.truth).road[0] = Some(Labels::from_texts(&none));
        let t = metrics(&a, Wheel::FrontLeft).truth.unwrap();
        assert_eq!(
            (t.correct_road_share, t.changes.len(), t.false_switches),
            (None, 0, Some(0))
        );
    }

    #[test]
    fn without_truth_only_the_plain_figures() {
        let mut a = analysis();
        a.truth = Default::default();
        let m = metrics(&a, Wheel::FrontLeft);
        assert_eq!(m.truth, None);
        assert_eq!(m.switches, 3);
        assert_eq!(quantiles(&mut [], [0.5]), [None]);
    }

    #[test]
    fn flagged_samples_are_counted_by_flag_and_held_is_not() {
        let mut a = analysis();
        let (locked, held, low) = (
            SampleFlags::WHEEL_LOCKED.bits(),
            SampleFlags::HELD.bits(),
            SampleFlags::LOW_EXCITATION.bits(),
        );
        let fl = std::sync::Arc::make_mut(&mut a.wheels[0]);
        // By hand: wheel_locked on 3 samples, low_excitation on 2, held alone on 2.
        let bits = [
            0,
            locked,
            locked | held,
            held,
            low,
            low | held,
            locked,
            0,
            held,
            0,
        ];
        fl.flags = bits.iter().map(|&b| f64::from(b)).collect();
        let m = metrics(&a, Wheel::FrontLeft);
        assert_eq!(
            m.flagged,
            [
                ("wheel_locked".to_string(), 3),
                ("low_excitation".to_string(), 2)
            ]
        );
        assert!(metrics(&a, Wheel::FrontRight).flagged.is_empty());
    }

    #[test]
    fn quantiles_are_the_sorted_values_at_their_nearest_rank() {
        // Nearest rank by hand: of 1..=20, the median is the 10th value and the 95th
        // percentile the 19th, whatever order they come in.
        let mut values: Vec<f64> = (1..=20).rev().map(f64::from).collect();
        assert_eq!(quantiles(&mut values, [0.5]), [Some(10.0)]);
        assert_eq!(quantiles(&mut values, [0.95]), [Some(19.0)]);
        // Beside a sort, over shuffled values with ties, one call after another on the
        // same (reordered) values as `metrics` makes them.
        let mut values: Vec<f64> = (0..1001)
            .map(|i| f64::from((i * 7919) % 293) * 0.25)
            .collect();
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        let rank = |q: f64| ((q * 1001.0_f64).ceil() as usize).clamp(1, 1001) - 1;
        for q in [0.5, 0.95, 0.0, 1.0, 0.01] {
            assert_eq!(
                quantiles(&mut values, [q]),
                [Some(sorted[rank(q)])],
                "q = {q}"
            );
        }
        // Several at once, each selected above the one before (equal ranks too).
        let qs = [0.0, 0.01, 0.5, 0.5, 0.95, 1.0];
        let want = qs.map(|q| Some(sorted[rank(q)]));
        assert_eq!(quantiles(&mut values, qs), want);
        let mut fresh: Vec<f64> = (0..1001)
            .map(|i| f64::from((i * 7919) % 293) * 0.25)
            .collect();
        assert_eq!(quantiles(&mut fresh, qs), want);
        assert_eq!(quantiles(&mut [], [0.5, 0.95]), [None, None]);
    }
}
