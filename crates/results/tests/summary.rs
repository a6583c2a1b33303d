//! A wheel's summary of a simulated joint braking, against the simulator's truth: the
//! time on each road is the truth's, less the identification's latency.

use roadid_core::Config;
use roadid_results::summary::WheelTally;

mod common;

#[test]
fn time_on_each_road_is_the_truths_within_the_latency() {
    let config = Config::default();
    let run = common::identified("paper-joint-braking", 2, 1000.0);
    let (sim, t) = (&run.sim, &run.time);
    let mut tally = WheelTally::new(config.roads.len());
    for (i, e) in run.estimates.iter().enumerate() {
        tally.add(t[i], &e[0]);
    }
    let summary = tally.summary(None);
    assert_eq!(summary.samples as usize, t.len());
    assert_eq!(summary.duration_s, t[t.len() - 1] - t[0]);
    let truth = &sim.truth[0];
    for (r, road) in config.roads.iter().enumerate() {
        // The truth's time on this road: the intervals whose sample is on it.
        let truth_s: f64 = (1..t.len())
            .filter(|&i| sim.surface_names[truth.surface[i]] == road.name)
            .map(|i| t[i] - t[i - 1])
            .sum();
        // Each road change costs at most the latency (≤ 0.3 s at 1 kHz, docs/method.md)
        // on either side, and the first identification needs a window (0.2 s) of slip.
        let got = summary.time_on_road_s[r];
        assert!(
            (got - truth_s).abs() <= 0.6,
            "{}: {got} s, truth {truth_s} s",
            road.name
        );
    }
    let on_roads: f64 = summary.time_on_road_s.iter().sum();
    assert!(on_roads <= summary.duration_s + 1e-9);
    assert!(
        summary.identified_share > 0.8,
        "{}",
        summary.identified_share
    );
    let (p5, p50, p95) = (
        summary.mu_max_p5.expect("identified"),
        summary.mu_max_median.expect("identified"),
        summary.mu_max_p95.expect("identified"),
    );
    assert!(p5 <= p50 && p50 <= p95);
}
