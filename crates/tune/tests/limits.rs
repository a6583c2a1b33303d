//! Issue 24: a grid's size is checked before any cell is made, without overflow, with an
//! error naming the limit; a sweep reports its progress.

use roadid_core::Config;
use roadid_tune::{Grid, MAX_CELLS, MAX_VALUES};

#[test]
fn a_range_whose_count_overflows_is_an_error_not_an_empty_sweep() {
    let grid = Grid::from_json(
        r#"{"window_s": {"from": 1e-300, "to": 1e300, "step": 1e-300}}"#,
        "g.json",
    )
    .unwrap();
    let err = grid.cells(&Config::default()).unwrap_err().to_string();
    assert!(err.contains(&MAX_VALUES.to_string()), "{err}");
}

#[test]
fn too_many_cells_are_refused_naming_the_limit() {
    let many = r#"{"from": 0.5, "to": 0.999, "step": 0.0001}"#; // 4991 values
    let grid = Grid::from_json(
        &format!(r#"{{"forgetting_factor": {many}, "min_slip": {{"from": 0.0, "to": 0.5, "step": 0.01}}}}"#),
        "g.json",
    )
    .unwrap();
    let err = grid.cells(&Config::default()).unwrap_err().to_string();
    assert!(err.contains(&MAX_CELLS.to_string()), "{err}");
}

#[test]
fn a_sweep_reports_each_pair_done() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let scenario = roadid_sim::scenario("snow-braking").unwrap();
    let sim = roadid_sim::simulate(
        &scenario,
        roadid_sim::SimOptions {
            seed: 1,
            rate_hz: 100.0,
        },
    );
    let truth = sim.truth();
    let logs = [roadid_tune::ScoredLog {
        name: "snow",
        log: &sim.log,
        truth: &truth,
    }];
    let grid = Grid::from_json(r#"{"window_s": [0.1, 0.2, 0.3]}"#, "g.json").unwrap();
    let (calls, last) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let progress = |done: usize, total: usize| {
        assert_eq!(total, 3);
        calls.fetch_add(1, Ordering::Relaxed);
        last.fetch_max(done, Ordering::Relaxed);
    };
    let rows = roadid_tune::sweep_with_progress(
        &logs,
        &Config::default(),
        &grid,
        roadid_tune::Objective::Weighted,
        2,
        None,
        &progress,
    )
    .unwrap();
    assert_eq!(
        rows.len(),
        6,
        "three cells, each with its log's row and the mean"
    );
    assert_eq!(calls.load(Ordering::Relaxed), 3);
    assert_eq!(last.load(Ordering::Relaxed), 3);
}

fn fuzz_cases() -> u32 {
    std::env::var("ROADID_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

/// Numbers a grid file may hold, from the reasonable to the absurd.
const NUMBERS: [&str; 14] = [
    "0", "1e-300", "1e300", "-1", "0.5", "0.999", "0.0001", "1e-9", "12", "1e308", "-1e308", "3",
    "0.1", "100000",
];

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(fuzz_cases()))]

    /// Any grid of ranges and lists over any numbers: an error, or at most MAX_CELLS
    /// cells of finite values, never a panic or an overflow.
    #[test]
    fn any_grid_is_refused_or_bounded(
        ranges in proptest::collection::vec((0usize..14, 0usize..14, 0usize..14), 3),
        as_list in proptest::collection::vec(proptest::bool::ANY, 3),
    ) {
        let keys = ["forgetting_factor", "window_s", "min_slip"];
        let axes: Vec<String> = keys
            .iter()
            .zip(&ranges)
            .zip(&as_list)
            .map(|((key, &(a, b, c)), &list)| {
                let (a, b, c) = (NUMBERS[a], NUMBERS[b], NUMBERS[c]);
                if list {
                    format!(r#""{key}": [{a}, {b}, {c}]"#)
                } else {
                    format!(r#""{key}": {{"from": {a}, "to": {b}, "step": {c}}}"#)
                }
            })
            .collect();
        let text = format!("{{{}}}", axes.join(", "));
        let Ok(grid) = Grid::from_json(&text, "fuzz.json") else { return Ok(()); };
        if let Ok(cells) = grid.cells(&Config::default()) {
            proptest::prop_assert!(!cells.is_empty() && cells.len() <= MAX_CELLS);
            for cell in &cells {
                proptest::prop_assert!(cell.forgetting_factor.is_finite());
                proptest::prop_assert!(cell.window_s.is_finite() && cell.min_slip.is_finite());
            }
        }
    }
}
