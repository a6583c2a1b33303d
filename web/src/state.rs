//! The workbench's domain, apart from the components: where the log came from, the
//! parameters being edited, and the replay. Turning them into results is
//! [`crate::pool`]'s (in Web Workers) and the report crate's.
//!
//! Contract:
//! - [`parse_parameter`] is the gate for typed-in numbers: a value that fails it never
//!   reaches the core, and the last valid result stays on screen.

use std::sync::Arc;

use roadid_core::{Config, Log};
use roadid_io::{LogSummary, Origin, ParsedLog, Truth};
use roadid_report::{Analysis, LogAxes};
use roadid_sim::{simulate, SimOptions};

/// The scenario the workbench opens on.
pub const DEMO_SCENARIO: &str = "paper-joint-braking";

/// A loaded log and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedLog {
    pub source: String,
    pub log: Log,
    /// Its time and vehicle speed, shared with every analysis of the whole log.
    pub axes: LogAxes,
    /// Shared with every analysis of the whole log.
    pub truth: Arc<Truth>,
    /// For a file: each signal, where it came from, and the log channel it reads (if any);
    /// empty for a simulated log, whose signals are the simulator's own.
    pub signals: Vec<SignalRow>,
    /// The parsed file, kept to map it again when the engineer changes the mapping.
    pub parsed: Option<Arc<ParsedLog>>,
    pub summary: LogSummary,
    /// SHA-256 of the file's bytes, for the report; `None` for a simulated log.
    pub sha256: Option<String>,
    /// Where it was fetched from (`?log=`, a share link), to put in share links.
    pub url: Option<String>,
}

impl LoadedLog {
    /// One line for the page: length, rate, gaps, non-finite samples, channels.
    pub fn describe(&self) -> String {
        let s = &self.summary;
        let rate = if s.median_dt_s > 0.0 {
            1.0 / s.median_dt_s
        } else {
            0.0
        };
        let mut parts = vec![
            format!("{} samples", s.samples),
            format!("{:.2} s", s.duration_s),
            format!("{rate:.0} Hz"),
            format!("{} irregular intervals", s.irregular_intervals),
        ];
        if s.non_finite_samples > 0 {
            let at = s.first_non_finite_line.map_or_else(
                || format!("sample {}", s.first_non_finite_sample.unwrap_or(0)),
                |l| format!("line {l}"),
            );
            parts.push(format!(
                "{} with NaN or inf (first at {at})",
                s.non_finite_samples
            ));
        }
        if !s.channels.is_empty() {
            parts.push(format!("{} channels", s.channels.len()));
        }
        format!("{} · {}", self.source, parts.join(" · "))
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct SignalRow {
    pub signal: String,
    pub origin: String,
    pub channel: Option<String>,
}

impl LoadedLog {
    /// This log as a sweep scores it: its name, log and truth.
    pub fn scored(&self) -> roadid_tune::ScoredLog<'_> {
        roadid_tune::ScoredLog {
            name: &self.source,
            log: &self.log,
            truth: &self.truth,
        }
    }
}

/// A simulator scenario, generated in the browser.
pub fn scenario_log(name: &str) -> Result<LoadedLog, String> {
    let scenario = roadid_sim::scenario(name).ok_or_else(|| format!("no scenario {name:?}"))?;
    let sim = simulate(&scenario, SimOptions::default());
    Ok(LoadedLog {
        source: format!("scenario {name}"),
        truth: Arc::new(sim.truth()),
        summary: roadid_io::summarise(&sim.log, Vec::new(), &[]),
        axes: LogAxes::of(&sim.log),
        log: sim.log,
        signals: Vec::new(),
        parsed: None,
        sha256: None,
        url: None,
    })
}

/// A CSV or MDF4 file the engineer opened, mapped with the configuration's `input`.
///
/// A configured channel this file does not have is passed over (its signal is guessed,
/// and the signal table says so): a mapping kept from another logger's files must not
/// keep this one from opening. Choosing a channel in the table is strict again.
pub fn file_log(name: &str, bytes: Vec<u8>, config: &Config) -> Result<LoadedLog, String> {
    let sha256 = roadid_report::html::sha256_hex(&bytes);
    let parsed = roadid_io::parse_log(bytes, name).map_err(|e| e.to_string())?;
    open_parsed(name, parsed, sha256, config)
}

/// A parsed file (from [`file_log`], or from a Web Worker) mapped as [`file_log`] maps it.
pub fn open_parsed(
    name: &str,
    parsed: ParsedLog,
    sha256: String,
    config: &Config,
) -> Result<LoadedLog, String> {
    let mut usable = config.clone();
    usable
        .input
        .channels
        .retain(|_, channel| parsed.table.channel(channel).is_some());
    map_file(name, Arc::new(parsed), Some(sha256), &usable)
}

/// Maps a parsed file (again) with `config.input`; `sha256` is the file's.
pub fn map_file(
    name: &str,
    parsed: Arc<ParsedLog>,
    sha256: Option<String>,
    config: &Config,
) -> Result<LoadedLog, String> {
    let loaded = roadid_io::log_from_table(&parsed.table, &parsed.lines, name, config)
        .map_err(|e| e.to_string())?;
    Ok(LoadedLog {
        source: name.to_string(),
        axes: LogAxes::of(&loaded.log),
        log: loaded.log,
        truth: Arc::new(loaded.truth),
        signals: loaded
            .signals
            .iter()
            .map(|s| SignalRow {
                signal: s.signal.to_string(),
                origin: s.origin.to_string(),
                channel: match &s.origin {
                    Origin::Measured { channel, .. } => Some(channel.clone()),
                    Origin::Derived(_) => None,
                },
            })
            .collect(),
        parsed: Some(parsed),
        summary: loaded.summary,
        sha256,
        url: None,
    })
}

/// The static report of `analysis`, as `roadid report` writes it for the same file.
pub fn report_html(
    log: &LoadedLog,
    analysis: &Analysis,
    config: &Config,
    now_unix_s: i64,
) -> String {
    let meta = roadid_report::html::LogMeta {
        file_name: log.source.clone(),
        sha256: log.sha256.clone(),
        summary: log.summary.clone(),
        signals: log
            .signals
            .iter()
            .map(|row| (row.signal.clone(), row.origin.clone()))
            .collect(),
    };
    let created = roadid_report::html::utc_timestamp(now_unix_s);
    roadid_report::html::render(analysis, config, &meta, &created)
}

/// `config` with `signal` read from `channel`, or guessed again for `None`.
pub fn with_channel(config: &Config, signal: &str, channel: Option<&str>) -> Config {
    let mut next = config.clone();
    match channel {
        Some(c) => next
            .input
            .channels
            .insert(signal.to_string(), c.to_string()),
        None => next.input.channels.remove(signal),
    };
    next
}

/// `config` with `change` applied, if the result is a valid configuration; otherwise the
/// core's own message (which names the field). The caller keeps the old one on error.
pub fn edit(config: &Config, change: impl FnOnce(&mut Config)) -> Result<Config, String> {
    let mut next = config.clone();
    change(&mut next);
    next.validate().map_err(|e| e.to_string())?;
    Ok(next)
}

/// The key the workbench keeps its configuration under in `localStorage`.
pub const STORAGE_KEY: &str = "roadid.config.v1";

/// A stored configuration, if it is still readable and valid (else the default is used:
/// a stale or hand-edited entry must not keep the page from opening).
pub fn stored_config(json: Option<&str>) -> Option<Config> {
    roadid_io::read_config(json?, "stored configuration").ok()
}

/// Named parameter sets live in `localStorage` under this prefix, one key each.
pub const SET_PREFIX: &str = "roadid.set.v1.";

/// The storage key of the set `name`, if the name is usable (not blank).
pub fn set_key(name: &str) -> Option<String> {
    let name = name.trim();
    (!name.is_empty()).then(|| format!("{SET_PREFIX}{name}"))
}

/// The set's name behind a storage key, if it is one.
pub fn set_name(key: &str) -> Option<&str> {
    key.strip_prefix(SET_PREFIX)
}

/// An undo/redo history of configurations: every applied one is recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    past: Vec<Config>,
    future: Vec<Config>,
}

impl History {
    /// `current` is being replaced by a new configuration (not by undo or redo).
    pub fn record(&mut self, current: Config) {
        self.past.push(current);
        self.future.clear();
    }

    /// The configuration before `current`, if any; `current` becomes redoable.
    pub fn undo(&mut self, current: Config) -> Option<Config> {
        let previous = self.past.pop()?;
        self.future.push(current);
        Some(previous)
    }

    /// The configuration undone last, if any; `current` becomes undoable again.
    pub fn redo(&mut self, current: Config) -> Option<Config> {
        let next = self.future.pop()?;
        self.past.push(current);
        Some(next)
    }

    pub fn can_undo(&self) -> bool {
        !self.past.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.future.is_empty()
    }
}

/// The narrowest time range the plot zooms to \[s\].
pub const MIN_SPAN_S: f64 = 0.01;

/// `view` zoomed by `factor` (below 1 zooms in) about the time `at`, within `full`.
pub fn zoom(view: (f64, f64), full: (f64, f64), at: f64, factor: f64) -> (f64, f64) {
    let full_span = full.1 - full.0;
    let span = ((view.1 - view.0) * factor).clamp(MIN_SPAN_S.min(full_span), full_span);
    let share = if view.1 > view.0 {
        ((at - view.0) / (view.1 - view.0)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let start = at - share * span;
    clamp_view((start, start + span), full)
}

/// `view` moved by `by_s` seconds, within `full`.
pub fn pan(view: (f64, f64), full: (f64, f64), by_s: f64) -> (f64, f64) {
    clamp_view((view.0 + by_s, view.1 + by_s), full)
}

/// Keeps the span and slides the range inside `full`.
fn clamp_view(view: (f64, f64), full: (f64, f64)) -> (f64, f64) {
    let span = (view.1 - view.0).min(full.1 - full.0);
    let start = view.0.clamp(full.0, full.1 - span);
    (start, start + span)
}

/// Reads a typed-in parameter; `range` is the inclusive valid range.
pub fn parse_parameter(label: &str, text: &str, range: (f64, f64)) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{label}: {text:?} is not a number"))?;
    if value.is_finite() && value >= range.0 && value <= range.1 {
        Ok(value)
    } else {
        Err(format!(
            "{label}: {value} is outside [{}, {}]",
            range.0, range.1
        ))
    }
}

/// A replay: the streaming estimator fed the loaded log a few samples at a time, as in the
/// car, its results growing. Replayed to the end it equals [`roadid_report::analyse`] (the core's
/// streaming and batch APIs agree, and a test checks it here too).
pub struct Replay {
    log: Arc<LoadedLog>,
    estimator: roadid_core::Estimator,
    builder: roadid_report::AnalysisBuilder,
    next: usize,
}

impl Replay {
    pub fn new(log: Arc<LoadedLog>, config: &Config) -> Result<Self, String> {
        Ok(Self {
            estimator: roadid_core::Estimator::new(config).map_err(|e| e.to_string())?,
            builder: roadid_report::AnalysisBuilder::new(config),
            log,
            next: 0,
        })
    }

    /// Feeds the samples up to log time `until_s`, at most `max_samples` of them; true
    /// once the whole log is in.
    pub fn advance(&mut self, until_s: f64, max_samples: usize) -> bool {
        let log = &self.log.log;
        let end = self.next.saturating_add(max_samples).min(log.len());
        while self.next < end && log.time_s[self.next] <= until_s {
            if let Some(sample) = log.sample(self.next) {
                let estimates = self.estimator.push(&sample);
                self.builder.push(log, self.next, &estimates);
            }
            self.next += 1;
        }
        self.done()
    }

    pub fn done(&self) -> bool {
        self.next >= self.log.log.len()
    }

    /// The log's first time: a replay's clock starts there.
    pub fn start_s(&self) -> f64 {
        self.log.log.time_s.first().copied().unwrap_or(0.0)
    }

    pub fn snapshot(&self) -> Analysis {
        self.builder
            .snapshot(&self.log.truth, self.estimator.skipped())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_are_gated() {
        assert_eq!(parse_parameter("λ", " 0.97 ", (0.0, 1.0)), Ok(0.97));
        assert!(parse_parameter("λ", "1.5", (0.0, 1.0))
            .unwrap_err()
            .contains("outside"));
        assert!(parse_parameter("λ", "abc", (0.0, 1.0))
            .unwrap_err()
            .contains("not a number"));
        assert!(parse_parameter("λ", "NaN", (0.0, 1.0)).is_err());
    }

    #[test]
    fn demo_identifies_each_road_of_the_joint_braking() {
        let log = scenario_log(DEMO_SCENARIO).unwrap();
        let analysis = roadid_report::analyse(&log.log, &log.truth, &Config::default()).unwrap();
        let s = analysis.summary(roadid_core::Wheel::FrontLeft);
        assert_eq!(s.final_road.as_deref(), Some("snow"));
    }

    #[test]
    fn a_file_is_mapped_again_when_a_channel_is_chosen() {
        let csv = b"time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr,speed2 [km/h]\n\
                    0,10,0,33,33,33,33,0,0,0,0,72\n0.001,10,0,33,33,33,33,0,0,0,0,72\n";
        let config = Config::default();
        let loaded = file_log("m.csv", csv.to_vec(), &config).unwrap();
        assert_eq!(loaded.log.vehicle_speed_m_s[0], 10.0);
        let hash = roadid_report::html::sha256_hex(csv);
        assert_eq!(loaded.sha256.as_deref(), Some(hash.as_str()));
        let vx = &loaded.signals[1];
        assert_eq!(
            (vx.signal.as_str(), vx.channel.as_deref()),
            ("vx", Some("vx"))
        );
        let chosen = with_channel(&config, "vx", Some("speed2"));
        let again = map_file(
            "m.csv",
            loaded.parsed.clone().unwrap(),
            loaded.sha256.clone(),
            &chosen,
        )
        .unwrap();
        assert_eq!(again.sha256, loaded.sha256, "the file is the same file");
        assert_eq!(again.log.vehicle_speed_m_s[0], 20.0, "72 km/h");
        assert!(again.signals[1].origin.contains("(configured)"));
        assert_eq!(
            again.describe(),
            "m.csv · 2 samples · 0.00 s · 1000 Hz · 0 irregular intervals · 12 channels"
        );
        let back = with_channel(&chosen, "vx", None);
        assert!(back.input.channels.is_empty());
    }

    #[test]
    fn edits_are_validated_by_the_core() {
        let config = Config::default();
        let next = edit(&config, |c| c.roads[0].c1 = 0.1).unwrap();
        assert_eq!(next.roads[0].c1, 0.1);
        let err = edit(&config, |c| c.roads[0].c1 = -1.0).unwrap_err();
        assert!(err.contains("roads[0]") && err.contains("c1"), "{err}");
        let err = edit(&config, |c| c.roads.clear()).unwrap_err();
        assert!(err.contains("empty"), "{err}");
    }

    #[test]
    fn stored_configurations_round_trip_and_bad_ones_are_ignored() {
        let mut config = Config::default();
        config.roads[2].name = "gravel".into();
        let json = roadid_io::write_config(&config);
        assert_eq!(stored_config(Some(&json)), Some(config));
        assert_eq!(stored_config(Some("{not json")), None);
        assert_eq!(
            stored_config(Some(&json.replace("0.95", "1.5"))),
            None,
            "invalid λ"
        );
        assert_eq!(stored_config(None), None);
    }

    #[test]
    fn undo_and_redo_walk_the_history() {
        let (a, b, c) = (Config::default(), Config::paper(), {
            let mut c = Config::default();
            c.estimator.window_s = 0.5;
            c
        });
        let mut h = History::default();
        assert!(!h.can_undo() && h.undo(a.clone()).is_none());
        h.record(a.clone()); // a → b
        h.record(b.clone()); // b → c
        assert_eq!(h.undo(c.clone()), Some(b.clone()));
        assert_eq!(h.undo(b.clone()), Some(a.clone()));
        assert!(!h.can_undo());
        assert_eq!(h.redo(a.clone()), Some(b.clone()));
        h.record(b.clone()); // a new edit drops what was redoable
        assert!(!h.can_redo());
    }

    #[test]
    fn zoom_keeps_the_time_under_the_mouse_and_stays_inside() {
        let full = (0.0, 10.0);
        // Zoom in 2× about t = 2.5 in the full view: 2.5 stays a quarter of the way across.
        assert_eq!(zoom(full, full, 2.5, 0.5), (1.25, 6.25));
        // Zooming out never leaves the log; never narrower than MIN_SPAN_S.
        assert_eq!(zoom((1.25, 6.25), full, 2.5, 10.0), full);
        let tiny = zoom(full, full, 5.0, 1e-9);
        assert!((tiny.1 - tiny.0 - MIN_SPAN_S).abs() < 1e-12);
        // Pan slides but keeps the span; at the end it stops.
        assert_eq!(pan((1.0, 3.0), full, 2.0), (3.0, 5.0));
        assert_eq!(pan((7.0, 9.0), full, 5.0), (8.0, 10.0));
        assert_eq!(pan((1.0, 3.0), full, -5.0), (0.0, 2.0));
    }

    #[test]
    fn a_mapping_for_channels_this_file_lacks_does_not_block_it() {
        let csv = b"time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr\n\
                    0,10,0,33,33,33,33,0,0,0,0\n0.001,10,0,33,33,33,33,0,0,0,0\n";
        let config = with_channel(&Config::default(), "vx", Some("VehSpd"));
        let loaded = file_log("other.csv", csv.to_vec(), &config).unwrap();
        assert_eq!(loaded.signals[1].origin, "measured: vx [no unit] (guessed)");
    }

    #[test]
    fn set_names_and_keys() {
        assert_eq!(
            set_key("  winter tyres "),
            Some("roadid.set.v1.winter tyres".into())
        );
        assert_eq!(set_key("   "), None);
        assert_eq!(set_name("roadid.set.v1.winter tyres"), Some("winter tyres"));
        assert_eq!(set_name(STORAGE_KEY), None);
    }

    #[test]
    fn a_replay_to_the_end_is_the_batch_result() {
        let log = Arc::new(scenario_log("snow-braking").unwrap());
        let config = Config::default();
        let mut replay = Replay::new(log.clone(), &config).unwrap();
        let start = replay.start_s();
        // In steps of 0.25 s of log time, as a 10× replay ticking every 25 ms would.
        let mut until = start;
        let mut steps = 0;
        while !replay.advance(until, usize::MAX) {
            until += 0.25;
            steps += 1;
            let partial = replay.snapshot();
            assert!(partial.time_s.last().is_none_or(|&t| t <= until));
        }
        assert!(steps > 4);
        let (streamed, batch) = (
            replay.snapshot(),
            roadid_report::analyse(&log.log, &log.truth, &config).unwrap(),
        );
        // Bit for bit (NaN marks "none" and is not equal to itself under ==).
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&streamed.time_s), bits(&batch.time_s));
        assert_eq!(
            bits(&streamed.vehicle_speed_m_s),
            bits(&batch.vehicle_speed_m_s)
        );
        for (a, b) in streamed.wheels.iter().zip(&batch.wheels) {
            for (x, y) in a.columns().into_iter().zip(b.columns()) {
                assert_eq!(bits(x), bits(y));
            }
        }
        assert_eq!(streamed.truth.road, batch.truth.road);
        assert_eq!(streamed.skipped, batch.skipped);
    }

    #[test]
    fn bad_file_is_a_message() {
        assert!(
            file_log("x.csv", b"time,vx,ax\n0,1,0\n".to_vec(), &Config::default())
                .unwrap_err()
                .contains("omega_fl")
        );
    }
}
