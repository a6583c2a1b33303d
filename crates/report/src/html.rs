//! The static report: one self-contained HTML file that anyone can open, from `file://` or
//! any static host, with no server.
//!
//! Contract:
//! - [`render`] is pure: the same analysis, configuration, log metadata and creation time
//!   give the same bytes. The CLI (`roadid report`) and the workbench ("Export report")
//!   both call it, so their reports differ only in what they are given.
//! - It holds: the log's metadata (file name, SHA-256, length, rate, channels, where each
//!   signal came from), the identification per wheel with its metrics, the plots (the
//!   app's own plotting code on plotters' SVG backend, decimated to pixel columns with
//!   minimum and maximum kept, so no peak is lost), the whole configuration with the
//!   derived μmax and s_op, roadid's version and the creation time.
//! - The configuration and the results summary are embedded as JSON in
//!   `<script type="application/json" id="roadid-report">`: data, never run. [`summary`]
//!   is that JSON (without the creation time, so two reports of the same log and
//!   configuration hold the same JSON); [`config_from_report`] reads the configuration
//!   back, so the workbench can re-open a report.
//! - [`gallery`] indexes a folder of reports, so `reports/` beside a hosted workbench is a
//!   gallery whose entries open in the workbench with `?config=`.
//! - Safe to share: every text from a log or a configuration is HTML-escaped (and `<` is
//!   `\u003c` inside the JSON); the file has no script, loads nothing, and says so to the
//!   browser with a Content-Security-Policy of `default-src 'none'`.

use roadid_core::bounds::{bounds_of, name_of, Shown};
use roadid_core::{Config, Wheel};
use roadid_io::{LogSummary, SignalOrigin};
use serde_json::{json, Value};

use crate::analysis::Analysis;
use crate::format::{fixed as fmt, flagged, percent};
use crate::plot::{identification_svg, Plotted};

/// Appends formatted text to a `String` (which cannot fail, unlike `write!`).
macro_rules! put {
    ($out:expr, $($arg:tt)*) => { $out.push_str(&format!($($arg)*)) };
}

/// [`put!`] and a line end.
macro_rules! putln {
    ($out:expr, $($arg:tt)*) => {{ put!($out, $($arg)*); $out.push('\n') }};
}

/// The `id` of the embedded JSON.
pub const JSON_ID: &str = "roadid-report";

/// What the report says about the log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMeta {
    pub file_name: String,
    /// SHA-256 of the file's bytes, in hex; `None` for a log generated in the workbench.
    pub sha256: Option<String>,
    pub summary: LogSummary,
    /// (signal, where it came from), in the estimator's signal order.
    pub signals: Vec<(String, String)>,
}

impl LogMeta {
    /// The report's view of a log read from `file_name` (its name, not its place on a
    /// machine): the CLI's `roadid report` and the workbench's export say the same.
    pub fn new(
        file_name: &str,
        sha256: Option<String>,
        summary: LogSummary,
        signals: &[SignalOrigin],
    ) -> Self {
        LogMeta {
            file_name: file_name.to_string(),
            sha256,
            summary,
            signals: signals
                .iter()
                .map(|s| (s.signal.to_string(), s.origin.to_string()))
                .collect(),
        }
    }
}

/// SHA-256 of `bytes` in lower-case hex, as `sha256sum` prints it.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    hex(&sha2::Sha256::digest(bytes))
}

/// [`sha256_hex`] of a file read piece by piece (8 MB at a time), not held whole.
pub fn sha256_hex_of(source: &dyn roadid_io::Source) -> Result<String, roadid_io::SourceError> {
    use sha2::Digest;
    const PIECE: u64 = 8 << 20;
    let mut hasher = sha2::Sha256::new();
    let mut at = 0;
    while at < source.size() {
        let n = PIECE.min(source.size() - at);
        hasher.update(source.read_at(at, n as usize)?);
        at += n;
    }
    Ok(hex(&hasher.finalize()))
}

fn hex(digest: &[u8]) -> String {
    digest.iter().fold(String::with_capacity(64), |mut s, b| {
        put!(s, "{b:02x}");
        s
    })
}

/// Text made safe for HTML content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

fn rate_hz(summary: &LogSummary) -> f64 {
    if summary.median_dt_s > 0.0 {
        1.0 / summary.median_dt_s
    } else {
        0.0
    }
}

/// The embedded JSON: log metadata, configuration, road table and per-wheel results.
pub fn summary(analysis: &Analysis, config: &Config, log: &LogMeta) -> Value {
    let s = &log.summary;
    let roads: Vec<Value> = config
        .roads
        .iter()
        .map(|r| {
            let p = r.peak();
            json!({"name": r.name, "c1": r.c1, "c2": r.c2, "c3": r.c3,
                   "mu_max": number(p.mu_max), "s_op": number(p.optimal_slip)})
        })
        .collect();
    let wheels: Vec<Value> = Wheel::ALL
        .iter()
        .map(|&w| {
            let sum = analysis.summary(w);
            let m = analysis.metrics(w);
            let truth = m.truth.as_ref().map(|t| {
                json!({
                    "correct_road_share": t.correct_road_share.map(number),
                    "mu_max_error_median": t.mu_max_error_median.map(number),
                    "mu_max_error_p95": t.mu_max_error_p95.map(number),
                    "false_switches": t.false_switches,
                    "changes": t.changes.iter().map(|c| json!({
                        "time_s": number(c.time_s), "road": c.road,
                        "latency_s": c.latency_s.map(number)})).collect::<Vec<_>>(),
                })
            });
            json!({
                "wheel": w.code(),
                "final_road": sum.final_road,
                "final_mu_max": sum.final_mu_max.map(number),
                "final_s_op": sum.final_optimal_slip.map(number),
                "identified_share": number(m.identified_share),
                "switches": m.switches,
                "time_per_road_s": m.time_per_road_s.iter()
                    .map(|(road, t)| json!({"road": road, "seconds": number(*t)}))
                    .collect::<Vec<_>>(),
                "skipped_samples": analysis.skipped[w.index()],
                "torque_timing": sum.torque_timing.map(number),
                "truth": truth,
            })
        })
        .collect();
    json!({
        "roadid_version": env!("CARGO_PKG_VERSION"),
        "log": {
            "file": log.file_name,
            "sha256": log.sha256,
            "samples": s.samples,
            "duration_s": number(s.duration_s),
            "rate_hz": number(rate_hz(s)),
            "irregular_intervals": s.irregular_intervals,
            "non_finite_samples": s.non_finite_samples,
            "warnings": s.warnings(),
            "channels": s.channels,
            "signals": log.signals.iter().map(|(signal, origin)|
                json!({"signal": signal, "origin": origin})).collect::<Vec<_>>(),
        },
        "config": serde_json::to_value(config).unwrap_or(Value::Null),
        "roads": roads,
        "wheels": wheels,
    })
}

fn row(out: &mut String, cells: &[String]) {
    out.push_str("<tr>");
    for (i, c) in cells.iter().enumerate() {
        let tag = if i == 0 { "th scope=\"row\"" } else { "td" };
        let close = if i == 0 { "th" } else { "td" };
        put!(out, "<{tag}>{c}</{close}>");
    }
    out.push_str("</tr>\n");
}

fn table(out: &mut String, id: &str, caption: &str, head: &[&str], rows: &[Vec<String>]) {
    put!(
        out,
        "<table id=\"{id}\"><caption>{}</caption>\n<thead><tr>",
        escape(caption)
    );
    for h in head {
        put!(out, "<th scope=\"col\">{}</th>", escape(h));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        row(out, r);
    }
    out.push_str("</tbody></table>\n");
}

/// Rows of a configuration section, from its JSON: each setting by the name the page gives
/// it ([`roadid_core::bounds::name_of`]), its value as a person writes it (six significant
/// digits, its unit, on/off) and its key in the parameter file. Nested objects (the input's
/// driveline, brakes, limits) are flattened into dotted keys.
fn section_rows(section: &str, value: &Value) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    setting_rows(section, "", value, &mut rows);
    rows
}

fn setting_rows(section: &str, prefix: &str, value: &Value, rows: &mut Vec<Vec<String>>) {
    let Some(fields) = value.as_object() else {
        return;
    };
    for (k, v) in fields {
        let key = format!("{prefix}{k}");
        match v {
            Value::Object(map) if k == "channels" || k == "units" => {
                let name = if k == "channels" {
                    "channel mapping"
                } else {
                    "units of the log's channels"
                };
                rows.push(vec![
                    name.into(),
                    escape(&mapping_text(map)),
                    format!("<code>{key}</code>"),
                ]);
            }
            Value::Object(_) => setting_rows(section, &format!("{key}."), v, rows),
            _ => rows.push(vec![
                escape(name_of(section, &key).unwrap_or(&key)),
                escape(&setting_text(section, &key, v)),
                format!("<code>{}</code>", escape(&key)),
            ]),
        }
    }
}

/// `signal ← channel, …`, or that the names are the defaults.
fn mapping_text(map: &serde_json::Map<String, Value>) -> String {
    if map.is_empty() {
        return "– (the default names)".into();
    }
    let pair = |(k, v): (&String, &Value)| {
        format!("{k} ← {}", v.as_str().map_or(v.to_string(), str::to_string))
    };
    map.iter().map(pair).collect::<Vec<_>>().join(", ")
}

/// A setting's value as a person reads it: numbers at six significant digits with their
/// unit, switches on or off.
fn setting_text(section: &str, key: &str, value: &Value) -> String {
    let unit = bounds_of(section, key).map_or("", |b| b.unit);
    let number = |v: &Value| {
        v.as_f64()
            .map_or_else(|| v.to_string(), |x| Shown(x).to_string())
    };
    let text = match value {
        Value::Bool(on) => return if *on { "on" } else { "off" }.into(),
        Value::String(s) => return s.clone(),
        Value::Number(_) => number(value),
        Value::Array(items) => items.iter().map(number).collect::<Vec<_>>().join(", "),
        other => other.to_string(),
    };
    if unit.is_empty() {
        text
    } else {
        format!("{text} {unit}")
    }
}

fn log_section(out: &mut String, log: &LogMeta) {
    let s = &log.summary;
    out.push_str("<section id=\"log\"><h2>Log</h2>\n");
    let rows = vec![
        vec!["file".into(), escape(&log.file_name)],
        vec![
            "SHA-256".into(),
            log.sha256
                .as_deref()
                .map_or("– (generated in the workbench)".into(), escape),
        ],
        vec!["samples".into(), s.samples.to_string()],
        vec!["duration".into(), format!("{:.3} s", s.duration_s)],
        vec!["rate".into(), format!("{:.1} Hz", rate_hz(s))],
        vec![
            "irregular intervals".into(),
            s.irregular_intervals.to_string(),
        ],
        vec![
            "samples with NaN or inf".into(),
            s.non_finite_samples.to_string(),
        ],
        vec!["channels".into(), escape(&s.channels.join(", "))],
    ];
    table(out, "log-meta", "The log", &["", ""], &rows);
    let warnings: Vec<Vec<String>> = s.warnings().iter().map(|w| vec![escape(w)]).collect();
    if !warnings.is_empty() {
        table(
            out,
            "log-warnings",
            "What the plausibility checks found (those samples are not used)",
            &["finding"],
            &warnings,
        );
    }
    let signals: Vec<Vec<String>> = log
        .signals
        .iter()
        .map(|(signal, origin)| vec![escape(signal), escape(origin)])
        .collect();
    if !signals.is_empty() {
        table(
            out,
            "signals",
            "Where each signal came from",
            &["signal", "origin"],
            &signals,
        );
    }
    out.push_str("</section>\n");
}

fn results_section(out: &mut String, analysis: &Analysis) {
    out.push_str("<section id=\"results\"><h2>Identification</h2>\n");
    let rows: Vec<Vec<String>> = Wheel::ALL
        .iter()
        .map(|&w| {
            let s = analysis.summary(w);
            let m = analysis.metrics(w);
            let t = m.truth.as_ref();
            vec![
                w.code().to_uppercase(),
                s.final_road
                    .as_deref()
                    .map_or("not identified".into(), escape),
                fmt(s.final_mu_max, 3),
                fmt(s.final_optimal_slip, 3),
                percent(Some(m.identified_share), 1),
                m.switches.to_string(),
                percent(t.and_then(|t| t.correct_road_share), 1),
                fmt(t.and_then(|t| t.mu_max_error_median), 3),
                fmt(t.and_then(|t| t.mu_max_error_p95), 3),
                t.and_then(|t| t.false_switches)
                    .map_or("–".into(), |n| n.to_string()),
                fmt(s.torque_timing, 2),
            ]
        })
        .collect();
    let head = [
        "wheel",
        "final road",
        "μmax",
        "s_op",
        "identified",
        "switches",
        "correct road",
        "|μmax error| median",
        "|μmax error| p95",
        "false switches",
        "torque timing",
    ];
    table(
        out,
        "wheels",
        "Per wheel, at the end of the log; figures against truth where the log has it",
        &head,
        &rows,
    );
    let time_rows: Vec<Vec<String>> = Wheel::ALL
        .iter()
        .map(|&w| {
            let m = analysis.metrics(w);
            let per_road = m
                .time_per_road_s
                .iter()
                .map(|(road, t)| format!("{} {t:.2} s", escape(road)))
                .collect::<Vec<_>>()
                .join(", ");
            vec![w.code().to_uppercase(), per_road]
        })
        .collect();
    table(
        out,
        "time-per-road",
        "Time recognised on each road",
        &["wheel", "roads"],
        &time_rows,
    );
    segments_table(out, analysis);
    let flag_rows: Vec<Vec<String>> = Wheel::ALL
        .iter()
        .map(|&w| {
            vec![
                w.code().to_uppercase(),
                flagged(&analysis.metrics(w).flagged),
            ]
        })
        .collect();
    table(
        out,
        "flagged",
        "Samples flagged as not to be trusted, by flag (docs/method.md, \"Knowing when it does not know\")",
        &["wheel", "flagged samples"],
        &flag_rows,
    );
    out.push_str("</section>\n");
}

/// Each wheel's road segments in time order (`roadid segments` prints the same, whole).
fn segments_table(out: &mut String, analysis: &Analysis) {
    use crate::segments::{segments, CELLS, SHOWN};
    let mut rows = Vec::new();
    for w in Wheel::ALL {
        let all = segments(&analysis.wheels[w.index()], &analysis.time_s);
        for s in all.iter().take(SHOWN) {
            let mut row = vec![w.code().to_uppercase()];
            row.extend(s.cells(&analysis.roads).iter().map(|c| escape(c)));
            rows.push(row);
        }
        if all.len() > SHOWN {
            let more = format!(
                "… {} more (roadid segments prints them all)",
                all.len() - SHOWN
            );
            rows.push(vec![w.code().to_uppercase(), more]);
        }
    }
    let mut head = vec!["wheel"];
    head.extend(CELLS);
    table(
        out,
        "segments",
        "Road segments: each run of one recognised road, in time order (μmax, band and s_op: medians)",
        &head,
        &rows,
    );
}

fn plots_section(out: &mut String, analysis: &Analysis) {
    out.push_str("<section id=\"plots\"><h2>Plots</h2>\n");
    let caption = |p: Plotted| match p {
        Plotted::One(w) => format!("Wheel {}", w.code().to_uppercase()),
        Plotted::AllFour => "All four wheels".to_string(),
    };
    // The four overlaid first, then each wheel.
    let figures = std::iter::once(Plotted::AllFour).chain(Wheel::ALL.map(Plotted::One));
    let figures = figures.map(|p| (p, caption(p)));
    for (wheel, caption) in figures {
        match identification_svg(analysis, wheel, (1000, 860)) {
            Ok(svg) => {
                putln!(
                    out,
                    "<figure>{svg}<figcaption>{}</figcaption></figure>",
                    escape(&caption)
                );
            }
            Err(e) => {
                putln!(
                    out,
                    "<p class=\"error\">{}: {}</p>",
                    escape(&caption),
                    escape(&e.to_string())
                );
            }
        }
    }
    out.push_str("</section>\n");
}

fn config_section(out: &mut String, config: &Config) {
    out.push_str("<section id=\"config\"><h2>Configuration</h2>\n");
    let roads: Vec<Vec<String>> = config
        .roads
        .iter()
        .map(|r| {
            let p = r.peak();
            vec![
                escape(&r.name),
                r.c1.to_string(),
                r.c2.to_string(),
                r.c3.to_string(),
                format!("{:.4}", p.mu_max),
                format!("{:.4}", p.optimal_slip),
            ]
        })
        .collect();
    table(
        out,
        "roads",
        "Road table (Burckhardt curves), with the derived μmax and s_op",
        &["road", "c1", "c2", "c3", "μmax", "s_op"],
        &roads,
    );
    let json = serde_json::to_value(config).unwrap_or(Value::Null);
    table(
        out,
        "estimator",
        "Estimator",
        &["parameter", "value", "key"],
        &section_rows("estimator", &json["estimator"]),
    );
    table(
        out,
        "vehicle",
        "Vehicle",
        &["parameter", "value", "key"],
        &section_rows("vehicle", &json["vehicle"]),
    );
    table(
        out,
        "input",
        "Input: channel mapping, units, driveline and brakes",
        &["parameter", "value", "key"],
        &section_rows("input", &json["input"]),
    );
    out.push_str("</section>\n");
}

const STYLE: &str = "body{font:14px/1.4 system-ui,sans-serif;margin:1.5rem auto;max-width:1040px;color:#1b1f24}\
h1{margin:0}header p{color:#555;margin:.2rem 0 1rem}table{border-collapse:collapse;margin:.5rem 0 1.2rem}\
caption{text-align:left;font-weight:600;padding:.2rem 0}th,td{border:1px solid #d0d7de;padding:.2rem .5rem;text-align:left}\
thead th{background:#f6f8fa}figure{margin:0 0 1.5rem}figure svg{max-width:100%;height:auto}figcaption{color:#555}";

/// The report as one HTML document; see the module docs.
pub fn render(analysis: &Analysis, config: &Config, log: &LogMeta, created_utc: &str) -> String {
    let mut out = String::with_capacity(1 << 20);
    let title = format!("roadid report · {}", log.file_name);
    put!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <meta name=\"generator\" content=\"roadid {version}\">\n<title>{title}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
         <header><h1>roadid report</h1><p>{file} · created {created} · roadid {version}</p></header>\n",
        version = env!("CARGO_PKG_VERSION"),
        title = escape(&title),
        file = escape(&log.file_name),
        created = escape(created_utc),
    );
    results_section(&mut out, analysis);
    plots_section(&mut out, analysis);
    log_section(&mut out, log);
    config_section(&mut out, config);
    let json = summary(analysis, config, log)
        .to_string()
        .replace('<', "\\u003c");
    put!(
        out,
        "<script type=\"application/json\" id=\"{JSON_ID}\">{json}</script>\n</body>\n</html>\n"
    );
    out
}

/// The embedded JSON of a report, as text.
pub fn embedded_json(html: &str) -> Option<&str> {
    let open = format!("<script type=\"application/json\" id=\"{JSON_ID}\">");
    let start = html.find(&open)? + open.len();
    let len = html[start..].find("</script>")?;
    Some(&html[start..start + len])
}

/// One report in a gallery: its file name and its HTML.
pub struct GalleryEntry<'a> {
    pub file_name: &'a str,
    pub html: &'a str,
}

/// A static index of reports (`reports/index.html` in a deployment): per report, the log,
/// the final road per wheel and roadid's version, with links to open the report and to
/// open its parameters in the workbench at `app` (`../` when the gallery sits in the app's
/// `reports/` folder). A file without a report's data is listed as such.
pub fn gallery(entries: &[GalleryEntry], app: &str) -> String {
    let mut rows = Vec::new();
    for e in entries {
        let value = embedded_json(e.html).and_then(|j| serde_json::from_str::<Value>(j).ok());
        let file = escape(e.file_name);
        let link = format!(
            "<a href=\"{}\">{file}</a>",
            escape(&percent_encode(e.file_name))
        );
        let Some(v) = value else {
            rows.push(vec![
                link,
                "not a roadid report".into(),
                String::new(),
                String::new(),
                String::new(),
            ]);
            continue;
        };
        let text = |x: &Value| escape(x.as_str().unwrap_or("–"));
        let finals = v["wheels"]
            .as_array()
            .map(|ws| {
                ws.iter()
                    .map(|w| {
                        format!(
                            "{} {}",
                            text(&w["wheel"]).to_uppercase(),
                            text(&w["final_road"])
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        let open = format!(
            "<a href=\"{}?config={}\">open in the workbench</a>",
            escape(app),
            escape(&percent_encode(&format!("reports/{}", e.file_name)))
        );
        rows.push(vec![
            link,
            text(&v["log"]["file"]),
            finals,
            text(&v["roadid_version"]),
            open,
        ]);
    }
    let mut out = String::new();
    put!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'\">\n\
         <title>roadid reports</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<header><h1>roadid reports</h1>\
         <p>{} reports</p></header>\n",
        entries.len()
    );
    table(
        &mut out,
        "gallery",
        "Reports in this folder",
        &["report", "log", "final road per wheel", "roadid", ""],
        &rows,
    );
    out.push_str("</body>\n</html>\n");
    out
}

/// A path made safe inside a URL: everything but unreserved characters and `/`
/// percent-encoded.
fn percent_encode(path: &str) -> String {
    path.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                (b as char).to_string()
            }
            _ => format!("%{b:02X}"),
        })
        .collect()
}

/// Whether a file is HTML (by name or content): a report, whose configuration
/// [`config_from_report`] reads.
pub fn is_report(name: &str, text: &str) -> bool {
    name.to_ascii_lowercase().ends_with(".html")
        || text
            .trim_start_matches('\u{feff}')
            .trim_start()
            .to_ascii_lowercase()
            .starts_with("<!doctype html")
}

/// The configuration a report was made with, validated; `source` names the file in errors.
pub fn config_from_report(html: &str, source: &str) -> Result<Config, ReportDataError> {
    let source_name = || source.to_string();
    let json = embedded_json(html).ok_or_else(|| ReportDataError::NotAReport {
        source_name: source_name(),
    })?;
    let value: Value = serde_json::from_str(json).map_err(|e| ReportDataError::Damaged {
        source_name: source_name(),
        message: e.to_string(),
    })?;
    let config = value
        .get("config")
        .ok_or_else(|| ReportDataError::NoConfiguration {
            source_name: source_name(),
        })?;
    let embedded = format!("{source} (embedded configuration)");
    Ok(roadid_io::read_config(&config.to_string(), &embedded)?)
}

/// Why a report's configuration could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportDataError {
    #[error("{source_name}: not a roadid report (no embedded {JSON_ID} data)")]
    NotAReport { source_name: String },
    #[error("{source_name}: the report's data is damaged: {message}")]
    Damaged {
        source_name: String,
        message: String,
    },
    #[error("{source_name}: the report's data has no configuration")]
    NoConfiguration { source_name: String },
    #[error(transparent)]
    Config(#[from] roadid_io::ConfigFileError),
}

/// A parameter set from any file an engineer opens: a roadid report (the configuration it
/// was made with), or JSON, DCM or CDFX onto `current` ([`roadid_exchange::import_onto`]).
/// The CLI's `--config` and the workbench's import read through this one function.
pub fn read_parameter_file(
    current: &Config,
    name: &str,
    text: &str,
) -> Result<Config, ParameterFileError> {
    if is_report(name, text) {
        Ok(config_from_report(text, name)?)
    } else {
        Ok(roadid_exchange::import_onto(current, name, text)?)
    }
}

/// Why a parameter file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParameterFileError {
    #[error(transparent)]
    Report(#[from] ReportDataError),
    #[error(transparent)]
    Exchange(#[from] roadid_exchange::ExchangeError),
}

/// Today's date and time in UTC, `YYYY-MM-DDTHH:MM:SSZ`, from seconds since 1970.
pub fn utc_timestamp(unix_s: i64) -> String {
    let (days, secs) = (unix_s.div_euclid(86_400), unix_s.rem_euclid(86_400));
    // Howard Hinnant's days-to-civil algorithm.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// The case: the report said `forgetting_factor` and `0.9030699999999999`
    /// where the page says λ. Each setting is named as the page names it, at six
    /// significant digits with its unit, and keeps its key for the parameter file.
    #[wasm_bindgen_test(unsupported = test)]
    fn the_configuration_speaks_the_pages_words() {
        let mut config = Config::default();
        config.input.driveline.efficiency = 0.9030699999999999;
        let mut out = String::new();
        config_section(&mut out, &config);
        let row = |name: &str, value: &str, key: &str| {
            format!(
                "<tr><th scope=\"row\">{name}</th><td>{value}</td><td><code>{key}</code></td></tr>"
            )
        };
        for want in [
            row(
                "forgetting factor λ (per sample)",
                "0.95",
                "forgetting_factor",
            ),
            row("window T", "0.2 s", "window_s"),
            row("mass", "1230 kg", "mass_kg"),
            row(
                "identify from a full window only",
                "on",
                "require_full_window",
            ),
            row("driveline efficiency", "0.90307", "driveline.efficiency"),
            row(
                "gear ratios",
                "2.875, 1.568, 1, 0.697",
                "driveline.gear_ratios",
            ),
            row("channel mapping", "– (the default names)", "channels"),
        ] {
            assert!(
                out.contains(&want),
                "{want} not in the configuration section"
            );
        }
        assert!(!out.contains("0.9030699999999999"));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn timestamps_by_hand() {
        assert_eq!(utc_timestamp(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 12:34:56 UTC: 951 827 696 s (a leap day in a century leap year).
        assert_eq!(utc_timestamp(951_827_696), "2000-02-29T12:34:56Z");
        // 2026-12-12 00:00:00 UTC = 20 799 days.
        assert_eq!(utc_timestamp(20_799 * 86_400), "2026-12-12T00:00:00Z");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn sha256_of_a_known_text() {
        // FIPS 180-2's "abc" example.
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        // Read in pieces: FIPS 180-2's million "a"s, over a piece boundary when longer.
        let million = vec![b'a'; 1_000_000];
        assert_eq!(
            sha256_hex_of(&million).unwrap(),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"
        );
        let long = vec![7u8; (8 << 20) + 3];
        assert_eq!(sha256_hex_of(&long).unwrap(), sha256_hex(&long));
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn escaping() {
        assert_eq!(
            escape("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&#39;x&#39;) &amp; &quot;y&quot;&lt;/script&gt;"
        );
    }
}
