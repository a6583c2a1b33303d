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
//! - With `plausibility_rules` off (the paper's method), every flag is still raised, but
//!   only `mu_implausible` keeps μ out of the window, only the input flags,
//!   `mu_implausible` and `low_speed` keep a sample from identifying, and nothing drops
//!   a held identification or scales a torque. What follows is with them on.
//! - A μ that does not measure the road is reported, flagged and kept out of the
//!   recognition window ([`SampleFlags::NO_MU`]): beyond the physical
//!   ([`SignalLimits::max_abs_mu`]), a wheel braked at a slip ≥ [`LOCK_SLIP`] (locked:
//!   the torque is the brake's), a broken force balance (the sample's
//!   `vehicle` verdict, from [`crate::checks`]), or an interval whose force from the
//!   wheel model, (T − J·ω̇)/R, the RLS's measurement, is beyond [`OUTLIER_LIMIT`] × the
//!   largest physical force (`force_outlier`): a dropout or a spike, not the tyre's. The
//!   RLS is not updated with it, so one such sample does not bend the force for the
//!   RLS's memory after it. ω̇ is taken over the time since the wheel speed last changed,
//!   so a speed held between a slow bus's updates, whose change comes in one interval,
//!   is not an outlier. (The bound is on the measurement, not on the innovation
//!   y − φ·F̂: after a run of refused samples, a bound on the innovation would go on
//!   refusing a plausible force for as long as the estimate stayed off.)
//! - With `adapt_torque_timing` each interval's torque lies between its two samples'
//!   as the log's own timing says ([`crate::torque_timing`]); without, Eq. (4)'s T(k).
//!   An interval refused as an outlier is not weighed by the timing either.
//! - Below `min_speed_m_s` there is no slip (`low_speed`), hence no window sample and no
//!   new identification (the RLS keeps tracking). A normal load below
//!   [`MIN_LOAD_FRACTION`] of the static load gives no μ (lifted wheel).
//! - The identification is updated only when the sample carries no flag of
//!   [`SampleFlags::NO_IDENTIFICATION`], its slip is ≥ `min_slip`, with
//!   `require_full_window` the window is full (samples without a break for T), the
//!   window's confidence is ≥ `min_confidence` (else `ambiguous`: the two best roads fit
//!   about as well), and with `max_band_width` > 0 the window's μmax
//!   band ([`crate::window::RecognitionWindow::band`]) is at most that wide (else
//!   `low_excitation`); otherwise the last one is held. Before the first,
//!   `identification` is `None` and `target_slip` is the grippiest road's s_op (dry
//!   asphalt in the paper's table), as the paper says.
//! - A broken force balance also drops the held identification: it was identified
//!   from the same torque, mass and radius the balance has found wrong. So does a |μ|,
//!   entering the window after the identification was made, above its band's top by
//!   [`CONTRADICTION_MARGIN`]: the road gives more friction than it allows.
//! - A band is at least ±[`BAND_MIN_HALF_WIDTH`] about its μmax, and with
//!   `plausibility_rules` the band reported is at least 2 × [`BAND_SHAPE_FLOOR`] of it
//!   wide, about its middle: the shape error of the table's curves, which
//!   `max_band_width` does not count.
//! - With `max_band_width` > 0, the window must also reach
//!   `continuous_min_excitation` × the largest s_op among the band's roads and the
//!   recognised one: below, some road the samples fit has not shown its peak, so its
//!   μmax is a guess.
//! - Every identification carries its band, [`Identification::mu_max_lo`] to
//!   [`Identification::mu_max_hi`], which holds its μmax; every estimate carries the
//!   window's largest |μ| ([`WheelEstimate::mu_seen`]), the certain lower bound.
//! - A wheel flagged `wheel_locked` carries the locked wheels' sliding friction from the
//!   vehicle's deceleration ([`WheelEstimate::mu_sliding`], [`crate::sliding`]) once it
//!   has settled: what the road gives a sliding tyre, beside the held identification.

use crate::config::{Config, EstimatorParams};
use crate::flags::{FlagCounts, SampleFlags};
use crate::limits::{Reading, SignalKind, SignalLimits};
use crate::load::WheelLoad;
use crate::numeric::{non_negative, Decay};
use crate::rls::{ForceRls, WheelInterval, WheelModel};
use crate::road::{grippiest_road, Road, RoadPeak};
use crate::sliding::LOCK_SLIP;
use crate::slip::{slip_ratio, SlipMode};
use crate::torque_timing::TorqueTiming;
use crate::wheel::Wheel;
use crate::window::{MuMaxBand, RecognitionWindow, ScaleSpread};

/// A load below this share of the wheel's static load gives no μ.
pub const MIN_LOAD_FRACTION: f64 = 0.05;

/// The band's half-width in standard errors, and the least noise it assumes in μ: this
/// share of the window's largest |μ|, taken as at least [`BAND_NOISE_FLOOR_MU`].
pub const BAND_SIGMAS: f64 = 2.0;
pub const BAND_NOISE_FLOOR: f64 = 0.01;
pub const BAND_NOISE_FLOOR_MU: f64 = 0.1;
/// The least time over which the band takes μ's noise to be correlated \[s\]: the RLS's
/// memory τ where that is longer. μ's error against the simulator's is correlated over
/// 10–24 ms on most wheels of the development set with τ = 9.5 ms (its integrated
/// autocorrelation time; `docs/method.md`, "The RLS's memory"): the sensors' bus
/// frames and the wheel's own dynamics correlate it beyond the RLS's memory.
pub const BAND_CORRELATION_TIME_S: f64 = 0.0195;
/// The least half-width of a reported band as a share of its μmax: the shape error of
/// the table's scaled curves on tyres of other shapes, before any noise. Over Magic
/// Formula tyres swept to 2 × s_op, 90 % of their μmax fall within 8.3 % of the truth
/// (`scripts/analysis/shape_error.py`; `docs/method.md`, "The table's shapes"), shorter
/// sweeps 11–14 %. More excitation cannot narrow it, so `max_band_width` does not count
/// it.
pub const BAND_SHAPE_FLOOR: f64 = 0.08;
/// The least half-width of a band: no μmax is claimed finer than this.
pub const BAND_MIN_HALF_WIDTH: f64 = 0.02;
/// A held identification is dropped once the window's largest |μ| exceeds its band's
/// top by this: the road gives more friction than the identification allows.
pub const CONTRADICTION_MARGIN: f64 = 0.05;
/// The largest interval force (T − J·ω̇)/R the RLS takes, in physical forces (|μ| bound
/// × max(Fz, static Fz)): twice the bound leaves an encoder's noise in J·ω̇/R, a few
/// hundred newtons at 1 kHz, far inside the 10–20 kN limit, while a wheel-speed dropout
/// (ω to 0 for one sample) makes about 10⁵ N.
pub const OUTLIER_LIMIT: f64 = 2.0;

/// What one wheel's estimator needs of one log sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSample {
    pub time_s: f64,
    pub vehicle_speed_m_s: f64,
    pub longitudinal_accel_m_s2: f64,
    pub wheel_speed_rad_s: f64,
    pub torque_nm: f64,
    /// The vehicle-level checks' verdict at this sample ([`crate::checks::VehicleChecks`]):
    /// their flags, and the force balance's torque gain.
    pub vehicle: VehicleVerdict,
}

/// What the vehicle-level checks say of one sample, for all four wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleVerdict {
    pub flags: SampleFlags,
    /// The factor the wheels' torques are to be scaled by (1 until a gain is fitted).
    pub torque_gain: f64,
    /// The locked wheels' sliding friction ([`crate::sliding`]); `None` with no wheel
    /// locked, or before it has settled.
    pub sliding_mu: Option<f64>,
}

impl VehicleVerdict {
    pub const NONE: VehicleVerdict = VehicleVerdict {
        flags: SampleFlags::empty(),
        torque_gain: 1.0,
        sliding_mu: None,
    };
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
    /// The μmax range the window could not tell apart, holding `mu_max`.
    pub mu_max_lo: f64,
    pub mu_max_hi: f64,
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
    /// The largest |μ| in the recognition window: μmax is at least this (within the
    /// noise), whatever the road. `None` while the window is empty.
    pub mu_seen: Option<f64>,
    /// The sliding friction of the locked wheels, this one among them
    /// ([`crate::sliding`]): given only where the estimate is flagged `wheel_locked`.
    pub mu_sliding: Option<f64>,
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
        let values = [self.slip, self.fx_n, self.fz_n, self.mu, self.mu_sliding];
        if values.into_iter().flatten().any(|v| !v.is_finite()) {
            return Some("a value that is not finite");
        }
        if self.mu.is_some_and(|mu| mu.abs() > limits.max_abs_mu)
            && !self.flags.contains(SampleFlags::MU_IMPLAUSIBLE)
        {
            return Some("an unphysical μ without its flag");
        }
        let id = self.identification?;
        if !(id.mu_max_lo <= id.mu_max && id.mu_max <= id.mu_max_hi) {
            return Some("an identification outside its band");
        }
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
    /// When the wheel speed took this value: a sensor held at a bus's rate (100 Hz CAN
    /// in a 1 kHz log) changes only at its updates.
    speed_since_s: f64,
    torque_nm: f64,
    rolling_torque_nm: f64,
}

/// What one wheel's run over a log adds up to, beside its estimates.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelTotals {
    /// How many samples carried each flag.
    pub flags: FlagCounts,
    /// Where within each interval the logged torque acts, as the log decided it
    /// ([`WheelEstimator::torque_timing`]).
    pub torque_timing: Option<f64>,
}

/// Streaming estimator of one wheel. Build it from a validated [`Config`].
#[derive(Debug, Clone)]
pub struct WheelEstimator {
    wheel: Wheel,
    wheel_radius_m: f64,
    params: EstimatorParams,
    peaks: Vec<RoadPeak>,
    /// The samples over which μ's noise is correlated: the RLS memory, 1/(1 − λ), or
    /// τ/Δt with τ at least [`BAND_CORRELATION_TIME_S`].
    correlation_samples: f64,
    /// λ = exp(−Δt/τ) of the last interval.
    forgetting: Decay,
    default_target_slip: f64,
    /// Fz as a line in a_x, and the floor below which there is no μ [N].
    load: WheelLoad,
    min_load_n: f64,
    /// [`OUTLIER_LIMIT`] × the physical |μ| bound: × max(Fz, static Fz), the largest
    /// interval force the RLS takes [N].
    outlier_per_load: f64,
    model: WheelModel,
    /// Rolling-resistance coefficient × wheel radius [m]: T_f = this × Fz.
    rolling_lever_m: f64,
    rls: ForceRls,
    /// Where within each interval the logged torque acts, with `adapt_torque_timing`.
    timing: TorqueTiming,
    window: RecognitionWindow,
    limits: SignalLimits,
    previous: Option<Previous>,
    identification: Option<Identification>,
    /// The largest |μ| entering the window since the identification was last updated.
    seen_since_update: f64,
    flag_counts: FlagCounts,
}

impl WheelEstimator {
    /// `config` must have passed [`Config::validate`]; [`crate::Estimator::new`] checks it.
    pub(crate) fn new(wheel: Wheel, config: &Config) -> Self {
        let p = &config.estimator;
        let v = &config.vehicle;
        let load = WheelLoad::new(v, wheel);
        let limits = SignalLimits::new(config);
        let peaks: Vec<RoadPeak> = config.roads.iter().map(Road::peak).collect();
        let default_target_slip =
            grippiest_road(&config.roads).map_or(0.0, |j| peaks[j].optimal_slip);
        Self {
            wheel,
            wheel_radius_m: v.wheel_radius_m,
            params: p.clone(),
            peaks,
            correlation_samples: 1.0 / (1.0 - p.forgetting_factor).max(1e-9),
            forgetting: Decay::default(),
            default_target_slip,
            load,
            min_load_n: MIN_LOAD_FRACTION * load.static_n,
            outlier_per_load: OUTLIER_LIMIT * limits.max_abs_mu,
            model: WheelModel::new(v.wheel_radius_m, v.wheel_inertia_kg_m2),
            rolling_lever_m: v.rolling_resistance_coeff * v.wheel_radius_m,
            rls: ForceRls::new(
                p.initial_force_n,
                p.initial_gain,
                p.forgetting_factor,
                p.max_gain,
            ),
            timing: TorqueTiming::default(),
            window: RecognitionWindow::new(&config.roads, p.window_s),
            limits,
            previous: None,
            identification: None,
            seen_since_update: 0.0,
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

    /// What this wheel's run so far adds up to: its flag counts and torque timing.
    pub fn totals(&self) -> WheelTotals {
        WheelTotals {
            flags: self.flag_counts,
            torque_timing: self.torque_timing(),
        }
    }

    /// Where within each interval the logged torque acts, as the log has decided it
    /// ([`TorqueTiming::found`]: 0 at the interval's start sample, 1 at its end); `None`
    /// without `adapt_torque_timing`, or while the torque has not moved enough to tell.
    pub fn torque_timing(&self) -> Option<f64> {
        self.params
            .adapt_torque_timing
            .then(|| self.timing.found())
            .flatten()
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
            mu_seen: self.window.max_mu(),
            mu_sliding: None,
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
        let outlier_n = self.outlier_per_load * fz_n.max(self.load.static_n);
        let torque_nm = sample.torque_nm * self.torque_gain(sample);
        let force =
            (self.previous).map(|prev| self.update_force(&prev, sample, torque_nm, outlier_n));
        let fx_n = force.map(|(fx, _)| fx);
        let speed_since_s = match self.previous {
            Some(p) if p.wheel_speed_rad_s == sample.wheel_speed_rad_s => p.speed_since_s,
            _ => sample.time_s,
        };
        self.previous = Some(Previous {
            time_s: sample.time_s,
            wheel_speed_rad_s: sample.wheel_speed_rad_s,
            speed_since_s,
            torque_nm,
            rolling_torque_nm,
        });
        let slip = slip_ratio(
            sample.wheel_speed_rad_s,
            sample.vehicle_speed_m_s,
            self.wheel_radius_m,
            self.params.min_speed_m_s,
        );
        let mut flags = sample.vehicle.flags & SampleFlags::VEHICLE;
        if force.is_some_and(|(_, taken)| !taken) {
            flags |= SampleFlags::FORCE_OUTLIER;
        }
        match slip {
            None => flags |= SampleFlags::LOW_SPEED,
            Some(s) if s.mode == SlipMode::Braking && s.ratio >= LOCK_SLIP => {
                flags |= SampleFlags::WHEEL_LOCKED
            }
            Some(_) => {}
        }
        let slip = slip.map(|s| s.ratio);
        let mu = fx_n.filter(|_| fz_n > self.min_load_n).map(|fx| fx / fz_n);
        if mu.is_some_and(|m| m.abs() > self.limits.max_abs_mu) {
            flags |= SampleFlags::MU_IMPLAUSIBLE;
        }
        let rules = self.params.plausibility_rules;
        if rules && flags.contains(SampleFlags::FORCE_BALANCE) {
            // The torque, the mass or the radius is wrong: what was identified from them
            // is as suspect as what would be.
            self.identification = None;
        }
        let no_mu = if rules {
            SampleFlags::NO_MU
        } else {
            SampleFlags::MU_IMPLAUSIBLE
        };
        let road_mu = mu.filter(|_| !flags.intersects(no_mu));
        let (updated, excitation) = self.recognise(sample.time_s, slip, road_mu, flags);
        flags |= excitation;
        self.flag_counts.add(flags);
        WheelEstimate {
            slip,
            fx_n,
            fz_n: Some(fz_n),
            mu,
            mu_seen: self.window.max_mu(),
            mu_sliding: sample
                .vehicle
                .sliding_mu
                .filter(|_| flags.contains(SampleFlags::WHEEL_LOCKED)),
            identification: self.identification,
            target_slip: self.target_slip(),
            updated,
            flags: flags | self.held_flag(updated),
        }
    }

    /// The factor the sample's torque is scaled by: the force balance's gain, with the
    /// plausibility rules on.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn torque_gain(&self, sample: &WheelSample) -> f64 {
        if self.params.plausibility_rules {
            sample.vehicle.torque_gain
        } else {
            1.0
        }
    }

    /// The RLS force after the interval from `prev` to `sample`, whose (gain-scaled)
    /// torque is `torque_nm`, and whether the interval was taken: with the plausibility
    /// rules on, one whose own force is beyond `outlier_n` leaves the RLS as it was (it
    /// is flagged either way).
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn update_force(
        &mut self,
        prev: &Previous,
        sample: &WheelSample,
        torque_nm: f64,
        outlier_n: f64,
    ) -> (f64, bool) {
        let start = WheelInterval {
            wheel_speed_start_rad_s: prev.wheel_speed_rad_s,
            wheel_speed_end_rad_s: sample.wheel_speed_rad_s,
            dt_s: sample.time_s - prev.time_s,
            torque_nm: prev.torque_nm,
            rolling_torque_nm: prev.rolling_torque_nm,
        };
        let (phi, y_start) = self.model.regression(&start);
        // With the timing, the interval's torque is T(k) + α·(T(k+1) − T(k)): as the
        // regression is linear in the torque, its y is y_start − α·ΔT/J = y_start +
        // φ·α·ΔT/R. Without, α and the step are 0: Eq. (4)'s T(k) alone.
        let (share, step_n) = if self.params.adapt_torque_timing {
            let step_n = (torque_nm - start.torque_nm) / self.wheel_radius_m;
            (self.timing.share(), step_n)
        } else {
            (0.0, 0.0)
        };
        let y = y_start + phi * share * step_n;
        // y/φ: the interval's own force, which the innovation y − φ·F̂ compares with F̂;
        // checked with ω̇ over the time since the speed's last update, where a held speed
        // makes the whole update's change in one interval (the interval's own where the
        // speed changed at the previous sample), and with either end's torque, each of
        // which the interval's takes a share of. A NaN (non-finite inputs) is taken: the
        // update itself leaves the state alone.
        let y_update_start = if prev.speed_since_s < prev.time_s {
            let since_update = WheelInterval {
                dt_s: sample.time_s - prev.speed_since_s,
                ..start
            };
            self.model.regression(&since_update).1
        } else {
            y_start
        };
        let force_start_n = y_update_start / phi;
        let outlier = force_start_n.abs() > outlier_n || (force_start_n + step_n).abs() > outlier_n;
        if outlier && self.params.plausibility_rules {
            self.timing.break_chain();
            return (self.rls.force_n(), false);
        }
        if self.params.adapt_torque_timing {
            self.timing.push(start.dt_s, y_start / phi, step_n);
        }
        let tau = self.params.forgetting_time_s;
        let fx = if tau > 0.0 {
            let lambda = self.forgetting.at(start.dt_s, tau);
            self.correlation_samples = (tau.max(BAND_CORRELATION_TIME_S) / start.dt_s).max(1.0);
            self.rls.update_forgetting(phi, y, lambda)
        } else {
            self.rls.update(phi, y)
        };
        (fx, !outlier)
    }

    /// Window bookkeeping and the identification update: whether it was updated, and
    /// `ambiguous` below the ambiguity gate, `low_excitation` where the band was too wide.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    fn recognise(
        &mut self,
        time_s: f64,
        slip: Option<f64>,
        mu: Option<f64>,
        flags: SampleFlags,
    ) -> (bool, SampleFlags) {
        const NOT: (bool, SampleFlags) = (false, SampleFlags::empty());
        match (slip, mu) {
            (Some(s), Some(m)) => self.window.push(time_s, s, m.abs()),
            _ => self.window.evict_before(time_s),
        }
        if let (Some(m), Some(_)) = (mu, slip) {
            self.seen_since_update = self.seen_since_update.max(m.abs());
        }
        let rules = self.params.plausibility_rules;
        if rules
            && self
                .identification
                .is_some_and(|id| self.seen_since_update > id.mu_max_hi + CONTRADICTION_MARGIN)
        {
            // Since it was made, the road has given more friction than it allows.
            self.identification = None;
        }
        let blocking = if rules {
            SampleFlags::NO_IDENTIFICATION
        } else {
            SampleFlags::SKIPPED | SampleFlags::MU_IMPLAUSIBLE | SampleFlags::LOW_SPEED
        };
        if flags.intersects(blocking)
            || slip.is_none_or(|s| s < self.params.min_slip)
            || mu.is_none()
        {
            return NOT;
        }
        let Some(fit) = self.window.fit() else {
            return NOT;
        };
        if self.params.require_full_window && !fit.full {
            return NOT;
        }
        if fit.confidence < self.params.min_confidence {
            return (false, SampleFlags::AMBIGUOUS);
        }
        let peak = self.peaks[fit.best_road];
        let excited = fit.max_slip >= self.params.continuous_min_excitation * peak.optimal_slip;
        let mu_max = if self.params.continuous_mu_max && excited {
            fit.scale * peak.mu_max
        } else {
            peak.mu_max
        };
        let fit_seen = self.window.max_mu().unwrap_or(0.0);
        let band = self
            .window
            .band(
                &self.peaks,
                self.correlation_samples,
                BAND_SIGMAS,
                BAND_NOISE_FLOOR * fit_seen.max(BAND_NOISE_FLOOR_MU),
            )
            .unwrap_or(MuMaxBand {
                lo: mu_max,
                hi: mu_max,
                widest_optimal_slip: peak.optimal_slip,
            })
            .holding(mu_max)
            .at_least(BAND_MIN_HALF_WIDTH);
        let limit = self.params.max_band_width;
        let widest = band.widest_optimal_slip.max(peak.optimal_slip);
        let every_peak_shown = fit.max_slip >= self.params.continuous_min_excitation * widest;
        if limit > 0.0 && !(band.width() <= limit && every_peak_shown) {
            return (false, SampleFlags::LOW_EXCITATION);
        }
        let band = if rules {
            band.at_least(BAND_SHAPE_FLOOR * mu_max)
        } else {
            band
        };
        self.seen_since_update = 0.0;
        self.identification = Some(Identification {
            road: fit.best_road,
            mu_max,
            optimal_slip: peak.optimal_slip,
            mu_max_table: peak.mu_max,
            confidence: fit.confidence,
            scale: fit.scale,
            scale_spread: fit.scale_spread,
            mu_max_lo: band.lo,
            mu_max_hi: band.hi,
        });
        (true, SampleFlags::empty())
    }
}
