//! The static report: safe to open from anywhere, complete, small, and its configuration
//! read back exactly.

use roadid_core::{Config, Log, Road};
use roadid_report::html::{config_from_report, embedded_json, render, LogMeta};

#[path = "../../core/benches/common/mod.rs"]
#[allow(dead_code)]
mod common;

fn meta(log: &Log) -> LogMeta {
    LogMeta {
        file_name: "winter <test> & \"log\".csv".into(),
        sha256: Some("ab".repeat(32)),
        summary: roadid_io::summarise(log, vec!["omega_fl".into()], &[]),
        signals: vec![("vx".into(), "channel \"v<x>\" (guessed)".into())],
    }
}

fn hostile_config() -> Config {
    let mut config = Config::default();
    config
        .roads
        .push(Road::new("<script>alert(1)</script>", 0.7, 20.0, 0.2));
    config.estimator.window_s = 0.3;
    config
}

/// The joint-braking run under [`hostile_config`], and its report.
fn hostile_report() -> (Log, Config, roadid_report::Analysis, String) {
    let scenario = roadid_sim::scenario("paper-joint-braking").unwrap();
    let sim = roadid_sim::simulate(&scenario, roadid_sim::SimOptions::default());
    let config = hostile_config();
    let analysis = roadid_report::analyse(&sim.log, &sim.truth(), &config).unwrap();
    let html = render(&analysis, &config, &meta(&sim.log), "2026-12-12T10:00:00Z");
    (sim.log, config, analysis, html)
}

#[test]
fn names_from_a_log_or_a_table_are_text_never_markup() {
    let (_, _, _, html) = hostile_report();
    // The only script element is the JSON data block; no road or file name became markup.
    assert_eq!(html.matches("<script").count(), 1);
    assert!(html.contains("<script type=\"application/json\" id=\"roadid-report\">"));
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));
    assert!(html.contains("winter &lt;test&gt; &amp; &quot;log&quot;.csv"));
    assert!(!html.contains("<test>"));
    // It loads nothing and says so.
    assert!(html.contains("content=\"default-src 'none'; style-src 'unsafe-inline'\""));
    for attribute in [" src=", " href=", "url(", "@import"] {
        assert!(!html.contains(attribute), "{attribute}");
    }
    // Inside the JSON, '<' is escaped, so the data block cannot be closed early.
    let json = embedded_json(&html).unwrap();
    assert!(!json.contains('<'));
    let value: serde_json::Value = serde_json::from_str(json).unwrap();
    assert_eq!(value["roads"][6]["name"], "<script>alert(1)</script>");
    assert_eq!(value["log"]["file"], "winter <test> & \"log\".csv");
}

#[test]
fn the_report_holds_what_an_engineer_shares() {
    let (log, config, analysis, html) = hostile_report();
    // Five figures (all wheels, then each), every table, version and time.
    assert_eq!(html.matches("<figure><svg").count(), 5);
    for id in [
        "wheels",
        "time-per-road",
        "segments",
        "flagged",
        "log-meta",
        "signals",
        "roads",
        "estimator",
        "vehicle",
        "input",
    ] {
        assert!(html.contains(&format!("<table id=\"{id}\">")), "{id}");
    }
    assert!(html.contains(concat!("roadid ", env!("CARGO_PKG_VERSION"))));
    assert!(html.contains("created 2026-12-12T10:00:00Z"));
    // The summary agrees with the analysis it came from, wheel by wheel.
    let value: serde_json::Value = serde_json::from_str(embedded_json(&html).unwrap()).unwrap();
    for (w, wheel) in roadid_core::Wheel::ALL.iter().enumerate() {
        let s = analysis.summary(*wheel);
        let j = &value["wheels"][w];
        assert_eq!(j["wheel"], wheel.code());
        assert_eq!(j["final_road"].as_str(), s.final_road.as_deref());
        assert_eq!(j["switches"].as_u64(), Some(s.road_switches as u64));
        assert_eq!(j["final_mu_max"].as_f64(), s.final_mu_max);
        assert_eq!(j["torque_timing"].as_f64(), s.torque_timing);
    }
    assert_eq!(value["log"]["samples"].as_u64(), Some(log.len() as u64));
    // The flagged samples, per wheel, as the metrics count them (the joint braking run has
    // some on every wheel: low excitation where its slip controller eases off).
    for wheel in roadid_core::Wheel::ALL {
        let flagged = &analysis.metrics(wheel).flagged;
        assert!(!flagged.is_empty(), "{wheel:?}");
        let row = format!(
            "<th scope=\"row\">{}</th><td>{}</td>",
            wheel.code().to_uppercase(),
            roadid_report::format::flagged(flagged)
        );
        assert!(html.contains(&row), "{row}");
    }
    // Each wheel's segments, in time order, as `roadid_report::segments` gives them.
    for wheel in roadid_core::Wheel::ALL {
        let segments = roadid_report::segments(&analysis.wheels[wheel.index()], &analysis.time_s);
        let cells = segments[1].cells(&analysis.roads);
        let row = format!(
            "<th scope=\"row\">{}</th><td>{}</td><td>{}</td><td>{}</td>",
            wheel.code().to_uppercase(),
            cells[0],
            cells[1],
            cells[2]
        );
        assert!(html.contains(&row), "{row}");
    }
    // The configuration comes back exactly.
    assert_eq!(config_from_report(&html, "r.html"), Ok(config));
}

#[test]
fn a_damaged_or_foreign_report_is_refused_with_a_reason() {
    let err = config_from_report("<!DOCTYPE html><p>hello</p>", "page.html")
        .unwrap_err()
        .to_string();
    assert!(err.contains("page.html: not a roadid report"), "{err}");
    let damaged = "<script type=\"application/json\" id=\"roadid-report\">{\"config\": 3</script>";
    assert!(config_from_report(damaged, "r.html")
        .unwrap_err()
        .to_string()
        .contains("damaged"));
    let wrong = "<script type=\"application/json\" id=\"roadid-report\">{\"config\": {\"estimator\": {\"window_s\": -1}}}</script>";
    let err = config_from_report(wrong, "r.html").unwrap_err().to_string();
    assert!(err.starts_with("r.html (embedded configuration)"), "{err}");
}

#[test]
fn a_ten_minute_1_khz_report_stays_under_two_megabytes() {
    let log = common::synthetic_log(600.0, 1000.0);
    // The paper's method identifies this log throughout: the most there is to draw.
    let config = Config::paper();
    let analysis = roadid_report::analyse(&log, &roadid_io::Truth::default(), &config).unwrap();
    let html = render(&analysis, &config, &meta(&log), "2026-12-12T10:00:00Z");
    assert!(html.len() < 2_000_000, "{} bytes", html.len());
    // Not empty either: five figures with their decimated series.
    assert!(html.len() > 200_000, "{} bytes", html.len());
}

#[test]
fn a_gallery_lists_reports_and_links_them_into_the_workbench() {
    let (_, _, analysis, report) = hostile_report();
    let entries = [
        roadid_report::html::GalleryEntry {
            file_name: "winter week 50.html",
            html: &report,
        },
        roadid_report::html::GalleryEntry {
            file_name: "notes<1>.html",
            html: "<p>hello</p>",
        },
    ];
    let page = roadid_report::html::gallery(&entries, "../");
    assert!(page.contains("<a href=\"winter%20week%2050.html\">winter week 50.html</a>"));
    assert!(page.contains(
        "<a href=\"../?config=reports/winter%20week%2050.html\">open in the workbench</a>"
    ));
    assert!(
        page.contains("winter &lt;test&gt; &amp; &quot;log&quot;.csv"),
        "the log, escaped"
    );
    let last = analysis
        .summary(roadid_core::Wheel::FrontLeft)
        .final_road
        .unwrap();
    assert!(page.contains(&format!("FL {last}")));
    assert!(page.contains("notes&lt;1&gt;.html</a></th><td>not a roadid report"));
    assert!(!page.contains("<script"));
}

/// Issue 21: the torque timing the run decided, per wheel, in the report's wheel table
/// and its data, as one wheel's own run finds it. At 100 Hz the simulator's ABS torque
/// acts over the interval before its sample (α = 1, `docs/method.md`); the paper's method
/// has none.
#[test]
fn the_report_tells_the_torque_timing_each_wheel_decided() {
    let scenario = roadid_sim::scenario("paper-braking").unwrap();
    let options = roadid_sim::SimOptions {
        rate_hz: 100.0,
        ..Default::default()
    };
    let sim = roadid_sim::simulate(&scenario, options);
    let config = Config::default();
    let analysis = roadid_report::analyse(&sim.log, &sim.truth(), &config).unwrap();
    let html = render(&analysis, &config, &meta(&sim.log), "2026-12-21T10:00:00Z");
    assert!(html.contains("<th scope=\"col\">torque timing</th>"));
    for wheel in roadid_core::Wheel::ALL {
        let alpha = analysis.summary(wheel).torque_timing.expect("decided");
        assert!((0.9..=1.0).contains(&alpha), "{wheel:?}: {alpha}");
        let (alone, _) = roadid_report::analyse_wheel(&sim.log, &config, wheel).unwrap();
        assert_eq!(alone.torque_timing, Some(alpha), "{wheel:?}");
    }
    let paper = roadid_core::Config::paper();
    let analysis = roadid_report::analyse(&sim.log, &sim.truth(), &paper).unwrap();
    assert!(roadid_core::Wheel::ALL
        .iter()
        .all(|&w| analysis.summary(w).torque_timing.is_none()));
}
