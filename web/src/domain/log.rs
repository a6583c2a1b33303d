//! The log the workbench works on: where it came from, how its file was mapped onto the
//! estimator's signals, and what the plausibility screen found.
//!
//! Contract:
//! - A simulator scenario is generated here ([`scenario_log`]); a file is parsed (in a
//!   Web Worker, or by [`file_log`]) and mapped with the configuration's `input`
//!   ([`open_parsed`]). The parsed file is kept, so that choosing another channel maps it
//!   again ([`map_file`]) without reading it again.
//! - A configured channel the file does not have is passed over when a file is opened (the
//!   signal is guessed, and the signal table says so); a channel chosen in the table is
//!   strict.

use std::sync::Arc;

use roadid_core::{Config, Log};
use roadid_io::{LogError, LogSummary, Origin, ParsedLog, SignalOrigin, Table, Truth};
use roadid_report::{Analysis, LogAxes};
use roadid_sim::{simulate, SimOptions};

use crate::error::WebError;

/// The scenario the workbench opens on.
pub const DEMO_SCENARIO: &str = "paper-joint-braking";

/// A loaded log and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedLog {
    pub source: String,
    pub log: Log,
    /// Its time and vehicle speed, shared with every analysis of the whole log.
    pub axes: LogAxes,
    /// Shared with every analysis of the whole log: the marks' when the engineer marked
    /// some ([`crate::domain::truth`]), else its own.
    pub truth: Arc<Truth>,
    /// Its own truth (its columns', the simulator's), to go back to without marks.
    pub own_truth: Arc<Truth>,
    /// For a file: each signal, where it came from, and the log channel it reads (if any);
    /// empty for a simulated log, whose signals are the simulator's own.
    pub signals: Vec<SignalRow>,
    /// The same, as the log reader gave them (for the report).
    pub origins: Vec<SignalOrigin>,
    /// The parsed file, kept to map it again when the engineer changes the mapping; not
    /// kept for a file read only in its mapped channels (it is read again instead: its
    /// decoded channels would double what the page holds of it).
    pub parsed: Option<Arc<ParsedLog>>,
    pub summary: LogSummary,
    /// SHA-256 of the file's bytes, for the report; `None` for a simulated log.
    pub sha256: Option<String>,
    /// Where it was fetched from (`?log=`, a share link), to put in share links.
    pub url: Option<String>,
    /// The file the engineer opened, kept to read another of its channels (a big file is
    /// read only in the channels its mapping uses).
    pub file: Option<web_sys::File>,
    /// A scenario's channels as the simulator writes them (brake pressures, engine torque,
    /// the truth), to plot; `None` for a file.
    pub simulated: Option<Arc<Table>>,
}

impl LoadedLog {
    /// One line for the page: length, rate, gaps, non-finite samples, channels (and how
    /// many were read, where a big file was read only in its mapped ones).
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
        match (s.channels.len(), s.unread_channels) {
            (0, _) => {}
            (all, 0) => parts.push(format!("{all} channels")),
            (all, unread) => parts.push(format!("{all} channels, {} read", all - unread)),
        }
        format!("{} · {}", self.source, parts.join(" · "))
    }
}

/// One row of the signal table: the estimator's signal, where it came from, and the
/// channel it reads (none for a derived signal).
#[derive(Debug, Clone, PartialEq)]
pub struct SignalRow {
    pub signal: String,
    pub origin: String,
    pub channel: Option<String>,
}

impl SignalRow {
    pub fn of(s: &SignalOrigin) -> SignalRow {
        SignalRow {
            signal: s.signal.to_string(),
            origin: s.origin.to_string(),
            channel: match &s.origin {
                Origin::Measured { channel, .. } | Origin::Fused { channel, .. } => {
                    Some(channel.clone())
                }
                Origin::Derived(_) => None,
            },
        }
    }
}

impl LoadedLog {
    /// The channels of its file, or of its simulation: what the channel panels plot
    /// beside the estimator's signals. `None` for a file read only in its mapped channels.
    pub fn channel_table(&self) -> Option<&Table> {
        (self.parsed.as_ref().map(|p| &p.table)).or(self.simulated.as_deref())
    }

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
pub fn scenario_log(name: &str) -> Result<LoadedLog, WebError> {
    let scenario =
        roadid_sim::scenario(name).ok_or_else(|| WebError::NoScenario(name.to_string()))?;
    let sim = simulate(&scenario, SimOptions::default());
    let truth = Arc::new(sim.truth());
    Ok(LoadedLog {
        source: format!("scenario {name}"),
        own_truth: truth.clone(),
        truth,
        summary: roadid_io::summarise(&sim.log, Vec::new(), &[]),
        axes: LogAxes::of(&sim.log),
        simulated: Some(Arc::new(sim.to_table())),
        log: sim.log,
        signals: Vec::new(),
        origins: Vec::new(),
        parsed: None,
        sha256: None,
        url: None,
        file: None,
    })
}

/// A CSV or MDF4 file the engineer opened, mapped with the configuration's `input`.
///
/// A configured channel this file does not have is passed over (its signal is guessed,
/// and the signal table says so): a mapping kept from another logger's files must not
/// keep this one from opening. Choosing a channel in the table is strict again.
pub fn file_log(
    name: &str,
    bytes: Vec<u8>,
    dbcs: &[DbcFile],
    config: &Config,
) -> Result<LoadedLog, WebError> {
    let (parsed, sha256) = parse_file(name, bytes, dbcs)?;
    open_parsed(name, parsed, sha256, config)
}

/// A DBC file the engineer gave the page: kept while the page is open, it decodes the
/// raw CAN frames of the MDF4 logs opened after it (or with it).
#[derive(Debug, Clone, PartialEq)]
pub struct DbcFile {
    pub name: String,
    pub bytes: Vec<u8>,
}

impl DbcFile {
    /// Whether a file of this name is a DBC (by its extension).
    pub fn is_dbc(name: &str) -> bool {
        name.rsplit_once('.')
            .is_some_and(|(_, ext)| ext.eq_ignore_ascii_case("dbc"))
    }
}

/// `dbcs` with `file` added, replacing one of the same name.
pub fn with_dbc(dbcs: &[DbcFile], file: DbcFile) -> Vec<DbcFile> {
    let mut out: Vec<DbcFile> = dbcs
        .iter()
        .filter(|d| d.name != file.name)
        .cloned()
        .collect();
    out.push(file);
    out
}

/// A file's bytes parsed (CSV or MDF; raw bus frames decoded with `dbcs`) and hashed
/// (SHA-256, for the report): what a Web Worker or the page's main thread hands to
/// [`open_parsed`].
pub fn parse_file(
    name: &str,
    bytes: Vec<u8>,
    dbcs: &[DbcFile],
) -> Result<(ParsedLog, String), LogError> {
    let databases = databases(dbcs)?;
    let sha256 = roadid_report::html::sha256_hex(&bytes);
    Ok((roadid_io::parse_log(bytes, name, &databases)?, sha256))
}

/// Files at least this big are read, in a Web Worker, only in the channels their mapping
/// uses, where they are plain MDF4 ([`roadid_io::parse_selected`]); smaller ones whole, so
/// that choosing another channel needs no new read.
pub const READ_CHANNELS_FROM_BYTES: u64 = 64 << 20;

/// A file read through `source` (a `File` in a worker) as [`roadid_io::parse_selected`]
/// reads it with `config`'s mapping, `whole_below` its threshold, and hashed piece by
/// piece; a smaller file is read once and parsed as [`parse_file`] parses it.
pub fn parse_source(
    name: &str,
    source: &dyn roadid_io::Source,
    dbcs: &[DbcFile],
    config: &Config,
    whole_below: u64,
) -> Result<(ParsedLog, String), LogError> {
    let unreadable = |e: roadid_io::SourceError| LogError::Mdf {
        file: name.to_string(),
        message: e.to_string(),
    };
    if source.size() < whole_below {
        roadid_io::check_size(source.size(), name)?;
        let bytes = source
            .read_at(0, source.size() as usize)
            .map_err(unreadable)?;
        return parse_file(name, bytes, dbcs);
    }
    let databases = databases(dbcs)?;
    let parsed = roadid_io::parse_selected(source, name, config, &databases, whole_below)?;
    let sha256 = roadid_report::html::sha256_hex_of(source).map_err(unreadable)?;
    Ok((parsed, sha256))
}

fn databases(dbcs: &[DbcFile]) -> Result<Vec<roadid_io::Database>, LogError> {
    Ok(dbcs
        .iter()
        .map(|d| roadid_io::Database::parse(&d.bytes, &d.name))
        .collect::<Result<Vec<_>, _>>()?)
}

/// A parsed file (from [`file_log`], or from a Web Worker) mapped as [`file_log`] maps it.
pub fn open_parsed(
    name: &str,
    parsed: ParsedLog,
    sha256: String,
    config: &Config,
) -> Result<LoadedLog, WebError> {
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
) -> Result<LoadedLog, WebError> {
    let loaded = roadid_io::log_from_table(&parsed.table, &parsed.lines, name, config)?;
    let truth = Arc::new(loaded.truth);
    Ok(LoadedLog {
        source: name.to_string(),
        axes: LogAxes::of(&loaded.log),
        log: loaded.log,
        own_truth: truth.clone(),
        truth,
        signals: loaded.signals.iter().map(SignalRow::of).collect(),
        origins: loaded.signals,
        parsed: parsed.table.unread.is_empty().then_some(parsed),
        summary: loaded.summary,
        sha256,
        url: None,
        file: None,
        simulated: None,
    })
}

/// The static report of `analysis`, as `roadid report` writes it for the same file.
pub fn report_html(
    log: &LoadedLog,
    analysis: &Analysis,
    config: &Config,
    now_unix_s: i64,
) -> String {
    let meta = roadid_report::html::LogMeta::new(
        &log.source,
        log.sha256.clone(),
        log.summary.clone(),
        &log.origins,
    );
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

#[cfg(test)]
mod tests {
    use super::*;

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
        let loaded = file_log("m.csv", csv.to_vec(), &[], &config).unwrap();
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
    fn a_mapping_for_channels_this_file_lacks_does_not_block_it() {
        let csv = b"time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr\n\
                    0,10,0,33,33,33,33,0,0,0,0\n0.001,10,0,33,33,33,33,0,0,0,0\n";
        let config = with_channel(&Config::default(), "vx", Some("VehSpd"));
        let loaded = file_log("other.csv", csv.to_vec(), &[], &config).unwrap();
        assert_eq!(loaded.signals[1].origin, "measured: vx [no unit] (guessed)");
    }

    #[test]
    fn bad_file_is_a_message() {
        assert!(file_log(
            "x.csv",
            b"time,vx,ax\n0,1,0\n".to_vec(),
            &[],
            &Config::default()
        )
        .unwrap_err()
        .to_string()
        .contains("omega_fl"));
    }
}
