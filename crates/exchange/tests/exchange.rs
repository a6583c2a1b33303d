//! Calibration data exchange: configurations through DCM and CDFX and back, a DCM file
//! written by hand from the format's description, the derived curves against the
//! paper's Table 2, and the errors a bad file gets.

#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use roadid_core::{Config, Road};
use roadid_exchange::{apply, cdfx, dcm, export, import, parameters, Format, Value};

/// A configuration with every kind of value moved off its default, and road names that
/// need escaping in XML.
fn edited() -> Config {
    let mut c = Config::default();
    c.vehicle.mass_kg = 1612.5;
    c.vehicle.cg_height_m = 0.5625;
    c.estimator.forgetting_factor = 0.9731;
    c.estimator.window_s = 0.35;
    c.estimator.min_slip = 0.0125;
    c.estimator.continuous_mu_max = false;
    c.estimator.max_gain = 1e7;
    c.input.driveline.gear_ratios = vec![3.1, 1.9, 1.25, 0.95, 0.77];
    c.input.brakes.rear_nm_per_bar = 12.75;
    c.roads.push(Road::new(
        "gravel <script>alert(1)</script> & Kies",
        0.6,
        12.5,
        0.05,
    ));
    c.roads[0].c3 = 0.0015;
    c
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn dcm_round_trip_gives_the_same_configuration() {
    let config = edited();
    let text = export(&config, Format::Dcm).unwrap();
    assert!(text.contains("KONSERVIERUNG_FORMAT 2.0"));
    assert!(text.contains("FESTWERT roadid_estimator_forgetting_factor\n"));
    assert!(text.contains("FESTWERTEBLOCK roadid_road_c1 7\n"));
    assert!(text.contains("KENNLINIE roadid_road_mu_max 7\n"));
    assert_eq!(import("set.dcm", &text), Ok(config));
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn cdfx_round_trip_gives_the_same_configuration() {
    let config = edited();
    let xml = export(&config, Format::Cdfx).unwrap();
    assert!(xml.contains("<CATEGORY>CDF20</CATEGORY>"));
    // The road name is escaped, not markup.
    assert!(xml.contains("gravel &lt;script&gt;alert(1)&lt;/script&gt; &amp; Kies"));
    assert!(!xml.contains("<script>"));
    assert_eq!(import("set.cdfx", &xml), Ok(config.clone()));
    // The parameters themselves survive, units and long names included.
    assert_eq!(cdfx::read(&xml, "set.cdfx").unwrap(), parameters(&config));
    let dcm_text = dcm::write(&parameters(&config)).unwrap();
    assert_eq!(
        dcm::read(&dcm_text, "set.dcm").unwrap(),
        parameters(&config)
    );
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn a_hand_written_dcm_file_sets_what_it_names_and_nothing_else() {
    let text = include_str!("fixtures/hand-written.dcm");
    let config = import("hand-written.dcm", text).unwrap();
    let mut want = Config::default();
    want.estimator.forgetting_factor = 0.97;
    want.estimator.window_s = 0.25;
    want.estimator.require_full_window = false;
    want.vehicle.mass_kg = 1500.0;
    want.input.driveline.gear_ratios = vec![3.5, 2.1, 1.4, 1.0, 0.8];
    want.input.driveline.driven_axle = serde_json::from_str("\"rear\"").unwrap();
    want.roads = vec![
        Road::new("Eis", 0.05, 306.39, 0.001),
        Road::new("Asphalt, trocken", 1.28, 23.99, 0.52),
    ];
    assert_eq!(config, want);
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn the_exported_curves_are_the_papers_table_2() {
    // Table 2 of the paper, (μmax, s_op) per road in Table 1's order, to its two or
    // three printed digits; ice with c3 = 0.001 (the misprint fixed, docs/method.md).
    let table_2 = [
        (0.05, 0.031),
        (0.19, 0.060),
        (0.38, 0.140),
        (0.8, 0.131),
        (1.08, 0.16),
        (1.17, 0.17),
    ];
    let params = parameters(&Config::default());
    let curve = |name: &str| match &params.iter().find(|p| p.name == name).unwrap().value {
        Value::Curve { axis, values } => (axis.clone(), values.clone()),
        other => panic!("{name}: {other:?}"),
    };
    let (axis, mu_max) = curve("roadid_road_mu_max");
    let (_, s_op) = curve("roadid_road_s_op");
    assert_eq!(axis, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    for (j, (mu, s)) in table_2.iter().enumerate() {
        // Table 2 truncates: within one unit of its last printed digit.
        assert!(
            (mu_max[j] - mu).abs() <= 0.01,
            "road {j}: μmax {}",
            mu_max[j]
        );
        assert!((s_op[j] - s).abs() <= 0.01, "road {j}: s_op {}", s_op[j]);
    }
}

fn dcm_error(body: &str) -> String {
    import("bad.dcm", &format!("KONSERVIERUNG_FORMAT 2.0\n{body}"))
        .unwrap_err()
        .to_string()
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn bad_files_are_errors_that_say_where_and_what() {
    fn say(e: impl std::fmt::Display) -> String {
        e.to_string()
    }
    assert!(say(dcm_error(
        "FESTWERT roadid_estimator_lambda\n WERT 0.9\nEND\n"
    ))
    .starts_with("bad.dcm: roadid_estimator_lambda: not a roadid parameter"));
    assert_eq!(
        say(dcm_error(
            "FESTWERT roadid_estimator_window_s\n WERT 0.2 0.3\nEND\n"
        )),
        "bad.dcm:4: roadid_estimator_window_s: FESTWERT has 2 values, not one"
    );
    assert_eq!(
        say(dcm_error("FESTWERT roadid_estimator_window_s\n WERT 0.2\n")),
        "bad.dcm:2: roadid_estimator_window_s: no END"
    );
    assert_eq!(
        say(dcm_error(
            "FESTWERT roadid_estimator_window_s\n WERT zwei\nEND\n"
        )),
        "bad.dcm:3: roadid_estimator_window_s: `zwei` is not a number"
    );
    assert_eq!(
        say(dcm_error(
            "FESTWERTEBLOCK roadid_road_c1 3\n WERT 1 2\nEND\n"
        )),
        "bad.dcm:4: roadid_road_c1: 3 values declared, 2 given"
    );
    assert!(say(dcm_error(
        "FESTWERT roadid_estimator_continuous_mu_max\n WERT 0.5\nEND\n"
    ))
    .contains("is a flag: 0 or 1"));
    assert!(
        say(dcm_error("FESTWERTEBLOCK roadid_road_c1 1\n WERT 1\nEND\n")).contains("go together")
    );
    assert!(say(dcm_error(
        "FESTWERT roadid_estimator_window_s\n WERT -1\nEND\n"
    ))
    .contains("window"));
    assert!(say(import("notes.dcm", "hello\n").unwrap_err()).contains("not a DCM file"));
    let xml = import(
        "bad.cdfx",
        "<MSRSW><SW-INSTANCE><SHORT-NAME>x</SW-INSTANCE>",
    )
    .unwrap_err();
    assert!(say(xml).starts_with("bad.cdfx:0: byte"), "malformed XML");
    assert!(say(import("page.xml", "<html></html>").unwrap_err()).contains("not a CDF file"));
    // A name DCM cannot hold is refused at export, not written broken.
    let mut quoted = Config::default();
    quoted.roads[0].name = "say \"ice\"".into();
    assert!(export(&quoted, Format::Dcm)
        .unwrap_err()
        .to_string()
        .contains("double quote"));
}

#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn parameters_onto_a_base_keep_what_they_do_not_name() {
    let mut base = Config::default();
    base.input.channels.insert("vx".into(), "VehSpd".into());
    let only_lambda: Vec<_> = parameters(&edited())
        .into_iter()
        .filter(|p| p.name == "roadid_estimator_forgetting_factor")
        .collect();
    let applied = apply(&base, &only_lambda).unwrap();
    let mut want = base.clone();
    want.estimator.forgetting_factor = 0.9731;
    assert_eq!(applied, want);
}

/// Issue 24: a CDFX file cut off anywhere inside its document is an error, not a set
/// whose missing parameters silently become defaults; a value in CDATA is read.
#[wasm_bindgen_test::wasm_bindgen_test(unsupported = test)]
fn a_truncated_cdfx_is_an_error_and_cdata_is_read() {
    let config = edited();
    let xml = export(&config, Format::Cdfx).unwrap();
    let end = xml.rfind("</MSRSW>").unwrap();
    for cut in [xml.len() / 3, xml.len() / 2, end] {
        let err = import("cut.cdfx", &xml[..cut]).unwrap_err().to_string();
        assert!(err.contains("cut off"), "cut at {cut}: {err}");
    }
    let window = "<V>0.35</V>";
    assert!(xml.contains(window));
    let cdata = xml.replacen(window, "<V><![CDATA[0.35]]></V>", 1);
    assert_eq!(import("cdata.cdfx", &cdata), Ok(config));
}

#[cfg(not(target_arch = "wasm32"))]
fn fuzz_cases() -> u32 {
    std::env::var("ROADID_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

#[cfg(not(target_arch = "wasm32"))]
proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(fuzz_cases()))]

    /// Any exported parameter set cut anywhere, or with any byte changed, read as JSON,
    /// DCM or CDFX: an error, or a configuration the core accepts; never a panic.
    #[test]
    fn damaged_parameter_sets_are_refused_or_valid(
        format in 0usize..3,
        cut in 0.0f64..1.0,
        at in 0.0f64..1.0,
        byte in proptest::num::u8::ANY,
    ) {
        let config = edited();
        let (name, text) = match format {
            0 => ("set.json", serde_json::to_string_pretty(&config).unwrap()),
            1 => ("set.dcm", export(&config, Format::Dcm).unwrap()),
            _ => ("set.cdfx", export(&config, Format::Cdfx).unwrap()),
        };
        let mut bytes = text.into_bytes();
        let i = ((bytes.len() - 1) as f64 * at) as usize;
        bytes[i] = byte;
        bytes.truncate(((bytes.len() as f64) * (0.5 + cut / 2.0)) as usize + 1);
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(read) = import(name, &text) {
            proptest::prop_assert!(read.validate().is_ok());
        }
    }
}
