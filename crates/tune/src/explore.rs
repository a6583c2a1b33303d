//! Reading a sweep: a heat map over two swept parameters, and the Pareto front of
//! accuracy against latency.
//!
//! Contract:
//! - [`heat_map`] takes the cells and their scores (lower is better). The best cell (the
//!   lowest finite score; the first on a tie) fixes every parameter but the two axes; the
//!   map holds the score of each cell that shares those fixed values, and NaN where the
//!   sweep has no such cell.
//! - [`pareto_front`] takes two coordinates per setting, both minimised, and gives the
//!   settings no other one beats: none is at least as good in both and better in one.
//!   Points with a non-finite coordinate are left out. Equal points are all kept.
//! - [`accuracy_and_latency`] is what the workbench puts on those two axes.

use crate::{Cell, Figures};

/// A swept parameter: an axis of a heat map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    ForgettingFactor,
    WindowS,
    MinSlip,
    /// The swept road-table coefficient.
    RoadValue,
}

impl Param {
    pub const ALL: [Param; 4] = [
        Param::ForgettingFactor,
        Param::WindowS,
        Param::MinSlip,
        Param::RoadValue,
    ];

    /// The name `roadid sweep`'s CSV gives the column.
    pub fn name(self) -> &'static str {
        match self {
            Param::ForgettingFactor => "forgetting_factor",
            Param::WindowS => "window_s",
            Param::MinSlip => "min_slip",
            Param::RoadValue => "road_value",
        }
    }

    /// The label an engineer reads, with the unit.
    pub fn label(self) -> &'static str {
        match self {
            Param::ForgettingFactor => "λ",
            Param::WindowS => "T [s]",
            Param::MinSlip => "min. slip",
            Param::RoadValue => "road coefficient",
        }
    }

    /// The distinct values `cells` give this parameter, ascending.
    pub fn values<'a>(self, cells: impl IntoIterator<Item = &'a Cell>) -> Vec<f64> {
        let mut v: Vec<f64> = cells.into_iter().filter_map(|c| self.of(c)).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// This parameter's value in `cell`; `None` for an unswept road coefficient.
    pub fn of(self, cell: &Cell) -> Option<f64> {
        match self {
            Param::ForgettingFactor => Some(cell.forgetting_factor),
            Param::WindowS => Some(cell.window_s),
            Param::MinSlip => Some(cell.min_slip),
            Param::RoadValue => cell.road_value,
        }
    }
}

/// The score over two parameters, the others fixed at the best cell's values.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub x: Param,
    pub y: Param,
    /// The distinct values on each axis, ascending.
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// `scores[iy][ix]`: the score at (`xs[ix]`, `ys[iy]`), NaN where there is no cell.
    pub scores: Vec<Vec<f64>>,
    /// The other parameters and the best cell's value of each.
    pub fixed: Vec<(Param, Option<f64>)>,
    /// The best cell's index in the input.
    pub best: usize,
}

/// The heat map of `results` (cells and their scores) over `x` and `y`; `None` when the
/// two are the same parameter or no score is finite.
pub fn heat_map(results: &[(Cell, f64)], x: Param, y: Param) -> Option<HeatMap> {
    if x == y {
        return None;
    }
    let best = results
        .iter()
        .enumerate()
        .filter(|(_, (_, s))| s.is_finite())
        .min_by(|(i, (_, a)), (j, (_, b))| a.total_cmp(b).then(i.cmp(j)))?
        .0;
    let best_cell = &results[best].0;
    let fixed: Vec<(Param, Option<f64>)> = Param::ALL
        .into_iter()
        .filter(|p| *p != x && *p != y)
        .map(|p| (p, p.of(best_cell)))
        .collect();
    let cells = || results.iter().map(|(c, _)| c);
    let (xs, ys) = (x.values(cells()), y.values(cells()));
    let mut scores = vec![vec![f64::NAN; xs.len()]; ys.len()];
    let on_slice = |c: &Cell| fixed.iter().all(|(p, v)| p.of(c) == *v);
    for (cell, score) in results.iter().filter(|(c, s)| s.is_finite() && on_slice(c)) {
        let (Some(vx), Some(vy)) = (x.of(cell), y.of(cell)) else {
            continue;
        };
        let ix = xs.partition_point(|v| *v < vx);
        let iy = ys.partition_point(|v| *v < vy);
        let slot = &mut scores[iy][ix];
        if slot.is_nan() || *score < *slot {
            *slot = *score;
        }
    }
    Some(HeatMap {
        x,
        y,
        xs,
        ys,
        scores,
        fixed,
        best,
    })
}

/// The indices of the points on the Pareto front (both coordinates minimised), in
/// ascending order of the first coordinate.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    order.sort_by(|&i, &j| {
        let (a, b) = (points[i], points[j]);
        a.0.total_cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(i.cmp(&j))
    });
    // Scanning by ascending x: a point is beaten exactly when an earlier one has a lower
    // y, or the same y at a lower x. The first point to reach the lowest y so far has
    // the lowest x of those that do.
    let mut front = Vec::new();
    let mut lowest: Option<(f64, f64)> = None; // (y, its x)
    for i in order {
        let (x, y) = points[i];
        let beaten = lowest.is_some_and(|(ly, lx)| ly < y || (ly == y && lx < x));
        if !beaten {
            front.push(i);
        }
        if lowest.is_none_or(|(ly, _)| y < ly) {
            lowest = Some((y, x));
        }
    }
    front
}

/// The two axes of the workbench's Pareto plot, both minimised: the share of time on a
/// wrong road (or, when the logs have no `road_true`, the median |μmax error|), and the
/// mean latency after a road change \[s\].
pub fn accuracy_and_latency(f: &Figures) -> (f64, f64) {
    let accuracy = if f.correct_road_share.is_finite() {
        1.0 - f.correct_road_share
    } else {
        f.mu_max_error_median
    };
    (accuracy, f.latency_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(l: f64, t: f64, s: f64) -> Cell {
        Cell {
            forgetting_factor: l,
            window_s: t,
            min_slip: s,
            road_value: None,
        }
    }

    /// A score with a known minimum: at λ = 0.95, T = 0.2, slip = 0.03.
    fn bowl(c: &Cell) -> f64 {
        (c.forgetting_factor - 0.95).powi(2)
            + (c.window_s - 0.2).powi(2)
            + 10.0 * (c.min_slip - 0.03).powi(2)
    }

    #[test]
    fn heat_map_fixes_the_others_at_the_best() {
        let mut results = Vec::new();
        for l in [0.98, 0.9, 0.95] {
            for t in [0.1, 0.2, 0.3] {
                for s in [0.01, 0.03] {
                    let c = cell(l, t, s);
                    let score = bowl(&c);
                    results.push((c, score));
                }
            }
        }
        let map = heat_map(&results, Param::WindowS, Param::ForgettingFactor).unwrap();
        assert_eq!(map.xs, vec![0.1, 0.2, 0.3]);
        assert_eq!(map.ys, vec![0.9, 0.95, 0.98]);
        assert_eq!(
            map.fixed,
            vec![(Param::MinSlip, Some(0.03)), (Param::RoadValue, None)]
        );
        assert_eq!(results[map.best].0, cell(0.95, 0.2, 0.03));
        for (iy, l) in map.ys.iter().enumerate() {
            for (ix, t) in map.xs.iter().enumerate() {
                // The map's slice is at slip 0.03, where the bowl's slip term is zero.
                let expected = (l - 0.95f64).powi(2) + (t - 0.2f64).powi(2);
                assert!(
                    (map.scores[iy][ix] - expected).abs() < 1e-15,
                    "λ {l}, T {t}"
                );
            }
        }
        assert_eq!(heat_map(&results, Param::MinSlip, Param::MinSlip), None);
    }

    #[test]
    fn heat_map_leaves_missing_and_unscored_cells_empty() {
        let results = vec![
            (cell(0.9, 0.1, 0.02), 1.0),
            (cell(0.95, 0.2, 0.02), 0.5),
            (cell(0.9, 0.2, 0.02), f64::NAN),
        ];
        let map = heat_map(&results, Param::ForgettingFactor, Param::WindowS).unwrap();
        assert_eq!(map.scores[0][0], 1.0);
        assert!(map.scores[0][1].is_nan(), "no cell at λ 0.95, T 0.1");
        assert!(map.scores[1][0].is_nan(), "that cell has no score");
        assert_eq!(map.scores[1][1], 0.5);
        assert_eq!(
            heat_map(
                &[(cell(0.9, 0.1, 0.02), f64::NAN)],
                Param::WindowS,
                Param::MinSlip
            ),
            None
        );
    }

    #[test]
    fn pareto_front_by_hand() {
        let points = [
            (0.10, 5.0), // 0: front (most accurate)
            (0.20, 1.0), // 1: front (fastest)
            (0.15, 3.0), // 2: front
            (0.30, 4.0), // 3: beaten by 1
            (0.15, 3.5), // 4: beaten by 2
            (f64::NAN, 0.0),
            (0.25, 1.0), // 6: beaten by 1 (same latency, less accurate)
            (0.15, 3.0), // 7: equal to 2, kept
        ];
        assert_eq!(pareto_front(&points), vec![0, 2, 7, 1]);
        assert_eq!(pareto_front(&[]), Vec::<usize>::new());
    }

    #[test]
    fn accuracy_falls_back_to_mu_max_error_without_road_truth() {
        let mut f = Figures {
            correct_road_share: 0.75,
            mu_max_error_median: 0.02,
            mu_max_error_p95: 0.05,
            latency_s: 0.3,
            false_switches_per_min: 1.0,
        };
        assert_eq!(accuracy_and_latency(&f), (0.25, 0.3));
        f.correct_road_share = f64::NAN;
        assert_eq!(accuracy_and_latency(&f), (0.02, 0.3));
    }
}
