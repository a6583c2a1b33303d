//! The channel panels: any of the log's channels, its estimator inputs or the identified
//! series, plotted on the identification's time axis, and the measurement cursors'
//! table.
//!
//! Contract:
//! - A channel is named by a key: `file:NAME` a numeric channel of the log's file (or of
//!   the simulator's table for a scenario), `input:SIGNAL` what the estimator read for
//!   that signal (measured, derived or fused: the signal table says which), `result:NAME_W`
//!   an identified series of wheel `W` (`slip`, `mu`, `mu_max`, `mu_max_lo`, `mu_max_hi`,
//!   `mu_sliding`, `confidence`). [`available`] lists the log's, [`ChannelIndex::values`]
//!   resolves one (borrowing its values where they are kept), [`channel_name`] is a key's
//!   name without its kind; a key the log does not have resolves to none (a layout kept from another
//!   log shows what it can).
//! - [`Layout`] is the panels: each a list of keys and an optional y range. It is kept in
//!   `localStorage` as JSON ([`Layout::to_json`], [`Layout::from_json`]: unreadable text
//!   is no layout).
//! - [`cursor_rows`]: for each shown channel, its value at cursor A and at B, B − A, and
//!   its statistics between them ([`roadid_report::measure`]).

use std::sync::Arc;

use roadid_core::Wheel;
use roadid_io::Table;
use roadid_report::measure::{value_at, Stats};
use roadid_report::{Analysis, WheelSeries};
use serde::{Deserialize, Serialize};

use crate::domain::log::LoadedLog;

/// The identified series a `result:` key names, with their units.
const RESULTS: [(&str, &str); 7] = [
    ("slip", ""),
    ("mu", ""),
    ("mu_max", ""),
    ("mu_max_lo", ""),
    ("mu_max_hi", ""),
    ("mu_sliding", ""),
    ("confidence", ""),
];

/// The estimator's inputs an `input:` key names, with their units.
const INPUTS: [(&str, &str); 10] = [
    ("vx", "m/s"),
    ("ax", "m/s²"),
    ("omega_fl", "rad/s"),
    ("omega_fr", "rad/s"),
    ("omega_rl", "rad/s"),
    ("omega_rr", "rad/s"),
    ("torque_fl", "N·m"),
    ("torque_fr", "N·m"),
    ("torque_rl", "N·m"),
    ("torque_rr", "N·m"),
];

/// One channel the engineer can plot.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelInfo {
    pub key: String,
    /// What the list and the plot call it.
    pub label: String,
    pub unit: String,
}

/// Where a log's channels are: its file's (or the simulator's) table, its estimator log
/// and the identification on show.
pub struct ChannelIndex<'a> {
    pub log: &'a LoadedLog,
    pub analysis: Option<&'a Arc<Analysis>>,
}

/// A key's channel name, its kind left off: `brake_pressure_fl` of `file:brake_pressure_fl`.
pub fn channel_name(key: &str) -> &str {
    key.split_once(':').map_or(key, |(_, name)| name)
}

fn series<'a>(s: &'a WheelSeries, name: &str) -> Option<&'a [f64]> {
    let column = match name {
        "slip" => &s.slip,
        "mu" => &s.mu,
        "mu_max" => &s.mu_max,
        "mu_max_lo" => &s.mu_max_lo,
        "mu_max_hi" => &s.mu_max_hi,
        "mu_sliding" => &s.mu_sliding,
        "confidence" => &s.confidence,
        _ => return None,
    };
    Some(column)
}

fn input<'a>(log: &'a roadid_core::Log, signal: &str) -> Option<&'a [f64]> {
    let wheel = |prefix: &str| Wheel::from_code(signal.strip_prefix(prefix)?);
    let column = match signal {
        "vx" => &log.vehicle_speed_m_s,
        "ax" => &log.longitudinal_accel_m_s2,
        _ => match (wheel("omega_"), wheel("torque_")) {
            (Some(w), _) => &log.wheel_speed_rad_s[w.index()],
            (_, Some(w)) => &log.wheel_torque_nm[w.index()],
            _ => return None,
        },
    };
    Some(column)
}

impl<'a> ChannelIndex<'a> {
    fn table(&self) -> Option<&'a Table> {
        self.log.channel_table()
    }

    /// The values of the channel `key` on the log's time axis, and its unit.
    pub fn values(&self, key: &str) -> Option<(&'a [f64], &'a str)> {
        let (kind, name) = key.split_once(':')?;
        let n = self.log.log.len();
        let found = match kind {
            "file" => {
                let channel = self.table()?.channel(name)?;
                Some((channel.numbers()?, channel.unit.as_str()))
            }
            "input" => {
                let unit = INPUTS.iter().find(|(s, _)| *s == name)?.1;
                Some((input(&self.log.log, name)?, unit))
            }
            "result" => {
                let (series_name, code) = name.rsplit_once('_')?;
                let wheel = Wheel::from_code(code)?;
                let a: &'a Analysis = self.analysis?;
                let s = a.wheels.get(wheel.index())?;
                Some((series(s, series_name)?, ""))
            }
            _ => None,
        };
        // A channel of another length than the log's time axis cannot be drawn on it.
        found.filter(|(v, _)| v.len() == n)
    }
}

/// Every channel of `log` that can be plotted, in the order: the estimator's inputs, the
/// identified series per wheel, the file's numeric channels.
pub fn available(log: &LoadedLog) -> Vec<ChannelInfo> {
    let mut out: Vec<ChannelInfo> = INPUTS
        .iter()
        .map(|(s, unit)| ChannelInfo {
            key: format!("input:{s}"),
            label: format!("{s} (estimator input)"),
            unit: unit.to_string(),
        })
        .collect();
    for wheel in Wheel::ALL {
        out.extend(RESULTS.iter().map(|(name, unit)| ChannelInfo {
            key: format!("result:{name}_{}", wheel.code()),
            label: format!("{name}_{} (identified)", wheel.code()),
            unit: unit.to_string(),
        }));
    }
    let n = log.log.len();
    if let Some(table) = log.channel_table() {
        out.extend(
            (table.channels.iter())
                .filter(|c| c.numbers().is_some_and(|v| v.len() == n))
                .map(|c| ChannelInfo {
                    key: format!("file:{}", c.name),
                    label: c.name.clone(),
                    unit: c.unit.clone(),
                }),
        );
    }
    out
}

/// The channels whose label or unit holds every word of `query` (any case).
pub fn search<'a>(channels: &'a [ChannelInfo], query: &str) -> Vec<&'a ChannelInfo> {
    let words: Vec<String> = query.split_whitespace().map(str::to_lowercase).collect();
    channels
        .iter()
        .filter(|c| {
            let text = format!("{} {}", c.label, c.unit).to_lowercase();
            words.iter().all(|w| text.contains(w.as_str()))
        })
        .collect()
}

/// One panel of the layout.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PanelSpec {
    pub keys: Vec<String>,
    /// The y range the engineer set; `None`: from the visible samples.
    pub y: Option<(f64, f64)>,
}

/// The channel panels, top to bottom.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Layout {
    pub panels: Vec<PanelSpec>,
}

/// The most panels a layout holds, and the most channels a panel does.
pub const MAX_PANELS: usize = 8;
pub const MAX_PER_PANEL: usize = 6;

impl Layout {
    /// `key` added to panel `panel`, or to a new panel at the bottom with `None` (or when
    /// that panel is full); unchanged when it is there already or no panel is left.
    pub fn with_channel(&self, key: &str, panel: Option<usize>) -> Layout {
        let mut next = self.clone();
        match panel.filter(|&p| p < next.panels.len()) {
            Some(p) if next.panels[p].keys.iter().any(|k| k == key) => {}
            Some(p) if next.panels[p].keys.len() < MAX_PER_PANEL => {
                next.panels[p].keys.push(key.to_string())
            }
            _ if next.panels.len() < MAX_PANELS => next.panels.push(PanelSpec {
                keys: vec![key.to_string()],
                y: None,
            }),
            _ => {}
        }
        next
    }

    /// `key` taken out of panel `panel`; a panel left empty goes too.
    pub fn without_channel(&self, panel: usize, key: &str) -> Layout {
        let mut next = self.clone();
        if let Some(p) = next.panels.get_mut(panel) {
            p.keys.retain(|k| k != key);
        }
        next.panels.retain(|p| !p.keys.is_empty());
        next
    }

    /// Panel `panel` with the y range `y` (`None`: automatic); a range that is not
    /// increasing and finite is refused (`None` returned).
    pub fn with_y(&self, panel: usize, y: Option<(f64, f64)>) -> Option<Layout> {
        if y.is_some_and(|(lo, hi)| !(lo.is_finite() && hi.is_finite() && lo < hi)) {
            return None;
        }
        let mut next = self.clone();
        next.panels.get_mut(panel)?.y = y;
        Some(next)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// The layout in `text`; `None` for text that is not one.
    pub fn from_json(text: &str) -> Option<Layout> {
        let layout: Layout = serde_json::from_str(text).ok()?;
        let fits = layout.panels.len() <= MAX_PANELS
            && layout.panels.iter().all(|p| p.keys.len() <= MAX_PER_PANEL);
        fits.then_some(layout)
    }
}

/// One row of the cursors' table.
#[derive(Debug, Clone, PartialEq)]
pub struct CursorRow {
    pub label: String,
    pub unit: String,
    pub at_a: Option<f64>,
    pub at_b: Option<f64>,
    pub stats: Option<Stats>,
}

impl CursorRow {
    /// B − A, where both have a value.
    pub fn delta(&self) -> Option<f64> {
        Some(self.at_b? - self.at_a?)
    }
}

/// The cursors' table for the channels of `layout`, in its order (each once).
pub fn cursor_rows(
    index: &ChannelIndex<'_>,
    layout: &Layout,
    a: Option<f64>,
    b: Option<f64>,
) -> Vec<CursorRow> {
    let time = &index.log.log.time_s;
    let mut seen: Vec<&str> = Vec::new();
    let mut rows = Vec::new();
    for key in layout.panels.iter().flat_map(|p| &p.keys) {
        if seen.contains(&key.as_str()) {
            continue;
        }
        seen.push(key);
        let Some((values, unit)) = index.values(key) else {
            continue;
        };
        let at = |c: Option<f64>| c.and_then(|t| value_at(time, values, t));
        rows.push(CursorRow {
            label: channel_name(key).to_string(),
            unit: unit.to_string(),
            at_a: at(a),
            at_b: at(b),
            stats: a
                .zip(b)
                .and_then(|(a, b)| Stats::between(time, values, a, b)),
        });
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::log::scenario_log;

    #[test]
    fn a_scenarios_channels_are_listed_found_and_resolved() {
        let log = scenario_log("paper-joint-braking").unwrap();
        let all = available(&log);
        // The simulator's brake pressure and engine torque, beside the inputs and results.
        let found = search(&all, "BRAKE_pressure fl");
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(
            (found[0].key.as_str(), found[0].unit.as_str()),
            ("file:brake_pressure_fl", "bar")
        );
        assert!(all.iter().any(|c| c.key == "input:vx"));
        assert!(all.iter().any(|c| c.key == "result:mu_max_rr"));
        let index = ChannelIndex {
            log: &log,
            analysis: None,
        };
        let (vx, unit) = index.values("input:vx").unwrap();
        assert_eq!((vx, unit), (&log.log.vehicle_speed_m_s[..], "m/s"));
        let (torque, _) = index.values("input:torque_rl").unwrap();
        assert_eq!(torque, &log.log.wheel_torque_nm[2][..]);
        // No analysis yet: no result; an unknown key: none.
        assert!(index.values("result:mu_fl").is_none());
        assert!(index.values("file:no such channel").is_none());
        assert!(index.values("nonsense").is_none());
    }

    #[test]
    fn the_cursor_table_gives_values_deltas_and_statistics() {
        let log = scenario_log("snow-braking").unwrap();
        let config = roadid_core::Config::default();
        let analysis = Arc::new(roadid_report::analyse(&log.log, &log.truth, &config).unwrap());
        let index = ChannelIndex {
            log: &log,
            analysis: Some(&analysis),
        };
        let layout = Layout::default()
            .with_channel("input:vx", None)
            .with_channel("result:slip_fl", Some(0))
            .with_channel("input:vx", Some(0));
        assert_eq!(layout.panels.len(), 1);
        let t = &log.log.time_s;
        let (a, b) = (t[1000], t[3000]);
        let rows = cursor_rows(&index, &layout, Some(a), Some(b));
        assert_eq!(rows.len(), 2);
        let vx = &log.log.vehicle_speed_m_s;
        assert_eq!(
            (rows[0].at_a, rows[0].at_b),
            (Some(vx[1000]), Some(vx[3000]))
        );
        assert_eq!(rows[0].delta(), Some(vx[3000] - vx[1000]));
        // The statistics by a plain pass over samples 1000..=3000.
        let part = &vx[1000..=3000];
        let mean = part.iter().sum::<f64>() / part.len() as f64;
        let s = rows[0].stats.unwrap();
        assert_eq!(s.samples, part.len());
        assert!((s.mean - mean).abs() < 1e-9 * mean.abs());
        assert_eq!(s.max, part.iter().copied().fold(f64::MIN, f64::max));
        assert_eq!(rows[1].label, "slip_fl");
        // One cursor: values at A, no statistics.
        let one = cursor_rows(&index, &layout, Some(a), None);
        assert!(one[0].at_a.is_some() && one[0].stats.is_none() && one[0].delta().is_none());
    }

    #[test]
    fn a_layout_keeps_its_limits_and_reads_back() {
        let mut layout = Layout::default();
        for k in 0..(MAX_PER_PANEL + 2) {
            let last = layout.panels.len().saturating_sub(1);
            layout = layout.with_channel(&format!("file:c{k}"), Some(last));
        }
        // The first call makes panel 0; the seventh goes to a new one, the eighth with it.
        assert_eq!(layout.panels[0].keys.len(), MAX_PER_PANEL);
        assert_eq!(layout.panels.len(), 2);
        let back = Layout::from_json(&layout.to_json()).unwrap();
        assert_eq!(back, layout);
        assert!(Layout::from_json("{\"panels\": 3}").is_none());
        let ranged = layout.with_y(1, Some((0.0, 2.0))).unwrap();
        assert_eq!(ranged.panels[1].y, Some((0.0, 2.0)));
        assert!(layout.with_y(1, Some((2.0, 2.0))).is_none());
        assert!(layout.with_y(1, Some((0.0, f64::NAN))).is_none());
        let fewer = ranged
            .without_channel(1, "file:c6")
            .without_channel(1, "file:c7");
        assert_eq!(fewer.panels.len(), 1);
    }
}
