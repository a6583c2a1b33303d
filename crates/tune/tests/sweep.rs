//! Sweeps against directly computed figures: the same numbers as a direct analysis of
//! each configuration, the same ranking, independent of the thread count, split by cell
//! as a batch engine would, and a clear refusal of logs without truth.

use roadid_core::{Config, Log};
use roadid_io::Truth;
use roadid_tune::{configure, score_log, sweep, Grid, Objective, ScoredLog};

fn simulated(name: &str) -> (Log, Truth) {
    let scenario = roadid_sim::scenario(name).unwrap();
    let sim = roadid_sim::simulate(
        &scenario,
        roadid_sim::SimOptions {
            seed: 1,
            rate_hz: 200.0,
        },
    );
    let truth = sim.truth();
    (sim.log, truth)
}

fn grid() -> Grid {
    Grid::from_json(
        r#"{"forgetting_factor": [0.9, 0.95, 0.99], "window_s": {"from": 0.1, "to": 0.3, "step": 0.1}}"#,
        "grid.json",
    )
    .unwrap()
}

/// Mean over wheels of the share on the true road, straight from the report's metrics.
fn direct_correct_share(log: &Log, truth: &Truth, config: &Config) -> f64 {
    let analysis = roadid_report::analyse(log, truth, config).unwrap();
    let shares: Vec<f64> = roadid_core::Wheel::ALL
        .into_iter()
        .filter_map(|w| {
            roadid_report::metrics(&analysis, w)
                .truth?
                .correct_road_share
        })
        .collect();
    shares.iter().sum::<f64>() / shares.len() as f64
}

#[test]
fn the_defaults_rank_where_direct_runs_put_them() {
    let (joint, joint_truth) = simulated("paper-joint-braking");
    let (snow, snow_truth) = simulated("snow-braking");
    let logs = [
        ScoredLog {
            name: "joint",
            log: &joint,
            truth: &joint_truth,
        },
        ScoredLog {
            name: "snow",
            log: &snow,
            truth: &snow_truth,
        },
    ];
    let base = Config::default();
    let grid = grid();
    let cells = grid.cells(&base).unwrap();
    assert_eq!(cells.len(), 9);
    // The base's own per-sample λ 0.95 and T 0.2 are a cell of the grid: the 5th, λ
    // slowest. A swept λ is per sample, so the cell has the forgetting time off.
    let default_cell = 4;
    assert_eq!((cells[4].forgetting_factor, cells[4].window_s), (0.95, 0.2));
    let mut per_sample = base.clone();
    per_sample.estimator.forgetting_time_s = 0.0;
    assert_eq!(
        configure(&base, &grid, &cells[default_cell]).unwrap(),
        per_sample
    );

    let rows = sweep(&logs, &base, &grid, Objective::WrongRoad, 2, None).unwrap();
    assert_eq!(rows.len(), 9 * 3, "per cell: two logs and their mean");
    // Every cell's mean is the mean of direct runs of its configuration.
    let mut direct = Vec::new();
    for (k, cell) in cells.iter().enumerate() {
        let config = configure(&base, &grid, cell).unwrap();
        let share = (direct_correct_share(&joint, &joint_truth, &config)
            + direct_correct_share(&snow, &snow_truth, &config))
            / 2.0;
        let mean = rows
            .iter()
            .find(|r| r.cell_index == k && r.log.is_none())
            .unwrap();
        assert!((mean.score - (1.0 - share)).abs() < 1e-12, "cell {k}");
        direct.push(1.0 - share);
    }
    // The defaults' rank among the cells is the same by the sweep and by direct runs.
    let rank = |scores: &[f64]| scores.iter().filter(|&&s| s < scores[default_cell]).count();
    let swept: Vec<f64> = (0..9)
        .map(|k| {
            rows.iter()
                .find(|r| r.cell_index == k && r.log.is_none())
                .unwrap()
                .score
        })
        .collect();
    assert_eq!(rank(&swept), rank(&direct));
    // The per-log rows are what score_log gives for that log alone.
    let joint_default = score_log(&logs[0], &per_sample).unwrap();
    let row = rows
        .iter()
        .find(|r| r.cell_index == default_cell && r.log.as_deref() == Some("joint"))
        .unwrap();
    assert_eq!(row.figures, joint_default);
}

#[test]
fn threads_and_splitting_by_cell_do_not_change_the_result() {
    let (joint, joint_truth) = simulated("paper-joint-braking");
    let logs = [ScoredLog {
        name: "joint",
        log: &joint,
        truth: &joint_truth,
    }];
    let base = Config::default();
    let grid = grid();
    let one = sweep(&logs, &base, &grid, Objective::Weighted, 1, None).unwrap();
    let three = sweep(&logs, &base, &grid, Objective::Weighted, 3, None).unwrap();
    assert_eq!(one, three);
    // Cell by cell, as GNU Parallel would run it, concatenated: the same rows.
    let split: Vec<_> = (0..9)
        .flat_map(|k| sweep(&logs, &base, &grid, Objective::Weighted, 1, Some(k)).unwrap())
        .collect();
    assert_eq!(split, one);
    let err = sweep(&logs, &base, &grid, Objective::Weighted, 1, Some(9)).unwrap_err();
    assert_eq!(err.to_string(), "--cell 9: the grid has 9 cells (0 to 8)");
}

#[test]
fn a_log_without_truth_is_refused_with_the_reason() {
    let (joint, _) = simulated("paper-joint-braking");
    let none = Truth::default();
    let logs = [ScoredLog {
        name: "bench.csv",
        log: &joint,
        truth: &none,
    }];
    let err = sweep(
        &logs,
        &Config::default(),
        &grid(),
        Objective::WrongRoad,
        1,
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.starts_with("bench.csv: no truth (mu_max_true or road_true columns)"),
        "{err}"
    );
}

#[test]
fn bad_grids_say_what_is_wrong() {
    let base = Config::default();
    let cells = |json: &str| {
        Grid::from_json(json, "g.json")
            .and_then(|g| g.cells(&base))
            .map_err(|e| e.to_string())
    };
    assert!(cells(r#"{"lambda": [0.9]}"#)
        .unwrap_err()
        .starts_with("g.json: unknown field `lambda`"));
    assert!(
        cells(r#"{"window_s": {"from": 0.3, "to": 0.1, "step": 0.1}}"#)
            .unwrap_err()
            .contains("from ≤ to")
    );
    assert!(cells(r#"{"min_slip": []}"#)
        .unwrap_err()
        .contains("min_slip has no values"));
    assert!(
        cells(r#"{"road": {"road": "gravel", "coefficient": "c1", "values": [1]}}"#)
            .unwrap_err()
            .contains("no road \"gravel\"")
    );
    assert!(
        cells(r#"{"road": {"road": "snow", "coefficient": "c4", "values": [1]}}"#)
            .unwrap_err()
            .contains("must be c1, c2 or c3")
    );
    // A cell the core refuses names the cell.
    let g = Grid::from_json(r#"{"forgetting_factor": [1.5]}"#, "g.json").unwrap();
    let c = g.cells(&base).unwrap();
    assert!(configure(&base, &g, &c[0])
        .unwrap_err()
        .to_string()
        .contains("forgetting"));
    // A road coefficient sweep changes that road only.
    let g = Grid::from_json(
        r#"{"road": {"road": "snow", "coefficient": "c1", "values": [0.2, 0.25]}}"#,
        "g.json",
    )
    .unwrap();
    let c = g.cells(&base).unwrap();
    let config = configure(&base, &g, &c[1]).unwrap();
    assert_eq!(config.roads[1].c1, 0.25);
    assert_eq!(config.roads[1..].len(), base.roads[1..].len());
    assert_eq!(config.roads[0], base.roads[0]);
}
