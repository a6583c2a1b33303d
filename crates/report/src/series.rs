//! The estimator's results as plot-ready columns, and their summary figures.
//!
//! Contract: [`analyse`] runs the core's batch API once over a log and keeps, per wheel,
//! one value per sample (NaN where the estimator has none: below the speed guard,
//! before the first identification). `road` holds the road-table index as f64.
//! [`Analysis::summary`] is pure arithmetic over those columns.

use roadid_core::{
    identify_wheel, identify_wheels, Config, ConfigError, Log, Road, Wheel, WheelEstimate,
};
use roadid_io::Truth;

use std::sync::{Arc, OnceLock};

use crate::downsample::BlockIndex;
use crate::metrics::WheelMetrics;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct WheelSeries {
    pub slip: Vec<f64>,
    pub mu: Vec<f64>,
    pub mu_max: Vec<f64>,
    pub optimal_slip: Vec<f64>,
    pub road: Vec<f64>,
    pub confidence: Vec<f64>,
    /// ω·R: the wheel's rim speed, to set beside the vehicle speed [m/s].
    pub rim_speed_m_s: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The log's time and vehicle speed, shared ([`LogAxes`]).
    pub time_s: Arc<[f64]>,
    pub vehicle_speed_m_s: Arc<[f64]>,
    /// Shared, not copied: a run's preview of one wheel and its complete analysis hold
    /// the same columns (34 MB a wheel on a 10-minute 1 kHz log).
    pub wheels: [Arc<WheelSeries>; 4],
    /// The road table the analysis used.
    pub roads: Vec<Road>,
    /// The recognition window T it used \[s\].
    pub window_s: f64,
    /// Block indexes and metrics, built on first use per wheel.
    pub derived: Derived,
    /// The log's truth, shared with the caller's when the analysis covers the whole log
    /// (not copied per analysis: a 10-minute log's is 2.4 million samples per column).
    pub truth: Arc<Truth>,
    pub skipped: [u64; 4],
}

/// A log's time and vehicle-speed columns, as its analyses hold them: shared, so that an
/// analysis is assembled without copying them. The workbench assembles two per re-run
/// (the shown wheel's preview and the whole) and keeps the one before for its A/B; on a
/// 10-minute 1 kHz log each copy was 9.6 MB.
#[derive(Debug, Clone, PartialEq)]
pub struct LogAxes {
    pub time_s: Arc<[f64]>,
    pub vehicle_speed_m_s: Arc<[f64]>,
}

impl LogAxes {
    /// `log`'s columns, copied once.
    pub fn of(log: &Log) -> Self {
        let n = log.len();
        Self {
            time_s: log.time_s[..n].into(),
            vehicle_speed_m_s: log.vehicle_speed_m_s[..n].into(),
        }
    }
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
}

const NONE: f64 = f64::NAN;

impl WheelSeries {
    pub fn with_capacity(n: usize) -> Self {
        let column = || Vec::with_capacity(n);
        Self {
            slip: column(),
            mu: column(),
            mu_max: column(),
            optimal_slip: column(),
            road: column(),
            confidence: column(),
            rim_speed_m_s: column(),
        }
    }

    /// Records one sample's estimate and the wheel's rim speed ω·R.
    pub fn push(&mut self, e: &WheelEstimate, rim_speed_m_s: f64) {
        let id = e.identification;
        self.rim_speed_m_s.push(rim_speed_m_s);
        self.slip.push(e.slip.unwrap_or(NONE));
        self.mu.push(e.mu.unwrap_or(NONE));
        self.mu_max.push(id.map_or(NONE, |d| d.mu_max));
        self.optimal_slip.push(id.map_or(NONE, |d| d.optimal_slip));
        self.road.push(id.map_or(NONE, |d| d.road as f64));
        self.confidence.push(id.map_or(NONE, |d| d.confidence));
    }

    pub fn len(&self) -> usize {
        self.slip.len()
    }

    /// The series from its columns in [`WheelSeries::columns`]' order.
    pub fn from_columns(columns: [Vec<f64>; 7]) -> Self {
        let [slip, mu, mu_max, optimal_slip, road, confidence, rim_speed_m_s] = columns;
        Self {
            slip,
            mu,
            mu_max,
            optimal_slip,
            road,
            confidence,
            rim_speed_m_s,
        }
    }

    /// The columns, in the order of the fields.
    pub fn columns(&self) -> [&[f64]; 7] {
        [
            &self.slip,
            &self.mu,
            &self.mu_max,
            &self.optimal_slip,
            &self.road,
            &self.confidence,
            &self.rim_speed_m_s,
        ]
    }

    /// The bytes its columns' values take.
    pub fn bytes(&self) -> usize {
        let values: usize = self.columns().iter().map(|c| c.len()).sum();
        values * std::mem::size_of::<f64>()
    }

    pub fn is_empty(&self) -> bool {
        self.slip.is_empty()
    }
}

/// One wheel's series over a whole log and the samples its estimator skipped: the unit
/// of work the workbench hands to a Web Worker.
pub fn analyse_wheel(
    log: &Log,
    config: &Config,
    wheel: Wheel,
) -> Result<(WheelSeries, u64), ConfigError> {
    let mut series = WheelSeries::with_capacity(log.len());
    let sink = series_sink(&mut series, log, config, wheel);
    let estimator = identify_wheel(log, config, wheel, sink)?;
    Ok((series, estimator.skipped()))
}

/// What records one wheel's estimates into `series`.
fn series_sink<'a>(
    series: &'a mut WheelSeries,
    log: &'a Log,
    config: &Config,
    wheel: Wheel,
) -> impl FnMut(usize, &WheelEstimate) + Send + 'a {
    let omega = &log.wheel_speed_rad_s[wheel as usize];
    let radius = config.vehicle.wheel_radius_m;
    move |i, e| series.push(e, omega.get(i).copied().unwrap_or(NONE) * radius)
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
    let skipped = identify_wheels(threads, log, config, sinks)?.skipped();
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
    /// are all of it).
    pub fn snapshot(&self, truth: &Arc<Truth>, skipped: [u64; 4]) -> Analysis {
        Analysis {
            time_s: self.time_s.as_slice().into(),
            vehicle_speed_m_s: self.vehicle_speed_m_s.as_slice().into(),
            wheels: self.wheels.clone().map(Arc::new),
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
    blocks: [OnceLock<[BlockIndex; 8]>; 4],
    metrics: [OnceLock<WheelMetrics>; 4],
}

impl PartialEq for Derived {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Analysis {
    /// The analysis of the log whose columns are `axes` from its four wheels' series and
    /// skipped counts, as [`analyse_wheel`] gives them (in [`Wheel::ALL`] order).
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
    pub fn adopt_derived(&mut self, from: &Analysis, wheel: usize) {
        let w = wheel.min(3);
        // Unset here, so these cannot fail; where one was set, it stands.
        if let Some(blocks) = from.derived.blocks[w].get() {
            let _ = self.derived.blocks[w].set(blocks.clone());
        }
        if let Some(metrics) = from.derived.metrics[w].get() {
            let _ = self.derived.metrics[w].set(metrics.clone());
        }
    }

    /// Sets `wheel`'s metrics where they were computed already, by [`crate::wheel_metrics`]
    /// over the same series, log and truth (a Web Worker's, beside the series); no-op if
    /// this analysis has them.
    pub fn set_metrics(&mut self, wheel: usize, metrics: WheelMetrics) {
        let _ = self.derived.metrics[wheel.min(3)].set(metrics);
    }

    /// The last sample at or before `time_s` (time is non-decreasing), if any.
    pub fn sample_at(&self, time_s: f64) -> Option<usize> {
        self.time_s.partition_point(|&t| t <= time_s).checked_sub(1)
    }

    /// The block indexes of `wheel`'s plotted series, built once.
    pub fn block_indexes(&self, wheel: usize) -> &[BlockIndex; 8] {
        let w = wheel.min(3);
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
            ]
        })
    }

    /// `wheel`'s [`crate::metrics()`], computed once.
    pub fn metrics(&self, wheel: usize) -> &WheelMetrics {
        let w = wheel.min(3);
        self.derived.metrics[w].get_or_init(|| crate::metrics::metrics(self, w))
    }

    /// The end of the run and its headline figures (from [`crate::metrics()`]).
    pub fn summary(&self, wheel: Wheel) -> WheelSummary {
        let w = wheel as usize;
        let s = &self.wheels[w];
        let last = s.road.iter().rposition(|r| !r.is_nan());
        let road_name = |r: f64| self.roads.get(r as usize).map(|road| road.name.clone());
        let m = self.metrics(w);
        WheelSummary {
            final_road: last.and_then(|i| road_name(s.road[i])),
            final_mu_max: last.and_then(|i| s.mu_max.get(i).copied()),
            final_optimal_slip: last.and_then(|i| s.optimal_slip.get(i).copied()),
            identified_share: m.identified_share,
            correct_road_share: m.truth.as_ref().and_then(|t| t.correct_road_share),
            mu_max_error_median: m.truth.as_ref().and_then(|t| t.mu_max_error_median),
            road_switches: m.switches,
        }
    }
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
        // Seven columns of one f64 per sample.
        assert_eq!(wheel.bytes(), 7 * 8 * sim.log.len());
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
        let svg = |a: &Analysis, wheel: usize| {
            use plotters::prelude::{IntoDrawingArea, SVGBackend};
            let mut out = String::new();
            {
                let root = SVGBackend::with_string(&mut out, (800, 600)).into_drawing_area();
                let view = (a.time_s[0], a.time_s[a.time_s.len() - 1]);
                crate::plot::draw_identification(&root, a, wheel, view, Some(view.1 / 2.0))
                    .unwrap();
                root.present().unwrap();
            }
            out
        };
        for wheel in Wheel::ALL {
            let w = wheel as usize;
            let mut wheels: [(Arc<WheelSeries>, u64); 4] = Default::default();
            wheels[w] = (full.wheels[w].clone(), full.skipped[w]);
            let axes = LogAxes::of(&sim.log);
            let preview = Analysis::assemble(&axes, &Arc::new(truth.clone()), &config, wheels);
            assert_eq!(svg(&preview, w), svg(&full, w), "{wheel:?}");
            assert_eq!(preview.metrics(w), full.metrics(w), "{wheel:?}");
            let mut complete = analyse(&sim.log, &truth, &config).unwrap();
            complete.adopt_derived(&preview, w);
            assert!(complete.derived.blocks[w].get() == full.derived.blocks[w].get());
            assert!(complete.derived.metrics[w].get() == Some(full.metrics(w)));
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
