//! One wheel's results as plot-ready columns.
//!
//! Contract: a [`WheelSeries`] holds one value per sample and column (NaN where the
//! estimator has none: below the speed guard, before the first identification); `road`
//! holds the road-table index as f64, `flags` the sample's `SampleFlags` bits as f64.
//! [`analyse_wheel`] fills one from the core's batch
//! API over a whole log. Whole-vehicle analyses are [`crate::analysis`]'s.

use std::sync::Arc;

use roadid_core::{
    identify_wheel, Config, ConfigError, Log, SampleFlags, Wheel, WheelEstimate, WheelTotals,
};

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
    /// The identification's μmax band.
    pub mu_max_lo: Vec<f64>,
    pub mu_max_hi: Vec<f64>,
    /// A locked wheel's sliding friction ([`WheelEstimate::mu_sliding`]).
    pub mu_sliding: Vec<f64>,
    /// The sample's quality flags' bits.
    pub flags: Vec<f64>,
    /// Where within each interval the logged torque acts, as the run's log decided it
    /// ([`roadid_core::WheelEstimator::torque_timing`]): one figure for the run, not a
    /// column.
    pub torque_timing: Option<f64>,
}

/// How much a sample's flags say about its trust, for shading a plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Trust {
    /// An ordinary estimate, or one whose identification is only held.
    Ordinary = 0,
    /// The sample does not identify (low speed, stale speed, low rate, low excitation).
    NotIdentifying = 1,
    /// μ does not measure the road, or the sample was skipped.
    Untrusted = 2,
}

impl Trust {
    /// The trust a sample's flags' bits (as [`WheelSeries::flags`] holds them) give.
    pub fn of(bits: f64) -> Trust {
        let flags = SampleFlags::from_bits_truncate(bits as u16);
        if flags.intersects(SampleFlags::NO_MU | SampleFlags::SKIPPED) {
            Trust::Untrusted
        } else if flags.intersects(SampleFlags::NO_IDENTIFICATION) {
            Trust::NotIdentifying
        } else {
            Trust::Ordinary
        }
    }
}

/// A log's time and vehicle-speed columns, as its analyses hold them: shared, so that an
/// analysis is assembled without copying them (the workbench assembles two per re-run,
/// the shown wheel's preview and the whole, and keeps the one before for its A/B).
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

/// The value of a sample without one.
pub(crate) const NONE: f64 = f64::NAN;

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
            mu_max_lo: column(),
            mu_max_hi: column(),
            mu_sliding: column(),
            flags: column(),
            torque_timing: None,
        }
    }

    /// Records the run's `totals` that a series keeps (its torque timing) and gives its
    /// skipped samples, which the analysis keeps beside it.
    pub(crate) fn record_totals(&mut self, totals: WheelTotals) -> u64 {
        self.torque_timing = totals.torque_timing;
        totals.flags.skipped()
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
        self.mu_max_lo.push(id.map_or(NONE, |d| d.mu_max_lo));
        self.mu_max_hi.push(id.map_or(NONE, |d| d.mu_max_hi));
        self.mu_sliding.push(e.mu_sliding.unwrap_or(NONE));
        self.flags.push(f64::from(e.flags.bits()));
    }

    pub fn len(&self) -> usize {
        self.slip.len()
    }

    /// How many columns a series has.
    pub const COLUMNS: usize = 11;

    /// The series from its columns in [`WheelSeries::columns`]' order, without a torque
    /// timing (not a column).
    pub fn from_columns(columns: [Vec<f64>; Self::COLUMNS]) -> Self {
        let [slip, mu, mu_max, optimal_slip, road, confidence, rim_speed_m_s, mu_max_lo, mu_max_hi, mu_sliding, flags] =
            columns;
        Self {
            slip,
            mu,
            mu_max,
            optimal_slip,
            road,
            confidence,
            rim_speed_m_s,
            mu_max_lo,
            mu_max_hi,
            mu_sliding,
            flags,
            torque_timing: None,
        }
    }

    /// The columns, in the order of the fields.
    pub fn columns(&self) -> [&[f64]; Self::COLUMNS] {
        [
            &self.slip,
            &self.mu,
            &self.mu_max,
            &self.optimal_slip,
            &self.road,
            &self.confidence,
            &self.rim_speed_m_s,
            &self.mu_max_lo,
            &self.mu_max_hi,
            &self.mu_sliding,
            &self.flags,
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
    let totals = identify_wheel(log, config, wheel, sink)?.totals();
    let skipped = series.record_totals(totals);
    Ok((series, skipped))
}

/// What records one wheel's estimates into `series`.
pub(crate) fn series_sink<'a>(
    series: &'a mut WheelSeries,
    log: &'a Log,
    config: &Config,
    wheel: Wheel,
) -> impl FnMut(usize, &WheelEstimate) + Send + 'a {
    let omega = &log.wheel_speed_rad_s[wheel.index()];
    let radius = config.vehicle.wheel_radius_m;
    move |i, e| series.push(e, omega.get(i).copied().unwrap_or(NONE) * radius)
}
