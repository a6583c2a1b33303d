//! The per-wheel streaming estimator: slip → force → load → μ → window → identification.
//!
//! Contract:
//! - [`WheelEstimator::push`] takes one sample and returns this wheel's estimate at
//!   that sample. Memory is O(window); the work is O(roads) per sample.
//! - Sign conventions: wheel torque traction positive, braking negative; `fx_n`
//!   follows the same sign; slip ≥ 0 in both modes; μ is compared with the
//!   curves by magnitude.
//! - Force at sample k is the RLS estimate over the interval (k−1, k], from Eq. (4)
//!   with sample k−1's torque. The first valid sample has no force yet.
//! - A sample with a non-finite value, a sentinel or a value outside its plausible range
//!   ([`crate::limits`]), or a time not after the last accepted one, is skipped: it
//!   changes no state, is counted in [`WheelEstimator::skipped`] and
//!   [`WheelEstimator::flag_counts`], and its estimate carries only the held
//!   identification and the flag that says why ([`SampleFlags`]).
//! - A μ beyond the physical ([`SignalLimits::max_abs_mu`]) is reported, flagged
//!   `mu_implausible` and kept out of the recognition window.
//! - Below `min_speed_m_s` there is no slip, hence no window sample and no new
//!   identification (the RLS keeps tracking). A normal load below
//!   [`MIN_LOAD_FRACTION`] of the static load gives no μ (lifted wheel).
//! - The identification is updated only when the sample's slip is ≥ `min_slip`,
//!   the window's confidence is ≥ `min_confidence` and, with `require_full_window`, the
//!   window is full (samples without a break for T); otherwise the last one is held.
//!   Before the first, `identification` is `None` and `target_slip` is the
//!   grippiest road's s_op (dry asphalt in the paper's table), as the paper says.

use crate::config::{Config, EstimatorParams};
use crate::flags::{FlagCounts, SampleFlags};
use crate::limits::{Reading, SignalKind, SignalLimits};
use crate::load::WheelLoad;
use crate::numeric::non_negative;
use crate::rls::{ForceRls, WheelInterval, WheelModel};
use crate::road::{grippiest_road, Road, RoadPeak};
use crate::slip::slip_ratio;
use crate::wheel::Wheel;
use crate::window::{RecognitionWindow, ScaleSpread};

/// A load below this share of the wheel's static load gives no μ.
pub const MIN_LOAD_FRACTION: f64 = 0.05;

/// What one wheel's estimator needs of one log sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSample {
    pub time_s: f64,
    pub vehicle_speed_m_s: f64,
    pub longitudinal_accel_m_s2: f64,
    pub wheel_speed_rad_s: f64,
    pub torque_nm: f64,
}

/// The identified road and its characteristics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Identification {
    /// Index into the road table.
    pub road: usize,
    /// The configured best estimate: the table's μmax, or `scale · mu_max_table`.
    pub mu_max: f64,
    pub optimal_slip: f64,
    pub mu_max_table: f64,
    pub confidence: f64,
    pub scale: f64,
    /// The window's spread about the scaled curve: [`Identification::scale_std`].
    pub scale_spread: ScaleSpread,
}

impl Identification {
    /// Standard error of [`Identification::scale`] ([`ScaleSpread::std`]).
    pub fn scale_std(&self) -> f64 {
        self.scale_spread.std()
    }
}

/// One wheel's estimate at one sample. `None` means "not available at this sample".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelEstimate {
    pub slip: Option<f64>,
    pub fx_n: Option<f64>,
    pub fz_n: Option<f64>,
    pub mu: Option<f64>,
    /// The held identification; `None` before the first.
    pub identification: Option<Identification>,
    /// The slip a controller should aim at: the identified s_op, or the default.
    pub target_slip: f64,
    /// True when the identification was (re)computed at this sample.
    pub updated: bool,
    /// Where this estimate cannot be trusted, and why.
    pub flags: SampleFlags,
}

impl WheelEstimate {
    /// What, if anything, in this estimate breaks the promise of a trusted output: a
    /// value that is not finite, a μ beyond `limits.max_abs_mu` without its flag, or an
    /// identified μmax beyond 5. The fuzz tests hold every estimate to it.
    pub fn untrustworthy(&self, limits: &SignalLimits) -> Option<&'static str> {
        let values = [self.slip, self.fx_n, self.fz_n, self.mu];
        if values.into_iter().flatten().any(|v| !v.is_finite()) {
            return Some("a value that is not finite");
        }
        if self.mu.is_some_and(|mu| mu.abs() > limits.max_abs_mu)
            && !self.flags.contains(SampleFlags::MU_IMPLAUSIBLE)
        {
            return Some("an unphysical μ without its flag");
        }
        let id = self.identification?;
        let figures = [id.mu_max, id.optimal_slip, id.confidence, id.scale];
        if figures.iter().any(|v| !v.is_finite()) {
            return Some("an identification that is not finite");
        }
        (id.mu_max.abs() > 5.0).then_some("an identified μmax beyond 5")
    }
}

#[derive(Debug, Clone, Copy)]
struct Previous {
    time_s: f64,
    wheel_speed_rad_s: f64,
    torque_nm: f64,
    rolling_torque_nm: f64,
}

/// Streaming estimator of one wheel. Build it from a validated [`Config`].
#[derive(Debug, Clone)]
pub struct WheelEstimator {
    wheel: Wheel,
    wheel_radius_m: f64,
    params: EstimatorParams,
    peaks: Vec<RoadPeak>,
    default_target_slip: f64,
    /// Fz as a line in a_x, and the floor below which there is no μ [N].
    load: WheelLoad,
    min_load_n: f64,
    model: WheelModel,
    /// Rolling-resistance coefficient × wheel radius [m]: T_f = this × Fz.
    rolling_lever_m: f64,
    rls: ForceRls,
    window: RecognitionWindow,
    limits: SignalLimits,
    previous: Option<Previous>,
    identification: Option<Identification>,
    flag_counts: FlagCounts,
}

impl WheelEstimator {
    /// `config` must have passed [`Config::validate`]; [`crate::Estimator::new`] checks it.
    pub(crate) fn new(wheel: Wheel, config: &Config) -> Self {
        let p = &config.estimator;
        let v = &config.vehicle;
        let load = WheelLoad::new(v, wheel);
        let peaks: Vec<RoadPeak> = config.roads.iter().map(Road::peak).collect();
        let default_target_slip =
            grippiest_road(&config.roads).map_or(0.0, |j| peaks[j].optimal_slip);
        Self {
            wheel,
            wheel_radius_m: v.wheel_radius_m,
            params: p.clone(),
            peaks,
            default_target_slip,
            load,
            min_load_n: MIN_LOAD_FRACTION * load.static_n,
            model: WheelModel::new(v.wheel_radius_m, v.wheel_inertia_kg_m2),
            rolling_lever_m: v.rolling_resistance_coeff * v.wheel_radius_m,
            rls: ForceRls::new(
                p.initial_force_n,
                p.initial_gain,
                p.forgetting_factor,
                p.max_gain,
            ),
            window: RecognitionWindow::new(&config.roads, p.window_s),
            limits: SignalLimits::new(config),
            previous: None,
            identification: None,
            flag_counts: FlagCounts::default(),
        }
    }

    pub fn wheel(&self) -> Wheel {
        self.wheel
    }

    /// Samples skipped so far (missing or implausible values, time not increasing).
    pub fn skipped(&self) -> u64 {
        self.flag_counts.skipped()
    }

    /// How many samples so far carried each flag.
    pub fn flag_counts(&self) -> FlagCounts {
        self.flag_counts
    }

    pub fn identification(&self) -> Option<Identification> {
        self.identification
    }

    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn held(&self, flags: SampleFlags) -> WheelEstimate {
        WheelEstimate {
            slip: None,
            fx_n: None,
            fz_n: None,
            mu: None,
            identification: self.identification,
            target_slip: self.target_slip(),
            updated: false,
            flags: flags | self.held_flag(false),
        }
    }

    /// `held` when an identification exists and was not updated.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn held_flag(&self, updated: bool) -> SampleFlags {
        if self.identification.is_some() && !updated {
            SampleFlags::HELD
        } else {
            SampleFlags::empty()
        }
    }

    fn target_slip(&self) -> f64 {
        self.identification
            .map_or(self.default_target_slip, |id| id.optimal_slip)
    }

    /// Why the sample must be skipped: empty when it is usable.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn input_flags(&self, s: &WheelSample) -> SampleFlags {
        let l = &self.limits;
        let values = [
            s.vehicle_speed_m_s,
            s.longitudinal_accel_m_s2,
            s.wheel_speed_rad_s,
            s.torque_nm,
        ];
        let mut flags = SampleFlags::empty();
        if !l.plausible(values) {
            flags = Self::implausible_flags(l, values);
        }
        if !s.time_s.is_finite() {
            flags |= SampleFlags::MISSING_INPUT;
        } else if self.previous.is_some_and(|p| s.time_s <= p.time_s) {
            flags |= SampleFlags::TIME_NOT_INCREASING;
        }
        flags
    }

    /// Why some of `values` (in [`SignalKind::ALL`] order) are not plausible.
    #[cold]
    fn implausible_flags(limits: &SignalLimits, values: [f64; 4]) -> SampleFlags {
        let mut flags = SampleFlags::empty();
        for (kind, value) in SignalKind::ALL.into_iter().zip(values) {
            match limits.check(kind, value) {
                Reading::Plausible => {}
                Reading::Missing => flags |= SampleFlags::MISSING_INPUT,
                Reading::OutOfRange => flags |= SampleFlags::OUT_OF_RANGE,
            }
        }
        flags
    }

    /// Consumes one sample; see the module docs for what is returned when.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn push(&mut self, sample: &WheelSample) -> WheelEstimate {
        let input = self.input_flags(sample);
        if !input.is_empty() {
            self.flag_counts.add(input);
            return self.held(input);
        }
        let fz_n = self.load.at(sample.longitudinal_accel_m_s2);
        let rolling_torque_nm =
            self.rolling_lever_m * non_negative(fz_n) * sample.wheel_speed_rad_s.signum();
        let fx_n = self.previous.map(|prev| self.update_force(&prev, sample));
        self.previous = Some(Previous {
            time_s: sample.time_s,
            wheel_speed_rad_s: sample.wheel_speed_rad_s,
            torque_nm: sample.torque_nm,
            rolling_torque_nm,
        });
        let slip = slip_ratio(
            sample.wheel_speed_rad_s,
            sample.vehicle_speed_m_s,
            self.wheel_radius_m,
            self.params.min_speed_m_s,
        )
        .map(|s| s.ratio);
        let mu = fx_n.filter(|_| fz_n > self.min_load_n).map(|fx| fx / fz_n);
        let physical = mu.filter(|m| m.abs() <= self.limits.max_abs_mu);
        let mut flags = SampleFlags::empty();
        if mu.is_some() && physical.is_none() {
            flags |= SampleFlags::MU_IMPLAUSIBLE;
            self.flag_counts.add(flags);
        }
        let updated = self.recognise(sample.time_s, slip, physical);
        WheelEstimate {
            slip,
            fx_n,
            fz_n: Some(fz_n),
            mu,
            identification: self.identification,
            target_slip: self.target_slip(),
            updated,
            flags: flags | self.held_flag(updated),
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn update_force(&mut self, prev: &Previous, sample: &WheelSample) -> f64 {
        let interval = WheelInterval {
            wheel_speed_start_rad_s: prev.wheel_speed_rad_s,
            wheel_speed_end_rad_s: sample.wheel_speed_rad_s,
            dt_s: sample.time_s - prev.time_s,
            torque_nm: prev.torque_nm,
            rolling_torque_nm: prev.rolling_torque_nm,
        };
        let (phi, y) = self.model.regression(&interval);
        self.rls.update(phi, y)
    }

    /// Window bookkeeping and the identification update; true when it was updated.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn recognise(&mut self, time_s: f64, slip: Option<f64>, mu: Option<f64>) -> bool {
        match (slip, mu) {
            (Some(s), Some(m)) => self.window.push(time_s, s, m.abs()),
            _ => self.window.evict_before(time_s),
        }
        if slip.is_none_or(|s| s < self.params.min_slip) || mu.is_none() {
            return false;
        }
        let Some(fit) = self.window.fit() else {
            return false;
        };
        if fit.confidence < self.params.min_confidence
            || (self.params.require_full_window && !fit.full)
        {
            return false;
        }
        let peak = self.peaks[fit.best_road];
        let excited = fit.max_slip >= self.params.continuous_min_excitation * peak.optimal_slip;
        let mu_max = if self.params.continuous_mu_max && excited {
            fit.scale * peak.mu_max
        } else {
            peak.mu_max
        };
        self.identification = Some(Identification {
            road: fit.best_road,
            mu_max,
            optimal_slip: peak.optimal_slip,
            mu_max_table: peak.mu_max,
            confidence: fit.confidence,
            scale: fit.scale,
            scale_spread: fit.scale_spread,
        });
        true
    }
}
