//! The `roadid` command's contract, run as a user runs it: names of commands, config
//! keys and result columns, and errors on stderr with exit status 2.

use std::path::PathBuf;
use std::process::{Command, Output};

fn roadid(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roadid"))
        .args(args)
        .output()
        .expect("the roadid binary runs")
}

fn stdout(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).expect("UTF-8 output")
}

fn stderr_of_failure(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(2));
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A scratch file under the target directory, unique per test.
fn scratch(name: &str, contents: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join(name);
    std::fs::write(&path, contents).expect("scratch file written");
    path
}

fn arg(path: &std::path::Path) -> &str {
    path.to_str().expect("UTF-8 path")
}

#[test]
fn config_default_holds_the_contract_keys_and_reads_back() {
    let json = stdout(&roadid(&["config", "default"]));
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    for key in [
        "mass_kg",
        "wheelbase_m",
        "cg_to_front_axle_m",
        "cg_to_rear_axle_m",
        "cg_height_m",
        "wheel_radius_m",
        "wheel_inertia_kg_m2",
        "rolling_resistance_coeff",
    ] {
        assert!(value["vehicle"][key].is_number(), "vehicle.{key}");
    }
    for key in ["forgetting_factor", "window_s", "min_slip"] {
        assert!(value["estimator"][key].is_number(), "estimator.{key}");
    }
    let roads = value["roads"].as_array().unwrap();
    assert_eq!(roads.len(), 6);
    for key in ["name", "c1", "c2", "c3"] {
        assert!(!roads[0][key].is_null(), "roads[].{key}");
    }
    // What `config default` prints is a valid --config.
    let file = scratch("default.json", &json);
    let csv = stdout(&roadid(&["roads", "--config", arg(&file)]));
    assert_eq!(csv.lines().count(), 7);
}

#[test]
fn config_paper_is_the_papers_method() {
    let value: serde_json::Value =
        serde_json::from_str(&stdout(&roadid(&["config", "paper"]))).unwrap();
    let e = &value["estimator"];
    assert_eq!(e["min_slip"], 0.01); // the paper's threshold (Section 5)
    assert_eq!(e["min_confidence"], 0.0);
    assert_eq!(e["continuous_mu_max"], false);
}

/// Table 2 of the paper, through the command: (name, μmax, s_op) to its printed figures.
#[test]
fn roads_reproduces_table_2() {
    let csv = stdout(&roadid(&["roads"]));
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("name,c1,c2,c3,mu_max,s_op"));
    let table_2 = [
        ("ice", 0.05, 0.031),
        ("snow", 0.19, 0.060),
        ("wet cobblestone", 0.38, 0.140),
        ("wet asphalt", 0.80, 0.131),
        ("dry cement", 1.09, 0.16),
        ("dry asphalt", 1.17, 0.17),
    ];
    for ((name, mu_max, s_op), line) in table_2.iter().zip(lines) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[0], *name);
        let got_mu: f64 = cells[4].parse().unwrap();
        let got_s: f64 = cells[5].parse().unwrap();
        assert!((got_mu - mu_max).abs() <= 0.005, "{name}: {got_mu}");
        assert!((got_s - s_op).abs() <= 0.0015, "{name}: {got_s}");
    }
}

#[test]
fn identify_writes_the_long_form_columns() {
    let log = scratch(
        "sim.csv",
        &stdout(&roadid(&["simulate", "snow-braking", "--rate", "200"])),
    );
    let csv = stdout(&roadid(&["identify", arg(&log)]));
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("time,wheel,slip,mu,fx,fz,road,mu_max,s_op"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let samples = std::fs::read_to_string(&log).unwrap().lines().count() - 1;
    assert_eq!(rows.len(), 4 * samples);
    let wheels: Vec<&str> = rows.iter().take(8).map(|r| r[1]).collect();
    assert_eq!(wheels, ["fl", "fr", "rl", "rr", "fl", "fr", "rl", "rr"]);
    // Nothing is identified at the first sample; the last says snow on every wheel.
    assert!(rows[0][6].is_empty() && rows[0][7].is_empty() && rows[0][8].is_empty());
    for row in &rows[rows.len() - 4..] {
        assert_eq!(row[6], "snow", "{row:?}");
        let mu_max: f64 = row[7].parse().unwrap();
        assert!((mu_max - 0.19).abs() < 0.02, "{mu_max}");
    }
}

#[test]
fn a_malformed_log_names_file_line_and_column() {
    let log = scratch(
        "bad.csv",
        "time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr\n\
         0,20,0,66,66,66,66,0,0,0,0\n\
         0.001,20,abc,66,66,66,66,0,0,0,0\n",
    );
    let err = stderr_of_failure(&roadid(&["identify", arg(&log)]));
    assert!(err.contains("bad.csv:3:3"), "{err}");
    assert!(err.contains("abc"), "{err}");
}

#[test]
fn a_missing_channel_is_named() {
    let log = scratch("short.csv", "time,vx,ax\n0,20,0\n");
    let err = stderr_of_failure(&roadid(&["identify", arg(&log)]));
    assert!(err.contains("omega_fl"), "{err}");
}

#[test]
fn config_errors_name_the_key() {
    let unknown = scratch("unknown.json", "{\"vehicle\": {}, \"bogus\": 1}");
    let err = stderr_of_failure(&roadid(&["roads", "--config", arg(&unknown)]));
    assert!(err.contains("unknown.json:1:"), "{err}");

    let json = stdout(&roadid(&["config", "default"]));
    let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
    value["estimator"]["forgetting_factor"] = 1.5.into();
    let bad = scratch("lambda.json", &value.to_string());
    let err = stderr_of_failure(&roadid(&["roads", "--config", arg(&bad)]));
    assert!(err.contains("forgetting_factor"), "{err}");
    assert!(err.contains("1.5"), "{err}");
}

#[test]
fn simulate_lists_its_scenarios_and_refuses_unknown_ones() {
    let list = stdout(&roadid(&["simulate", "--list"]));
    assert!(list.lines().any(|l| l.starts_with("paper-braking ")));
    // The imperfect-data scenarios too (issue 21).
    assert!(list.lines().any(|l| l.starts_with("locked-wheel-stop ")));
    let err = stderr_of_failure(&roadid(&["simulate", "no-such-scenario"]));
    assert!(err.contains("no-such-scenario"), "{err}");
}

/// `scripts/generate-assets.sh` wrote `assets/logs/NAME.csv` with
/// `roadid simulate NAME --rate 200 --seed 1`: the committed logs must still be exactly that.
#[test]
fn committed_demo_logs_are_what_the_simulator_writes() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/logs");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).expect("assets/logs exists") {
        let path = entry.unwrap().path();
        let Some(name) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        let committed = std::fs::read_to_string(&path).unwrap();
        let fresh = stdout(&roadid(&["simulate", name, "--rate", "200", "--seed", "1"]));
        assert!(committed == fresh, "{name}: run scripts/generate-assets.sh");
        checked += 1;
    }
    assert!(checked >= 2, "{checked} demo logs");
}

#[test]
fn identify_and_inspect_read_mdf4_too() {
    let fixture =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mdf/braking.mf4");
    let report = stdout(&roadid(&["inspect", arg(&fixture)]));
    assert!(
        report.contains("omega_fl,measured: WhlSpdFL [rpm] (guessed)"),
        "{report}"
    );
    assert!(report.contains("samples,642"), "{report}");
    let csv = stdout(&roadid(&["identify", arg(&fixture)]));
    let last_fl = csv
        .lines()
        .rev()
        .find(|l| l.split(',').nth(1) == Some("fl"))
        .unwrap();
    assert_eq!(last_fl.split(',').nth(6), Some("dry cement"), "{last_fl}");
}

#[test]
fn config_export_and_import_round_trip_through_dcm_and_cdfx() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    // A configuration off the defaults, as an engineer's parameter set.
    let mut edited: serde_json::Value =
        serde_json::from_str(&stdout(&roadid(&["config", "default"]))).unwrap();
    edited["estimator"]["window_s"] = 0.35.into();
    edited["roads"][5]["name"] = "Asphalt, trocken".into();
    let set = scratch("edited-set.json", &edited.to_string());
    let want = stdout(&roadid(&["config", "import", arg(&set)]));
    for format in ["dcm", "cdfx", "json"] {
        let out = dir.join(format!("edited-set.{format}"));
        stdout(&roadid(&[
            "config",
            "export",
            "--format",
            format,
            "--config",
            arg(&set),
            "--out",
            arg(&out),
        ]));
        assert_eq!(
            stdout(&roadid(&["config", "import", arg(&out)])),
            want,
            "{format}"
        );
        // Every --config takes the format too.
        let roads = stdout(&roadid(&["roads", "--config", arg(&out)]));
        assert!(roads.contains("Asphalt, trocken"), "{format}: {roads}");
    }
    let dcm = std::fs::read_to_string(dir.join("edited-set.dcm")).unwrap();
    assert!(dcm.contains("FESTWERT roadid_estimator_window_s\n   LANGNAME \"window (estimator)\"\n   EINHEIT_W \"s\"\n   WERT 0.35\nEND"));
    // A broken DCM file: the file, the line and what is wrong.
    let bad = scratch(
        "bad-set.dcm",
        "KONSERVIERUNG_FORMAT 2.0\nFESTWERT roadid_estimator_window_s\n   WERT 0,35\nEND\n",
    );
    let err = stderr_of_failure(&roadid(&["config", "import", arg(&bad)]));
    assert!(
        err.contains("bad-set.dcm:3: roadid_estimator_window_s: `0,35` is not a number"),
        "{err}"
    );
}

#[test]
fn report_writes_a_static_page_whose_configuration_reads_back() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let log = dir.join("report-joint.csv");
    simulate_joint_braking(&log);
    let mut edited: serde_json::Value =
        serde_json::from_str(&stdout(&roadid(&["config", "default"]))).unwrap();
    edited["estimator"]["window_s"] = 0.25.into();
    let set = scratch("report-set.json", &edited.to_string());
    let out = dir.join("report.html");
    let made = Command::new(env!("CARGO_BIN_EXE_roadid"))
        .args([
            "report",
            arg(&log),
            "--config",
            arg(&set),
            "--out",
            arg(&out),
        ])
        .env("SOURCE_DATE_EPOCH", "1797033600")
        .output()
        .unwrap();
    stdout(&made);
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.contains("created 2026-12-12T00:00:00Z"));
    // The file's own name and its SHA-256, as sha256sum prints it.
    let bytes = std::fs::read(&log).unwrap();
    assert!(html.contains(&roadid_report::html::sha256_hex(&bytes)));
    assert!(html.contains("roadid report · report-joint.csv"));
    // The embedded configuration is the one given.
    let back = stdout(&roadid(&["config", "import", arg(&out)]));
    assert_eq!(back, stdout(&roadid(&["config", "import", arg(&set)])));
    // A folder of reports becomes a gallery.
    let reports = dir.join("gallery-reports");
    std::fs::create_dir_all(&reports).unwrap();
    std::fs::copy(&out, reports.join("joint.html")).unwrap();
    stdout(&roadid(&["gallery", arg(&reports)]));
    let index = std::fs::read_to_string(reports.join("index.html")).unwrap();
    assert!(index.contains("<a href=\"../?config=reports/joint.html\">open in the workbench</a>"));
    assert!(index.contains("report-joint.csv"));
}

#[test]
fn sweep_scores_a_grid_and_splits_by_cell() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep-logs");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("joint.csv");
    simulate_joint_braking(&log);
    let grid = scratch(
        "sweep-grid.json",
        r#"{"forgetting_factor": [0.9, 0.95], "window_s": {"from": 0.1, "to": 0.3, "step": 0.1}}"#,
    );
    let all = stdout(&roadid(&[
        "sweep",
        "--logs",
        arg(&dir),
        "--grid",
        arg(&grid),
        "--objective",
        "wrong-road",
        "--jobs",
        "2",
    ]));
    let lines: Vec<&str> = all.lines().collect();
    assert_eq!(lines[0], "cell,log,forgetting_factor,window_s,min_slip,road_value,score,correct_road_share,mu_max_error_median,mu_max_error_p95,latency_s,false_switches_per_min");
    assert_eq!(
        lines.len(),
        1 + 6 * 2,
        "six cells, each one log and the mean"
    );
    assert!(
        lines[5].starts_with(&format!("2,{},0.9,0.3,", log.display())),
        "{}",
        lines[5]
    );
    // The cells one by one without headers, concatenated: the same rows.
    let split: String = (0..6)
        .map(|k| {
            stdout(&roadid(&[
                "sweep",
                "--logs",
                arg(&log),
                "--grid",
                arg(&grid),
                "--objective",
                "wrong-road",
                "--cell",
                &k.to_string(),
                "--no-header",
            ]))
        })
        .collect();
    assert_eq!(split, all.split_once('\n').unwrap().1);
    // A log without truth cannot be scored, and says so.
    let bare = scratch("sweep-bare.csv", "time,vx,ax,omega_fl,omega_fr,omega_rl,omega_rr,torque_fl,torque_fr,torque_rl,torque_rr\n0,10,0,33,33,33,33,0,0,0,0\n0.01,10,0,33,33,33,33,0,0,0,0\n");
    let err = stderr_of_failure(&roadid(&[
        "sweep",
        "--logs",
        arg(&bare),
        "--grid",
        arg(&grid),
    ]));
    assert!(err.contains("sweep-bare.csv: no truth"), "{err}");
}

/// The simulator's joint-braking run at 200 Hz, written to `log`.
fn simulate_joint_braking(log: &std::path::Path) {
    let args = [
        "simulate",
        "paper-joint-braking",
        "--rate",
        "200",
        "--out",
        arg(log),
    ];
    stdout(&roadid(&args));
}

/// Issue 24: one float32-max torque sample is a warning on stderr, the exit status stays
/// 0, that sample's row says why in `flags`, and the wheel is identified after it as
/// before.
#[test]
fn a_sentinel_sample_is_flagged_and_the_wheel_still_identified() {
    let clean = stdout(&roadid(&["simulate", "snow-braking", "--rate", "200"]));
    let mut lines: Vec<String> = clean.lines().map(str::to_string).collect();
    let column = lines[0]
        .split(',')
        .position(|h| h.trim().starts_with("torque_fl"))
        .expect("a torque_fl column");
    let mut cells: Vec<String> = lines[101].split(',').map(str::to_string).collect();
    let time = cells[0].clone();
    cells[column] = "3.4028235e38".into();
    lines[101] = cells.join(",");
    let log = scratch("sentinel.csv", &(lines.join("\n") + "\n"));
    let out = roadid(&["identify", arg(&log)]);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let csv = stdout(&out);
    assert!(
        err.contains("warning: torque_fl: 1 sentinel value(s)"),
        "{err}"
    );
    assert!(
        err.contains("wheel fl: flagged samples: 1 missing_input"),
        "{err}"
    );
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let flags = header.iter().position(|h| *h == "flags").unwrap();
    let row = csv
        .lines()
        .find(|l| l.starts_with(&format!("{time},fl,")))
        .unwrap();
    let row: Vec<&str> = row.split(',').collect();
    assert!(
        row[flags].split('|').any(|f| f == "missing_input"),
        "{row:?}"
    );
    let last = csv.lines().rev().find(|l| l.contains(",fl,")).unwrap();
    assert_eq!(last.split(',').nth(6), Some("snow"), "{last}");
}

/// Issue 21: the torque timing the log decided is told. The simulator's ABS sets its
/// pressure at each logged sample for the interval before it, so at 100 Hz its torque is
/// the interval's end (α = 1, `docs/method.md`); with the paper's method there is none.
#[test]
fn identify_tells_the_torque_timing_the_log_decided() {
    let log = scratch(
        "braking-100hz.csv",
        &stdout(&roadid(&["simulate", "paper-braking", "--rate", "100"])),
    );
    let err = String::from_utf8_lossy(&roadid(&["identify", arg(&log)]).stderr).into_owned();
    let line = err
        .lines()
        .find(|l| l.contains("torque timing"))
        .unwrap_or_else(|| panic!("no torque timing in {err}"));
    let alphas: Vec<f64> = ["fl", "fr", "rl", "rr"]
        .iter()
        .map(|w| {
            let at = line.find(&format!(" {w} ")).expect("each wheel") + 4;
            line[at..]
                .split(&[',', ' '][..])
                .next()
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect();
    assert!(alphas.iter().all(|a| (0.9..=1.0).contains(a)), "{line}");
    let paper = scratch("paper.json", &stdout(&roadid(&["config", "paper"])));
    let out = roadid(&["identify", arg(&log), "--config", arg(&paper)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("torque timing"));
}

/// Issue 24: a road name a spreadsheet would run as a formula is written as text.
#[test]
fn a_road_name_like_a_formula_is_written_as_text() {
    let json = stdout(&roadid(&["config", "default"]));
    let mut config: serde_json::Value = serde_json::from_str(&json).unwrap();
    config["roads"][0]["name"] = serde_json::json!("=HYPERLINK(\"x\")");
    let path = scratch("formula-road.json", &config.to_string());
    let roads = stdout(&roadid(&["roads", "--config", arg(&path)]));
    let ice = roads.lines().nth(1).unwrap();
    assert!(ice.starts_with("\"'=HYPERLINK(\"\"x\"\")\","), "{ice}");
}

/// `roadid channels` lists every channel as the file holds it: the header, then one row
/// per channel of each group, the master first; names that need quoting are quoted.
#[test]
fn channels_lists_every_channel_with_its_count_and_range() {
    let csv = scratch(
        "channels.csv",
        "time,\"speed, rear [km/h]\",note\n0,10,a\n0.5,12.5,b\n1,11,c\n",
    );
    let out = stdout(&roadid(&["channels", arg(&csv)]));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "group,name,unit,samples,min,max,master,bus");
    assert_eq!(lines[1], "0,time,,3,0,1,true,false");
    assert_eq!(lines[2], "0,\"speed, rear\",km/h,3,10,12.5,false,false");
    assert_eq!(lines[3], "0,note,,3,,,false,false");
    // An MDF4 file written by asammdf: its master and channels, by group.
    let mdf =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mdf/braking-dz.mf4");
    let out = stdout(&roadid(&["channels", arg(&mdf)]));
    let master = out.lines().nth(1).unwrap_or_default();
    assert!(
        master.starts_with("0,time,s,") && master.ends_with(",true,false"),
        "{out}"
    );
    let missing = stderr_of_failure(&roadid(&["channels", "no-such-log.mf4"]));
    assert!(missing.contains("no-such-log.mf4"), "{missing}");
}

/// `roadid inspect` on a log that does not load shows every signal, found or not, before
/// the error: the user sees what was guessed, not only the first thing missing.
#[test]
fn inspect_shows_every_signal_when_some_are_missing() {
    let csv = scratch(
        "half.csv",
        "time,vx [km/h],omega_fl,omega_fr,Trq_Front\n0,36,30,30,5\n0.001,36,30,30,5\n",
    );
    let out = roadid(&["inspect", arg(&csv)]);
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8_lossy(&out.stdout);
    let row = |signal: &str| {
        text.lines()
            .find(|l| l.starts_with(&format!("{signal},")))
            .unwrap_or_default()
            .to_string()
    };
    assert!(row("time").contains("measured: time"), "{text}");
    assert!(row("omega_fl").contains("measured: omega_fl"), "{text}");
    assert!(row("omega_rl").contains("not found"), "{text}");
    assert!(row("torque_fl").contains("not found"), "{text}");
    // The candidates for a missing signal, leaving out the channels other signals use.
    assert!(row("torque_fl").contains("perhaps Trq_Front"), "{text}");
    assert!(!row("omega_rl").contains("perhaps"), "{text}");
    assert!(row("vx").contains("measured: vx [km/h]"), "{text}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("\"omega_rl\" is missing"), "{err}");
}

/// Every command that reads a log takes `--dbc FILE`, repeatable, and reads it before the
/// log: a DBC that is not there, or not DBC, is said with its name (and its line).
#[test]
fn every_log_command_takes_dbc_files() {
    let csv = scratch("dbc-log.csv", "time,vx\n0,1\n0.001,1\n");
    let broken = scratch(
        "broken.dbc",
        "VERSION \"\"\n\nBO_ 291 Brakes: 8 ECU\n SG_ P : 0|16@1+ (0.01,0 [0|250] \"bar\" X\n",
    );
    let good = scratch(
        "good.dbc",
        "VERSION \"\"\n\nBO_ 291 Brakes: 8 ECU\n SG_ P : 0|16@1+ (0.01,0) [0|250] \"bar\" X\n",
    );
    let grid = scratch("dbc-grid.json", "{\"lambda\": [0.99]}");
    let commands: [&[&str]; 6] = [
        &["identify", arg(&csv)],
        &["inspect", arg(&csv)],
        &["channels", arg(&csv)],
        &["report", arg(&csv), "--out", "/dev/null"],
        &["plot", arg(&csv), "--out", "/dev/null"],
        &["sweep", "--logs", arg(&csv), "--grid", arg(&grid)],
    ];
    for command in commands {
        let with = |dbcs: &[&str]| {
            let mut args = command.to_vec();
            for dbc in dbcs {
                args.extend(["--dbc", dbc]);
            }
            stderr_of_failure(&roadid(&args))
        };
        let message = with(&[arg(&good), arg(&broken)]);
        assert!(
            message.contains("broken.dbc: line 4, column"),
            "{command:?}: {message}"
        );
        let message = with(&["no-such.dbc"]);
        assert!(message.contains("no-such.dbc"), "{command:?}: {message}");
    }
    // A CSV log with a DBC is read as it is: the DBC decodes only bus frames.
    let out = stdout(&roadid(&["channels", arg(&csv), "--dbc", arg(&good)]));
    assert!(
        out.lines().nth(2).unwrap_or_default().starts_with("0,vx,"),
        "{out}"
    );
}

/// The raw-CAN workflow end to end: a scenario written as raw CAN frames at 100 Hz per
/// message with its DBC (`simulate --out run.mf4`), identified with `--dbc`, against the
/// same run's 1 kHz CSV twin. The bus log is a tenth of the rate, staggered and quantised,
/// so the roads agree on most samples, not all (they part near each road change, where
/// the recognition's latency in samples differs); μmax agrees closely where they agree.
#[test]
fn a_raw_can_log_with_its_dbc_identifies_as_its_csv_twin() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let (mf4, csv) = (dir.join("joint.mf4"), dir.join("joint.csv"));
    let scenario = "paper-joint-braking";
    stdout(&roadid(&["simulate", scenario, "--out", arg(&mf4)]));
    stdout(&roadid(&["simulate", scenario, "--out", arg(&csv)]));
    let dbc = dir.join("joint.dbc");
    assert!(dbc.exists(), "the DBC is written beside the MF4");
    let can = stdout(&roadid(&["identify", arg(&mf4), "--dbc", arg(&dbc)]));
    let twin = stdout(&roadid(&["identify", arg(&csv)]));
    // (time, wheel, road, mu_max) of each identified row.
    fn rows(text: &str) -> Vec<(f64, String, String, f64)> {
        text.lines()
            .skip(1)
            .filter_map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                let mu: f64 = f[7].parse().ok()?;
                Some((f[0].parse().ok()?, f[1].to_string(), f[6].to_string(), mu))
            })
            .collect()
    }
    let (can, twin) = (rows(&can), rows(&twin));
    assert!(
        can.len() > 3500,
        "{} identified CAN rows of 4000",
        can.len()
    );
    let mut agree = 0;
    let mut mu_differences = Vec::new();
    for (t, wheel, road, mu) in &can {
        // The twin's row at the same time and wheel (1 kHz: within half a millisecond).
        let near = twin
            .iter()
            .filter(|r| &r.1 == wheel && (r.0 - t).abs() <= 5e-4)
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()));
        if let Some(other) = near.filter(|o| &o.2 == road) {
            agree += 1;
            mu_differences.push((mu - other.3).abs());
        }
    }
    let share = agree as f64 / can.len() as f64;
    mu_differences.sort_by(f64::total_cmp);
    let median = mu_differences[mu_differences.len() / 2];
    // Measured 2026-12-20: 0.87-0.90 of the samples, median |Δμmax| 0.002.
    assert!(share >= 0.8, "the roads agree on {share:.3} of the samples");
    assert!(median <= 0.01, "median |Δμmax| {median}");
    // And each wheel ends on the twin's road.
    for wheel in ["fl", "fr", "rl", "rr"] {
        let last = |r: &[(f64, String, String, f64)]| {
            r.iter().rev().find(|x| x.1 == wheel).map(|x| x.2.clone())
        };
        assert_eq!(last(&can), last(&twin), "wheel {wheel}'s last road");
    }
}

/// `identify --out result.mf4`: the results as MDF 4.10, per wheel a channel of each
/// numeric column, the roads as codes with a value-to-text conversion. Its layout is what
/// asammdf read from it (`tests/fixtures/can/identification.json`, written by
/// `scripts/make-can-fixtures.py`: names, units, counts, and road texts that are the
/// table's names); its values are the CSV output's, sample by sample.
#[test]
fn identify_writes_mf4_that_asammdf_reads_with_the_csv_values() {
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/can");
    let (log, dbc) = (
        fixtures.join("joint-braking.mf4"),
        fixtures.join("joint-braking.dbc"),
    );
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("result.mf4");
    let args = ["identify", arg(&log), "--dbc", arg(&dbc)];
    stdout(&roadid(&[&args[..], &["--out", arg(&out)]].concat()));
    let csv = stdout(&roadid(&[&args[..], &["--precision", "full"]].concat()));
    let bytes = std::fs::read(&out).unwrap();
    let groups = roadid_io::mdf::read_groups(bytes, "result.mf4", &[]).unwrap();
    let asammdf: serde_json::Value =
        serde_json::from_slice(&std::fs::read(fixtures.join("identification.json")).unwrap())
            .unwrap();
    let asammdf = asammdf.as_object().unwrap();
    let group = &groups[0];
    let (_, time) = group.master.as_ref().unwrap();
    let mut names = vec![("time".to_string(), "s".to_string(), time.len())];
    names.extend(
        group
            .channels
            .iter()
            .map(|c| (c.name.clone(), c.unit.clone(), c.len())),
    );
    let theirs: Vec<(String, String, usize)> = asammdf
        .iter()
        .map(|(n, c)| {
            (
                n.clone(),
                c["unit"].as_str().unwrap().into(),
                c["samples"].as_u64().unwrap() as usize,
            )
        })
        .collect();
    // (serde_json's objects are sorted by name.)
    names.sort();
    assert_eq!(names, theirs, "the channels asammdf reads");
    // The roads asammdf showed are the table's names, or "not identified".
    let table: Vec<String> = roadid_core_roads();
    let texts = asammdf["road_fl"]["texts"].as_array().unwrap();
    assert!(texts.iter().all(|t| {
        let t = t.as_str().unwrap();
        t == "not identified" || table.iter().any(|r| r == t)
    }));
    // Sample by sample, the MF4's columns are the CSV's: the roads as their texts (the
    // reader reads a value-to-text channel as texts), numbers exactly (both print the same
    // f64; the CSV at `--precision full`, in shortest round-trip form).
    let column = |name: &str| group.channels.iter().find(|c| c.name == name).unwrap();
    let road = match &column("road_fl").values {
        roadid_io::Values::Text(t) => t.clone(),
        other => panic!("road_fl read as {other:?}"),
    };
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let fl: Vec<&Vec<&str>> = rows.iter().filter(|r| r[at("wheel")] == "fl").collect();
    assert_eq!(fl.len(), road.len());
    for (k, row) in fl.iter().enumerate() {
        let shown = if row[at("road")].is_empty() {
            "not identified"
        } else {
            row[at("road")]
        };
        assert_eq!(road[k], shown, "sample {k}: road");
    }
    // Every number the MF4 holds: the band, the largest |μ| seen and the sliding μ too.
    let numbers = [
        "slip",
        "mu",
        "fx",
        "fz",
        "mu_max",
        "s_op",
        "confidence",
        "mu_max_lo",
        "mu_max_hi",
        "mu_seen",
        "mu_sliding",
    ];
    for name in numbers {
        let values = column(&format!("{name}_fl")).numbers().unwrap();
        for (k, row) in fl.iter().enumerate() {
            let number = row[at(name)].parse::<f64>().unwrap_or(f64::NAN);
            assert!(
                number.total_cmp(&values[k]).is_eq(),
                "sample {k}: {name} {number} against {}",
                values[k]
            );
        }
    }
    // The flags as their bits.
    let flags = column("flags_fl").numbers().unwrap();
    for (k, row) in fl.iter().enumerate() {
        let bits = roadid_core::SampleFlags::from_names(row[at("flags")]).unwrap();
        assert_eq!(f64::from(bits.bits()), flags[k], "sample {k}: flags");
    }
}

/// The default road table's names, as `roadid roads` prints them.
fn roadid_core_roads() -> Vec<String> {
    let text = stdout(&roadid(&["roads"]));
    text.lines()
        .skip(1)
        .filter_map(|l| l.split(',').next())
        .map(|n| n.trim_matches('"').to_string())
        .collect()
}

/// A simulated braking log, written by `roadid simulate` at 200 Hz.
fn simulated_log(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    stdout(&roadid(&[
        "simulate",
        "paper-braking",
        "--rate",
        "200",
        "--out",
        arg(&path),
    ]));
    path
}

fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn identify_writes_six_significant_digits_of_the_full_values() {
    let log = simulated_log("precision.csv");
    let six = csv_rows(&stdout(&roadid(&["identify", arg(&log)])));
    let full = csv_rows(&stdout(&roadid(&[
        "identify",
        arg(&log),
        "--precision",
        "full",
    ])));
    assert_eq!(six.len(), full.len());
    assert_eq!(six[0], full[0], "the header");
    let mut compared = 0;
    for (a, b) in six[1..].iter().zip(&full[1..]) {
        assert_eq!(a[0], b[0], "time is written in full");
        for (x, y) in a.iter().zip(b).skip(2) {
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => {
                    // Six significant digits: within half a unit of the sixth.
                    let unit = 10f64.powi(y.abs().log10().floor() as i32 - 5);
                    assert!((x - y).abs() <= 0.5 * unit * (1.0 + 1e-9), "{x} for {y}");
                    compared += 1;
                }
                _ => assert_eq!(x, y, "texts and empty fields are equal"),
            }
        }
    }
    assert!(compared > 10_000, "{compared}");
}

#[test]
fn identify_chooses_columns_and_rows() {
    let log = simulated_log("rows.csv");
    let all = csv_rows(&stdout(&roadid(&["identify", arg(&log)])));
    let picked = csv_rows(&stdout(&roadid(&[
        "identify",
        arg(&log),
        "--columns",
        "time,wheel,road",
        "--every",
        "10",
    ])));
    assert_eq!(picked[0], ["time", "wheel", "road"]);
    let want: Vec<Vec<String>> = all[1..]
        .chunks(4)
        .step_by(10)
        .flatten()
        .map(|r| vec![r[0].clone(), r[1].clone(), r[6].clone()])
        .collect();
    assert_eq!(picked[1..], want[..]);
    // At two digits, μmax's fitted scale stops moving the rows: a step function.
    let two = ["identify", arg(&log), "--precision", "2"];
    let all = csv_rows(&stdout(&roadid(&two)));
    let changes = csv_rows(&stdout(&roadid(&[&two[..], &["--changes"]].concat())));
    assert!(
        changes.len() < all.len() / 4,
        "{} of {}",
        changes.len(),
        all.len()
    );
    // Every row --changes keeps is one of the full output's.
    assert!(changes[1..].iter().all(|r| all.contains(r)));
}

#[test]
fn identify_refuses_bad_output_options() {
    let log = simulated_log("bad-options.csv");
    let mf4 = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad-options.mf4");
    let cases: [(&[&str], &str); 5] = [
        (&["--precision", "0"], "1 to 17"),
        (&["--precision", "six"], "1 to 17"),
        (&["--columns", "time,grip"], "no column named \"grip\""),
        (&["--every", "0"], "--every 0"),
        (
            &["--out", arg(&mf4), "--precision", "3"],
            "shape CSV and Parquet output",
        ),
    ];
    for (options, says) in cases {
        let mut args = vec!["identify", arg(&log)];
        args.extend_from_slice(options);
        let err = stderr_of_failure(&roadid(&args));
        assert!(err.contains(says), "{options:?}: {err}");
    }
    assert!(!mf4.exists(), "nothing written on a refused option");
    let both = roadid(&["identify", arg(&log), "--every", "2", "--changes"]);
    assert_eq!(
        both.status.code(),
        Some(2),
        "--every and --changes exclude each other"
    );
}

#[test]
fn batch_writes_a_result_per_log_and_a_summary_and_survives_a_bad_log() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-in");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("b")).unwrap();
    let log = simulated_log("batch-one.csv");
    std::fs::copy(&log, dir.join("braking.csv")).unwrap();
    std::fs::copy(&log, dir.join("b").join("braking.csv")).unwrap();
    std::fs::write(dir.join("broken.csv"), "time,vx\n").unwrap();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-out");
    let _ = std::fs::remove_dir_all(&out);
    let run = roadid(&[
        "batch",
        arg(&dir),
        arg(&dir.join("b").join("braking.csv")),
        "--out",
        arg(&out),
        "--jobs",
        "2",
    ]);
    assert_eq!(run.status.code(), Some(1), "some logs failed");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("1 of 3 logs"), "{stderr}");
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows = csv_rows(&summary);
    assert!(rows[0].starts_with(&["log", "wheel", "status", "result"].map(String::from)));
    assert_eq!(
        rows.len(),
        1 + 4 + 1 + 4,
        "two logs by wheel, one failed log"
    );
    // In the order given: the folder's logs by name, then the file.
    assert!(rows[1][0].ends_with("braking.csv") && rows[5][0].ends_with("broken.csv"));
    assert_eq!(rows[5][2], "failed");
    assert!(
        rows[5].last().unwrap().contains("no data rows"),
        "{:?}",
        rows[5]
    );
    // The same log twice gives the same result, under two names.
    let (a, b) = (out.join("braking.csv"), out.join("braking-2.csv"));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(
        !out.join("broken.csv").exists(),
        "no result for a failed log"
    );
    // Each result is what `roadid identify` writes for that log.
    assert_eq!(
        std::fs::read_to_string(&a).unwrap(),
        stdout(&roadid(&["identify", arg(&log)]))
    );
    // The shares and times hold together: time on the roads within the duration.
    let header = &rows[0];
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    for row in &rows[1..5] {
        let number = |name: &str| row[at(name)].parse::<f64>().unwrap();
        let on_roads: f64 = header
            .iter()
            .enumerate()
            .filter(|(_, h)| h.starts_with("time_on:"))
            .map(|(k, _)| row[k].parse::<f64>().unwrap())
            .sum();
        assert!(on_roads <= number("duration_s") * (1.0 + 1e-5));
        assert!((0.0..=1.0).contains(&number("identified_share")));
        assert!(number("mu_max_p5") <= number("mu_max_median"));
    }
    // Each wheel's torque timing is the one `roadid identify` tells for the log.
    let told = String::from_utf8_lossy(&roadid(&["identify", arg(&log)]).stderr).into_owned();
    let line = told.lines().find(|l| l.contains("torque timing")).unwrap();
    for row in &rows[1..5] {
        let alpha: f64 = row[at("torque_timing")].parse().unwrap();
        assert!((0.0..=1.0).contains(&alpha));
        assert!(
            line.contains(&format!(" {} {alpha:.2}", row[1])),
            "{line} {row:?}"
        );
    }
}

#[test]
fn batch_refuses_an_output_it_cannot_write_before_any_work() {
    let log = simulated_log("batch-unwritable.csv");
    let file = scratch("not-a-directory", "");
    let err = stderr_of_failure(&roadid(&["batch", arg(&log), "--out", arg(&file)]));
    assert!(err.contains("cannot create the output directory"), "{err}");
    let mf4 = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-mf4");
    let _ = std::fs::remove_dir_all(&mf4);
    let run = roadid(&["batch", arg(&log), "--out", arg(&mf4), "--format", "mf4"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let bytes = std::fs::read(mf4.join("batch-unwritable.mf4")).unwrap();
    assert!(bytes.starts_with(b"MDF     4.10"));
}

#[test]
fn identify_and_batch_write_parquet_by_extension_and_format() {
    let log = simulated_log("parquet-in.csv");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("result.parquet");
    stdout(&roadid(&[
        "identify",
        arg(&log),
        "--out",
        arg(&out),
        "--changes",
    ]));
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-parquet");
    let _ = std::fs::remove_dir_all(&dir);
    stdout(&roadid(&[
        "batch",
        arg(&log),
        "--out",
        arg(&dir),
        "--format",
        "parquet",
    ]));
    let batch = std::fs::read(dir.join("parquet-in.parquet")).unwrap();
    assert!(batch.starts_with(b"PAR1"));
}

#[test]
fn batch_interrupted_keeps_what_is_done_and_lists_the_rest() {
    let log = simulated_log("interrupted.csv");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-many");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let logs = 300;
    for k in 0..logs {
        std::fs::copy(&log, dir.join(format!("log{k:03}.csv"))).unwrap();
    }
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-many-out");
    let _ = std::fs::remove_dir_all(&out);
    let mut child = Command::new(env!("CARGO_BIN_EXE_roadid"))
        .args(["batch", arg(&dir), "--out", arg(&out), "--jobs", "1"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Interrupted once the first result is whole.
    while !out.join("log000.csv").exists() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let rows = csv_rows(&std::fs::read_to_string(out.join("summary.csv")).unwrap());
    let status_of = |s: &str| rows[1..].iter().filter(|r| r[2] == s).count();
    let (ok, interrupted) = (status_of("ok") / 4, status_of("interrupted"));
    assert_eq!(ok + interrupted, logs, "every log in the summary");
    assert!(ok >= 1 && interrupted >= 1, "{ok} done, {interrupted} not");
    for row in &rows[1..] {
        let result = out.join(format!(
            "{}.csv",
            PathBuf::from(&row[0])
                .file_stem()
                .unwrap()
                .to_str()
                .unwrap()
        ));
        assert_eq!(result.exists(), row[2] == "ok", "{}", row[0]);
    }
    let partial = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".partial")
        })
        .count();
    assert_eq!(partial, 0, "no half-written result");
}

/// A result that cannot be written (a full device) is an error naming where, with
/// status 2, and the writer's threads stop: no hang.
#[test]
fn identify_to_a_full_device_fails_cleanly() {
    let full = std::path::Path::new("/dev/full");
    if !full.exists() {
        eprintln!("no /dev/full here: skipped");
        return;
    }
    let log = simulated_log("full-device.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_roadid"))
        .args(["identify", arg(&log)])
        .stdout(std::fs::File::create(full).unwrap())
        .output()
        .unwrap();
    let err = stderr_of_failure(&out);
    assert!(
        err.contains("stdout") && err.contains("No space left"),
        "{err}"
    );
}

/// `roadid segments`: per wheel, the runs of one recognised road, tiling the log, in the
/// order the simulator drove the roads; the same rows as `identify`'s road column gives
/// when its changes are counted by hand.
#[test]
fn segments_tile_the_log_in_the_order_of_the_roads() {
    let log = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("segments-joint.csv");
    simulate_joint_braking(&log);
    let text = stdout(&roadid(&["segments", arg(&log)]));
    let rows = csv_rows(&text);
    assert_eq!(
        rows[0].join(","),
        "wheel,from_s,to_s,road,mu_max_median,mu_max_lo,mu_max_hi,s_op_median,mu_sliding_median,samples,flags"
    );
    let fl: Vec<&Vec<String>> = rows[1..].iter().filter(|r| r[0] == "fl").collect();
    assert!(
        fl.windows(2).all(|p| p[0][2] == p[1][1]),
        "segments follow each other"
    );
    // By hand from identify's road column: a new segment wherever the road changes.
    let identified = stdout(&roadid(&[
        "identify",
        arg(&log),
        "--columns",
        "time,wheel,road",
    ]));
    let mut runs: Vec<(String, usize)> = Vec::new();
    for r in csv_rows(&identified)
        .iter()
        .skip(1)
        .filter(|r| r[1] == "fl")
    {
        match runs.last_mut() {
            Some((road, n)) if *road == r[2] => *n += 1,
            _ => runs.push((r[2].clone(), 1)),
        }
    }
    let from_table: Vec<(String, usize)> = fl
        .iter()
        .map(|r| (r[3].clone(), r[9].parse().unwrap()))
        .collect();
    assert_eq!(from_table, runs);
    let long: Vec<&str> = (fl.iter())
        .filter(|r| !r[3].is_empty() && r[9].parse::<usize>().unwrap() >= 60)
        .map(|r| r[3].as_str())
        .collect();
    assert_eq!(long, ["dry asphalt", "wet asphalt", "snow"]);
}

/// Truth marked beside a log (`STEM.truth.json`) scores it as its truth columns do: the
/// joint braking's roads marked where the simulator changed them, on the log without its
/// truth columns, give the sweep the same road figures; `--truth FILE` names another
/// file for `report` and `segments`; a bad file is an error naming its mark.
#[test]
fn truth_marked_beside_a_log_scores_it_as_its_truth_columns() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("truth-marks");
    let (full_dir, bare_dir) = (dir.join("full"), dir.join("bare"));
    std::fs::create_dir_all(&full_dir).unwrap();
    std::fs::create_dir_all(&bare_dir).unwrap();
    let full = full_dir.join("joint.csv");
    simulate_joint_braking(&full);
    let text = std::fs::read_to_string(&full).unwrap();
    let rows = csv_rows(&text);
    // The marks: each run of each wheel's true road (the rear wheels reach a road later).
    let end: f64 = rows.last().unwrap()[0].parse().unwrap();
    let mut json = Vec::new();
    for wheel in ["fl", "fr", "rl", "rr"] {
        let road = (rows[0].iter())
            .position(|h| *h == format!("road_true_{wheel}"))
            .unwrap();
        let mut marks: Vec<(f64, f64, String)> = Vec::new();
        for r in &rows[1..] {
            let t: f64 = r[0].parse().unwrap();
            match marks.last_mut() {
                Some(m) if m.2 == r[road] => {}
                Some(m) => {
                    m.1 = t;
                    marks.push((t, end + 1.0, r[road].clone()));
                }
                None => marks.push((t, end + 1.0, r[road].clone())),
            }
        }
        assert_eq!(marks.len(), 3, "{marks:?}");
        json.extend(marks.iter().map(|(from, to, road)| {
            format!(
                r#"{{"from_s": {from}, "to_s": {to}, "road": "{road}", "wheels": ["{wheel}"]}}"#
            )
        }));
    }
    let sidecar = format!(r#"{{"roadid_truth": 1, "marks": [{}]}}"#, json.join(", "));
    // The log without its truth columns, and the marks beside it.
    let bare: String = (text.lines())
        .map(|l| l.split(',').take(11).collect::<Vec<_>>().join(","))
        .collect::<Vec<_>>()
        .join("\n");
    let bare_log = bare_dir.join("joint.csv");
    std::fs::write(&bare_log, bare).unwrap();
    std::fs::write(bare_dir.join("joint.truth.json"), &sidecar).unwrap();
    let grid = scratch("truth-grid.json", r#"{"window_s": [0.2, 0.3]}"#);
    let sweep = |log: &PathBuf| {
        let out = roadid(&["sweep", "--logs", arg(log), "--grid", arg(&grid)]);
        let rows = csv_rows(&stdout(&out));
        // correct_road_share, latency_s, false_switches_per_min of each row.
        (rows.iter().skip(1))
            .map(|r| (r[7].clone(), r[10].clone(), r[11].clone()))
            .collect::<Vec<_>>()
    };
    let from_columns = sweep(&full);
    assert_eq!(sweep(&bare_log), from_columns);
    // The marks given with --truth from another folder, paired with the log by its stem:
    // the same figures; a truth file that names no log is refused.
    let (alone, given) = (dir.join("alone"), dir.join("given"));
    std::fs::create_dir_all(&alone).unwrap();
    std::fs::create_dir_all(&given).unwrap();
    let alone_log = alone.join("joint.csv");
    std::fs::copy(&bare_log, &alone_log).unwrap();
    std::fs::write(given.join("joint.truth.json"), &sidecar).unwrap();
    let given_sweep = |truth: &std::path::Path| {
        let args = [
            "sweep",
            "--logs",
            arg(&alone_log),
            "--grid",
            arg(&grid),
            "--truth",
            arg(truth),
        ];
        roadid(&args)
    };
    let rows = csv_rows(&stdout(&given_sweep(&given.join("joint.truth.json"))));
    let figures: Vec<_> = (rows.iter().skip(1))
        .map(|r| (r[7].clone(), r[10].clone(), r[11].clone()))
        .collect();
    assert_eq!(figures, from_columns);
    let err = stderr_of_failure(&given_sweep(&dir.join("other.truth.json")));
    assert!(err.contains("no log given is named \"other\""), "{err}");
    // Named with --truth, for a report: its truth figures are there.
    let other = scratch("other-name.json", &sidecar);
    let report = dir.join("report.html");
    let args = [
        "report",
        arg(&bare_log),
        "--truth",
        arg(&other),
        "--out",
        arg(&report),
    ];
    stdout(&roadid(&args));
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(
        html.contains("\"correct_road_share\":"),
        "the summary has truth figures"
    );
    // A bad mark: the command fails, naming it.
    let bad = scratch(
        "bad.truth.json",
        r#"{"roadid_truth": 1, "marks": [{"from_s": 3, "to_s": 1, "road": "snow"}]}"#,
    );
    let err = stderr_of_failure(&roadid(&["segments", arg(&bare_log), "--truth", arg(&bad)]));
    assert!(
        err.contains("bad.truth.json: mark 1: from 3 s to 1 s"),
        "{err}"
    );
}

/// Truth marks travel with the result: `identify --truth FILE` (or the sidecar) adds
/// `road_true` and `mu_max_true`, each row the mark's road and its table μmax, or the
/// marked μmax, and empty where no mark covers the sample or the wheel; `batch` pairs a
/// `--truth STEM.truth.json` with the log STEM, and refuses one that names no log. Without
/// marks, asking for a truth column is an error that says where truth comes from.
#[test]
fn identify_and_batch_carry_the_truth_marks() {
    let log = simulated_log("marked.csv");
    assert!(
        !log.with_file_name("marked.truth.json").exists(),
        "no sidecar"
    );
    let marks = scratch(
        "elsewhere.truth.json",
        r#"{"roadid_truth": 1, "marks": [{"from_s": 1, "to_s": 2, "road": "wet asphalt"}, {"from_s": 2.5, "to_s": 3, "mu_max": 0.3, "wheels": ["rl"]}]}"#,
    );
    let out = stdout(&roadid(&["identify", arg(&log), "--truth", arg(&marks)]));
    let rows = csv_rows(&out);
    let header = &rows[0];
    assert_eq!(&header[header.len() - 2..], ["road_true", "mu_max_true"]);
    let wet = roadid_core::paper_road_table()
        .into_iter()
        .find(|r| r.name == "wet asphalt")
        .unwrap()
        .peak()
        .mu_max;
    let mut seen = [0usize; 3];
    for row in &rows[1..] {
        let (t, wheel): (f64, &str) = (row[0].parse().unwrap(), &row[1]);
        let truth = (row[row.len() - 2].as_str(), row[row.len() - 1].as_str());
        if (1.0..2.0).contains(&t) {
            let mu: f64 = truth.1.parse().unwrap();
            assert!(
                truth.0 == "wet asphalt" && (mu - wet).abs() <= 5e-6 * wet,
                "{row:?}"
            );
            seen[0] += 1;
        } else if (2.5..3.0).contains(&t) && wheel == "rl" {
            assert_eq!(truth, ("", "0.3"), "{row:?}");
            seen[1] += 1;
        } else if !(0.999..=2.0).contains(&t) && !(2.499..=3.0).contains(&t) {
            assert_eq!(truth, ("", ""), "{row:?}");
            seen[2] += 1;
        }
    }
    // 200 Hz over 3.2 s: 1 s of four wheels, 0.5 s of one wheel, and the rest.
    assert!(
        seen[0] >= 795 && seen[1] >= 99 && seen[2] > 1000,
        "{seen:?}"
    );

    let without = roadid(&["identify", arg(&log), "--columns", "time,road_true"]);
    let err = stderr_of_failure(&without);
    assert!(
        err.contains("road_true") && err.contains("--truth FILE"),
        "{err}"
    );

    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-truth");
    let _ = std::fs::remove_dir_all(&dir);
    // Not beside the log, where it would be the log's sidecar for every command.
    let folder = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch-truth-marks");
    std::fs::create_dir_all(&folder).unwrap();
    let for_log = folder.join("marked.truth.json");
    std::fs::copy(&marks, &for_log).unwrap();
    let batch = |truth: &std::path::Path| {
        roadid(&[
            "batch",
            arg(&log),
            "--out",
            arg(&dir),
            "--truth",
            arg(truth),
        ])
    };
    stdout(&batch(&for_log));
    let result = std::fs::read_to_string(dir.join("marked.csv")).unwrap();
    assert_eq!(result, out, "batch's result is identify's");
    let err = stderr_of_failure(&batch(&marks));
    assert!(err.contains("no log given is named \"elsewhere\""), "{err}");
}
