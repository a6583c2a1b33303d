//! A whole vehicle's results over a log: the four wheels' series on the log's axes, and
//! what is derived from them.
//!
//! Contract: [`analyse`] runs the core's batch API once over a log; [`AnalysisBuilder`]
//! grows the same analysis sample by sample (a replay). [`Analysis::summary`] and
//! [`Analysis::metrics`] are pure arithmetic over the columns; the block indexes the plots
//! decimate with and the metrics are computed once per wheel, on first use, and held in
//! the analysis ([`Derived`]), so that a redraw does not compute them again.

use std::sync::{Arc, OnceLock};

use roadid_core::{
    identify_wheels, Config, ConfigError, Log, Road, Wheel, WheelEstimate, WheelTotals,
};
use roadid_io::Truth;

use crate::downsample::BlockIndex;
use crate::metrics::{wheel_metrics, WheelMetrics, WheelParts};
use crate::series::{series_sink, LogAxes, Trust, WheelSeries, NONE};

#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The log's time and vehicle speed, shared ([`LogAxes`]).
    pub time_s: Arc<[f64]>,
    pub vehicle_speed_m_s: Arc<[f64]>,
    /// Shared, not copied: a run's preview of one wheel and its complete analysis hold
    /// the same columns.
    pub wheels: [Arc<WheelSeries>; 4],
    /// The road table the analysis used.
    pub roads: Vec<Road>,
    /// The recognition window T it used \[s\].
    pub window_s: f64,
    /// Block indexes and metrics, built on first use per wheel.
    pub derived: Derived,
    /// The log's truth, shared with the caller's when the analysis covers the whole log
    /// (not copied per analysis).
    pub truth: Arc<Truth>,
    pub skipped: [u64; 4],
}

/// Summary figures for one wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSummary {
    pub final_road: Option<String>,
    pub final_mu_max: Option<f64>,
    pub final_optimal_slip: Option<f64>,
    /// Share of samples with an identification.
    pub identified_share: f64,
    /// Share of samples whose recognised road is the true one (needs `road_true`).
    pub correct_road_share: Option<f64>,
    /// Median |μmax − truth| over identified samples (needs `mu_max_true`).
    pub mu_max_error_median: Option<f64>,
    /// How many times the recognised road changed.
    pub road_switches: usize,
    /// Where within each interval the logged torque acts ([`WheelSeries::torque_timing`]).
    pub torque_timing: Option<f64>,
}

/// Runs the estimator over `log` and collects the per-wheel series, on one thread.
pub fn analyse(log: &Log, truth: &Truth, config: &Config) -> Result<Analysis, ConfigError> {
    analyse_on(1, log, truth, config)
}

/// [`analyse`] with the wheels on `threads` threads ([`roadid_core::identify_wheels`]):
/// the same analysis, for the CLI's single runs. Sweeps run cells in parallel instead.
pub fn analyse_on(
    threads: usize,
    log: &Log,
    truth: &Truth,
    config: &Config,
) -> Result<Analysis, ConfigError> {
    // Each wheel's columns in a box of its own, so two threads' pushes share no cache line.
    let mut series: [Box<WheelSeries>; 4] =
        std::array::from_fn(|_| Box::new(WheelSeries::with_capacity(log.len())));
    let [fl, fr, rl, rr] = series.each_mut();
    let [wfl, wfr, wrl, wrr] = Wheel::ALL;
    let sinks = [(fl, wfl), (fr, wfr), (rl, wrl), (rr, wrr)]
        .map(|(s, wheel)| series_sink(s, log, config, wheel));
    let totals = identify_wheels(threads, log, config, sinks)?.totals();
    let skipped: [u64; 4] = std::array::from_fn(|w| series[w].record_totals(totals[w]));
    let [fl, fr, rl, rr] = series;
    let wheels = [
        (Arc::new(*fl), skipped[0]),
        (Arc::new(*fr), skipped[1]),
        (Arc::new(*rl), skipped[2]),
        (Arc::new(*rr), skipped[3]),
    ];
    Ok(Analysis::assemble(
        &LogAxes::of(log),
        &Arc::new(truth.cut(log.len())),
        config,
        wheels,
    ))
}

/// An [`Analysis`] grown sample by sample, as the streaming estimator produces it: what
/// [`analyse`] uses over a whole log, and what a replay uses a few samples at a time.
#[derive(Debug, Clone)]
pub struct AnalysisBuilder {
    time_s: Vec<f64>,
    vehicle_speed_m_s: Vec<f64>,
    wheels: [WheelSeries; 4],
    roads: Vec<Road>,
    window_s: f64,
    wheel_radius_m: f64,
}

impl AnalysisBuilder {
    pub fn new(config: &Config) -> Self {
        Self {
            time_s: Vec::new(),
            vehicle_speed_m_s: Vec::new(),
            wheels: Default::default(),
            roads: config.roads.clone(),
            window_s: config.estimator.window_s,
            wheel_radius_m: config.vehicle.wheel_radius_m,
        }
    }

    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Records sample `i` of `log` and the estimates the estimator gave for it.
    pub fn push(&mut self, log: &Log, i: usize, estimates: &[WheelEstimate; 4]) {
        self.time_s.push(log.time_s.get(i).copied().unwrap_or(NONE));
        self.vehicle_speed_m_s
            .push(log.vehicle_speed_m_s.get(i).copied().unwrap_or(NONE));
        for (w, (series, e)) in self.wheels.iter_mut().zip(estimates).enumerate() {
            let omega = log.wheel_speed_rad_s[w].get(i).copied().unwrap_or(NONE);
            series.push(e, omega * self.wheel_radius_m);
        }
    }

    /// The analysis so far, with `truth` cut to the samples recorded (shared once they
    /// are all of it) and the estimator's `totals` so far.
    pub fn snapshot(&self, truth: &Arc<Truth>, totals: [WheelTotals; 4]) -> Analysis {
        let mut wheels = self.wheels.clone();
        let skipped: [u64; 4] = std::array::from_fn(|w| wheels[w].record_totals(totals[w]));
        Analysis {
            time_s: self.time_s.as_slice().into(),
            vehicle_speed_m_s: self.vehicle_speed_m_s.as_slice().into(),
            wheels: wheels.map(Arc::new),
            roads: self.roads.clone(),
            window_s: self.window_s,
            derived: Derived::default(),
            truth: Truth::share_first(truth, self.len()),
            skipped,
        }
    }
}

/// What is computed from an analysis once per wheel, on first use: the plotted series'
/// [`BlockIndex`]es (slip, s_op, |μ|, road, μmax, true μmax, rim speed, vehicle speed)
/// and the [`WheelMetrics`]. A cache: it never changes what an analysis is, so it
/// compares equal always.
#[derive(Debug, Clone, Default)]
pub struct Derived {
    blocks: [OnceLock<[BlockIndex; 12]>; 4],
    metrics: [OnceLock<WheelMetrics>; 4],
}

impl PartialEq for Derived {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Analysis {
    /// The analysis of the log whose columns are `axes` from its four wheels' series and
    /// skipped counts, as [`crate::analyse_wheel`] gives them (in [`Wheel::ALL`] order).
    pub fn assemble(
        axes: &LogAxes,
        truth: &Arc<Truth>,
        config: &Config,
        wheels: [(Arc<WheelSeries>, u64); 4],
    ) -> Analysis {
        let n = axes.time_s.len();
        let skipped = wheels.each_ref().map(|(_, s)| *s);
        Analysis {
            time_s: axes.time_s.clone(),
            vehicle_speed_m_s: axes.vehicle_speed_m_s.clone(),
            wheels: wheels.map(|(series, _)| series),
            roads: config.roads.clone(),
            window_s: config.estimator.window_s,
            derived: Derived::default(),
            truth: Truth::share_first(truth, n),
            skipped,
        }
    }

    /// Takes `from`'s block indexes and metrics of `wheel`, those it has computed and this
    /// analysis has not: for the complete analysis of a run whose preview (that wheel
    /// alone, the same series, log and truth) was drawn already. The caller vouches that
    /// they are the same.
    pub fn adopt_derived(&mut self, from: &Analysis, wheel: Wheel) {
        let w = wheel.index();
        // Where one is set here already, it stands.
        if let Some(blocks) = from.derived.blocks[w].get() {
            self.derived.blocks[w].get_or_init(|| blocks.clone());
        }
        if let Some(metrics) = from.derived.metrics[w].get() {
            self.derived.metrics[w].get_or_init(|| metrics.clone());
        }
    }

    /// Sets `wheel`'s metrics where they were computed already, by [`crate::wheel_metrics`]
    /// over the same series, log and truth (a Web Worker's, beside the series); no-op if
    /// this analysis has them.
    pub fn set_metrics(&mut self, wheel: Wheel, metrics: WheelMetrics) {
        // A cache: metrics already there were computed from the same series and stand.
        self.derived.metrics[wheel.index()].get_or_init(|| metrics);
    }

    /// The last sample at or before `time_s` (time is non-decreasing), if any.
    pub fn sample_at(&self, time_s: f64) -> Option<usize> {
        self.time_s.partition_point(|&t| t <= time_s).checked_sub(1)
    }

    /// The block indexes of `wheel`'s plotted series, built once.
    pub fn block_indexes(&self, wheel: Wheel) -> &[BlockIndex; 12] {
        let w = wheel.index();
        self.derived.blocks[w].get_or_init(|| {
            let s = &self.wheels[w];
            let truth = self.truth.mu_max[w].as_deref().unwrap_or(&[]);
            let index = BlockIndex::new;
            [
                index(&s.slip),
                index(&s.optimal_slip),
                BlockIndex::of_magnitudes(&s.mu),
                index(&s.road),
                index(&s.mu_max),
                index(truth),
                index(&s.rim_speed_m_s),
                index(&self.vehicle_speed_m_s),
                index(&s.mu_max_lo),
                index(&s.mu_max_hi),
                BlockIndex::one_pass(s.flags.len(), |i| Trust::of(s.flags[i]) as u8 as f64),
                index(&s.mu_sliding),
            ]
        })
    }

    /// `wheel`'s [`crate::metrics()`], computed once.
    pub fn metrics(&self, wheel: Wheel) -> &WheelMetrics {
        self.derived.metrics[wheel.index()].get_or_init(|| metrics(self, wheel))
    }

    /// The end of the run and its headline figures (from [`crate::metrics()`]).
    pub fn summary(&self, wheel: Wheel) -> WheelSummary {
        let s = &self.wheels[wheel.index()];
        let last = s.road.iter().rposition(|r| !r.is_nan());
        let road_name = |r: f64| self.roads.get(r as usize).map(|road| road.name.clone());
        let m = self.metrics(wheel);
        WheelSummary {
            final_road: last.and_then(|i| road_name(s.road[i])),
            final_mu_max: last.and_then(|i| s.mu_max.get(i).copied()),
            final_optimal_slip: last.and_then(|i| s.optimal_slip.get(i).copied()),
            identified_share: m.identified_share,
            correct_road_share: m.truth.as_ref().and_then(|t| t.correct_road_share),
            mu_max_error_median: m.truth.as_ref().and_then(|t| t.mu_max_error_median),
            road_switches: m.switches,
            torque_timing: s.torque_timing,
        }
    }
}

/// `wheel`'s metrics of `analysis` ([`mod@crate::metrics`]'s figures), computed afresh.
pub fn metrics(analysis: &Analysis, wheel: Wheel) -> WheelMetrics {
    let a = analysis;
    wheel_metrics(&WheelParts::new(
        &a.wheels[wheel.index()],
        &a.time_s,
        &a.roads,
        &a.truth,
        wheel,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The simulator's scenario `name` at its default options.
    fn simulated(name: &str) -> roadid_sim::SimLog {
        roadid_sim::simulate(
            &roadid_sim::scenario(name).unwrap(),
            roadid_sim::SimOptions::default(),
        )
    }

    /// A series through its columns and back, as a worker's reply carries it.
    #[test]
    fn columns_and_back_are_the_same_series() {
        let sim = simulated("split-mu-braking");
        let analysis = analyse(&sim.log, &sim.truth(), &Config::default()).unwrap();
        let wheel = &analysis.wheels[0];
        let back = WheelSeries::from_columns(wheel.columns().map(<[f64]>::to_vec));
        let bits = |w: &WheelSeries| {
            w.columns()
                .map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
        };
        assert_eq!(bits(&back), bits(wheel));
        // Eleven columns of one f64 per sample.
        assert_eq!(wheel.bytes(), 11 * 8 * sim.log.len());
    }

    /// The split-μ scenario: every wheel on its own road, so a wheel's columns landing in
    /// another's place would show.
    #[test]
    fn the_wheels_on_threads_give_the_same_analysis() {
        let sim = simulated("split-mu-braking");
        let config = Config::default();
        let one = analyse(&sim.log, &sim.truth(), &config).unwrap();
        assert_ne!(one.wheels[0].road, one.wheels[1].road);
        // Bit for bit: the columns hold NaN where there is no value, and NaN ≠ NaN.
        let bits = |a: &Analysis| -> Vec<Vec<u64>> {
            let columns = a.wheels.iter().flat_map(|w| w.columns());
            columns
                .map(|c| c.iter().map(|v| v.to_bits()).collect())
                .collect()
        };
        for threads in [2, 4] {
            let many = analyse_on(threads, &sim.log, &sim.truth(), &config).unwrap();
            assert!(bits(&many) == bits(&one), "{threads} threads");
            assert_eq!((many.skipped, &many.time_s), (one.skipped, &one.time_s));
        }
        let mut bad = config;
        bad.estimator.forgetting_factor = 0.0;
        assert!(analyse_on(2, &sim.log, &sim.truth(), &bad).is_err());
    }

    /// A run's preview (its shown wheel alone) draws exactly what the complete analysis
    /// draws for that wheel, has its metrics, and lends it its block indexes and metrics.
    #[test]
    fn a_preview_of_one_wheel_draws_as_the_whole_analysis() {
        let sim = simulated("paper-joint-braking");
        let config = Config::default();
        let truth = sim.truth();
        let full = analyse(&sim.log, &truth, &config).unwrap();
        let svg = |a: &Analysis, wheel: Wheel| {
            use plotters::prelude::{IntoDrawingArea, SVGBackend};
            let mut out = String::new();
            {
                let root = SVGBackend::with_string(&mut out, (800, 600)).into_drawing_area();
                let view = (a.time_s[0], a.time_s[a.time_s.len() - 1]);
                let plotted = crate::plot::Plotted::One(wheel);
                crate::plot::draw_identification(&root, a, plotted, view, Some(view.1 / 2.0))
                    .unwrap();
                root.present().unwrap();
            }
            out
        };
        for wheel in Wheel::ALL {
            let w = wheel.index();
            let mut wheels: [(Arc<WheelSeries>, u64); 4] = Default::default();
            wheels[w] = (full.wheels[w].clone(), full.skipped[w]);
            let axes = LogAxes::of(&sim.log);
            let preview = Analysis::assemble(&axes, &Arc::new(truth.clone()), &config, wheels);
            assert_eq!(svg(&preview, wheel), svg(&full, wheel), "{wheel:?}");
            assert_eq!(preview.metrics(wheel), full.metrics(wheel), "{wheel:?}");
            let mut complete = analyse(&sim.log, &truth, &config).unwrap();
            complete.adopt_derived(&preview, wheel);
            assert!(complete.derived.blocks[w].get() == full.derived.blocks[w].get());
            assert!(complete.derived.metrics[w].get() == Some(full.metrics(wheel)));
            let other = (w + 1) % 4;
            assert!(complete.derived.blocks[other].get().is_none());
            assert!(complete.derived.metrics[other].get().is_none());
        }
    }

    #[test]
    fn summary_arithmetic_by_hand() {
        let mut a = Analysis {
            time_s: vec![0.0, 1.0, 2.0, 3.0].into(),
            vehicle_speed_m_s: vec![10.0; 4].into(),
            wheels: Default::default(),
            roads: roadid_core::paper_road_table()[..2].to_vec(),
            window_s: 0.2,
            derived: Derived::default(),
            truth: Default::default(),
            skipped: [0; 4],
        };
        let fl = Arc::make_mut(&mut a.wheels[0]);
        fl.road = vec![NONE, 0.0, 1.0, 1.0];
        fl.mu_max = vec![NONE, 0.05, 0.19, 0.19];
        fl.optimal_slip = vec![NONE, 0.031, 0.06, 0.06];
        // A wheel whose other columns are missing: the summary still answers.
        Arc::make_mut(&mut a.wheels[1]).road = vec![1.0, NONE, 0.0, 1.0];
        let truth = Arc::make_mut(&mut a.truth);
        truth.road[0] = Some(roadid_io::Labels::from_texts(&["snow"; 4]));
        truth.mu_max[0] = Some(vec![0.2; 4]);
        let s = a.summary(Wheel::FrontLeft);
        assert_eq!(s.final_road.as_deref(), Some("snow"));
        assert_eq!(s.identified_share, 0.75);
        assert_eq!(s.correct_road_share, Some(0.5));
        // errors: 0.15, 0.01, 0.01 → median 0.01
        assert!((s.mu_max_error_median.unwrap() - 0.01).abs() < 1e-12);
        assert_eq!(s.road_switches, 1);
        // 1 → 0 → 1 across the gap: two changes.
        let other = a.summary(Wheel::FrontRight);
        assert_eq!(other.road_switches, 2);
        assert_eq!(other.final_mu_max, None);
    }
}
