//! The Web Worker's messages and logic, in headless Chromium: what the page and its
//! workers send each other survives the trip exactly, a damaged message is an error that
//! says what is wrong, and a worker's answer is the batch analysis's wheel bit for bit.
//! (The workers themselves, spawned by a real page, are driven end to end in tests/e2e.)
#![cfg(target_arch = "wasm32")]

use js_sys::{Array, Float64Array, Object, Reflect};
use roadid_core::{Config, Log, Wheel};
use roadid_report::WheelSeries;
use roadid_web::domain::export::ExportFormat;
use roadid_web::workers::message::{ParseInput, Reply, Request, Spares, MAX_SPARES};
use roadid_web::workers::worker::Worker;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

fn demo() -> roadid_web::domain::log::LoadedLog {
    roadid_web::domain::log::scenario_log(roadid_web::domain::log::DEMO_SCENARIO).expect("the demo")
}

/// A log whose every column differs, with a NaN, so a swapped column would show.
fn distinct_log() -> Log {
    let column = |k: f64| (0..5).map(|i| k * 10.0 + i as f64).collect::<Vec<_>>();
    let mut log = Log {
        time_s: column(0.0),
        vehicle_speed_m_s: column(1.0),
        longitudinal_accel_m_s2: column(2.0),
        wheel_speed_rad_s: std::array::from_fn(|w| column(3.0 + w as f64)),
        wheel_torque_nm: std::array::from_fn(|w| column(7.0 + w as f64)),
    };
    log.wheel_torque_nm[2][3] = f64::NAN;
    log
}

/// Equality that treats NaN as equal to NaN, bit for bit.
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn same_log(a: &Log, b: &Log) -> bool {
    same_bits(&a.time_s, &b.time_s)
        && same_bits(&a.vehicle_speed_m_s, &b.vehicle_speed_m_s)
        && same_bits(&a.longitudinal_accel_m_s2, &b.longitudinal_accel_m_s2)
        && (0..4).all(|w| same_bits(&a.wheel_speed_rad_s[w], &b.wheel_speed_rad_s[w]))
        && (0..4).all(|w| same_bits(&a.wheel_torque_nm[w], &b.wheel_torque_nm[w]))
}

fn same_series(a: &WheelSeries, b: &WheelSeries) -> bool {
    a.columns()
        .iter()
        .zip(b.columns())
        .all(|(x, y)| same_bits(x, y))
        && a.torque_timing.map(f64::to_bits) == b.torque_timing.map(f64::to_bits)
}

#[wasm_bindgen_test]
fn requests_survive_the_trip() {
    let log = distinct_log();
    let mut truth = roadid_io::Truth::default();
    truth.mu_max[1] = Some(vec![0.3, f64::NAN, 0.4, 0.4, 1.1]);
    truth.road[3] = Some(roadid_io::Labels::from_texts(&[
        "snow",
        "ice",
        "snow",
        "snow",
        "dry asphalt",
    ]));
    let out = Request::Log {
        generation: 7,
        log: Box::new(log.clone()),
        truth: Box::new(truth.clone()),
    }
    .encode();
    // Every column's buffer is listed for transfer: eleven, a truth column and road codes.
    assert_eq!(out.transfer.length(), 13);
    match Request::decode(&out.message) {
        Ok(Request::Log {
            generation,
            log: back,
            truth: back_truth,
        }) => {
            assert_eq!(generation, 7);
            assert!(same_log(&back, &log));
            assert_eq!(back_truth.road, truth.road);
            let mu = |t: &roadid_io::Truth| t.mu_max[1].clone().unwrap_or_default();
            assert!(same_bits(&mu(&back_truth), &mu(&truth)));
            assert!(back_truth.mu_max[0].is_none());
        }
        other => panic!("{other:?}"),
    }
    let run = Request::Run {
        job: 3,
        generation: 7,
        wheel: Wheel::RearRight,
        config_json: roadid_io::write_config(&Config::default()),
    };
    assert_eq!(Request::decode(&run.encode().message), Ok(run));
}

#[wasm_bindgen_test]
fn replies_survive_the_trip() {
    let log = demo();
    let (series, skipped) =
        roadid_report::analyse_wheel(&log.log, &Config::default(), Wheel::FrontRight).unwrap();
    // Its braking torque moves: the run decides a torque timing, which travels too.
    assert!(series.torque_timing.is_some());
    // The demo has truth: its metrics have every part (road changes and their latencies).
    let analysis = roadid_report::analyse(&log.log, &log.truth, &Config::default()).unwrap();
    let metrics = roadid_report::metrics(&analysis, Wheel::FrontRight);
    assert!(metrics
        .truth
        .as_ref()
        .is_some_and(|t| !t.changes.is_empty()));
    for sent in [Some(Box::new(metrics)), None] {
        let out = Reply::Result {
            job: 9,
            wheel: Wheel::FrontRight,
            series: Box::new(series.clone()),
            skipped,
            metrics: sent.clone(),
        }
        .encode();
        assert_eq!(out.transfer.length(), WheelSeries::COLUMNS as u32);
        match Reply::decode(&out.message) {
            Ok(Reply::Result {
                job,
                wheel,
                series: back,
                skipped: s,
                metrics: back_metrics,
            }) => {
                assert_eq!((job, wheel, s), (9, Wheel::FrontRight, skipped));
                assert!(same_series(&back, &series));
                assert_eq!(back_metrics, sent);
            }
            other => panic!("{other:?}"),
        }
    }
    let error = Reply::Error {
        job: 2,
        message: "window T: 0 is outside".into(),
    };
    assert_eq!(Reply::decode(&error.encode().message), Ok(error));
    assert_eq!(
        Reply::decode(&Reply::Ready.encode().message),
        Ok(Reply::Ready)
    );
}

fn object(pairs: &[(&str, JsValue)]) -> JsValue {
    let o = Object::new();
    for (k, v) in pairs {
        Reflect::set(&o, &JsValue::from_str(k), v).unwrap();
    }
    o.into()
}

#[wasm_bindgen_test]
fn damaged_messages_are_errors_that_say_what_is_wrong() {
    let err = |m: JsValue| Request::decode(&m).unwrap_err().to_string();
    assert!(err(JsValue::NULL).contains("no `kind`"));
    assert!(err(object(&[("kind", "launch".into())])).contains("unknown request `launch`"));
    let run = |wheel: f64| {
        object(&[
            ("kind", "run".into()),
            ("job", 1.into()),
            ("generation", 1.into()),
            ("wheel", wheel.into()),
            ("config", "{}".into()),
        ])
    };
    assert!(err(run(4.0)).contains("wheel 4 does not exist"));
    assert!(err(run(-1.0)).contains("`wheel` = -1 is not a count"));
    let columns: Array = (0..3).map(|_| Float64Array::new_with_length(2)).collect();
    let short = object(&[
        ("kind", "log".into()),
        ("generation", 1.into()),
        ("columns", columns.into()),
    ]);
    assert!(err(short).contains("3 columns, expected 11"));
    let mut columns: Vec<JsValue> = (0..11)
        .map(|_| Float64Array::new_with_length(2).into())
        .collect();
    columns[5] = JsValue::from_str("not numbers");
    let columns: Array = columns.into_iter().collect();
    let wrong = object(&[
        ("kind", "log".into()),
        ("generation", 1.into()),
        ("columns", columns.into()),
    ]);
    assert!(err(wrong).contains("column 5 is not a Float64Array"));
    assert!(Reply::decode(&object(&[("kind", "result".into())]))
        .unwrap_err()
        .to_string()
        .contains("no `columns`"));
}

#[wasm_bindgen_test]
fn a_worker_answers_each_wheel_as_the_batch_analysis_does() {
    let log = demo();
    let config = Config::default();
    let batch = roadid_report::analyse(&log.log, &log.truth, &config).unwrap();
    let mut worker = Worker::default();
    assert_eq!(
        worker.handle(Request::Log {
            generation: 1,
            log: Box::new(log.log.clone()),
            truth: Box::new((*log.truth).clone()),
        }),
        None
    );
    each_wheel_is_the_batchs(&mut worker, &config, &batch);
    a_cell_is_scored_as_directly(&mut worker, &config, &log);
    stale_jobs_and_refused_configurations_are_errors(&mut worker, &config);
}

fn each_wheel_is_the_batchs(worker: &mut Worker, config: &Config, batch: &roadid_report::Analysis) {
    for wheel in Wheel::ALL {
        let reply = worker.handle(Request::Run {
            job: 5,
            generation: 1,
            wheel,
            config_json: roadid_io::write_config(config),
        });
        match reply {
            Some(Reply::Result {
                job: 5,
                wheel: w,
                series,
                skipped,
                metrics,
            }) => {
                assert_eq!(w, wheel);
                // Computed beside the series over the held truth: the batch's metrics.
                assert_eq!(metrics.as_deref(), Some(batch.metrics(wheel)));
                assert!(
                    same_series(&series, &batch.wheels[wheel as usize]),
                    "{wheel:?}"
                );
                assert_eq!(skipped, batch.skipped[wheel as usize]);
            }
            other => panic!("{wheel:?}: {other:?}"),
        }
    }
}

fn a_cell_is_scored_as_directly(
    worker: &mut Worker,
    config: &Config,
    log: &roadid_web::domain::log::LoadedLog,
) {
    // A sweep's cell: the same figures as scoring the log directly.
    let scored = worker.handle(Request::Score {
        job: 8,
        generation: 1,
        config_json: roadid_io::write_config(config),
    });
    let direct = roadid_tune::score_log(
        &roadid_tune::ScoredLog {
            name: "demo",
            log: &log.log,
            truth: &log.truth,
        },
        config,
    )
    .unwrap();
    assert_eq!(
        scored,
        Some(Reply::Scored {
            job: 8,
            figures: direct
        })
    );
    let out = Reply::Scored {
        job: 8,
        figures: direct,
    }
    .encode();
    assert_eq!(
        Reply::decode(&out.message),
        Ok(Reply::Scored {
            job: 8,
            figures: direct
        })
    );
}

fn stale_jobs_and_refused_configurations_are_errors(worker: &mut Worker, config: &Config) {
    // A job for a log the worker does not hold, and a configuration the core refuses.
    let stale = worker.handle(Request::Run {
        job: 6,
        generation: 2,
        wheel: Wheel::FrontLeft,
        config_json: roadid_io::write_config(config),
    });
    assert!(
        matches!(&stale, Some(Reply::Error { job: 6, message }) if message.contains("does not hold log 2")),
        "{stale:?}"
    );
    let mut bad = config.clone();
    bad.estimator.window_s = -1.0;
    let refused = worker.handle(Request::Run {
        job: 7,
        generation: 1,
        wheel: Wheel::FrontLeft,
        config_json: roadid_io::write_config(&bad),
    });
    assert!(
        matches!(&refused, Some(Reply::Error { job: 7, message }) if message.contains("window")),
        "{refused:?}"
    );
}

#[wasm_bindgen_test]
fn a_worker_holds_several_logs_until_told_to_forget_one() {
    let demo = demo();
    let snow = roadid_web::domain::log::scenario_log("snow-braking").unwrap();
    let config = Config::default();
    let json = roadid_io::write_config(&config);
    let mut worker = Worker::default();
    for (generation, log) in [(3, &demo), (4, &snow), (3, &snow)] {
        let request = Request::Log {
            generation,
            log: Box::new(log.log.clone()),
            truth: Box::new((*log.truth).clone()),
        };
        assert_eq!(worker.handle(request), None);
    }
    // Generation 3 was sent again (now the snow log): it replaces the first.
    assert_eq!(worker.held_generations(), vec![4, 3]);
    let direct = roadid_tune::score_log(
        &roadid_tune::ScoredLog {
            name: "snow",
            log: &snow.log,
            truth: &snow.truth,
        },
        &config,
    )
    .unwrap();
    for generation in [3, 4] {
        let reply = worker.handle(Request::Score {
            job: generation,
            generation,
            config_json: json.clone(),
        });
        // Debug text: a figure this log cannot give is NaN on both sides.
        let expected = Reply::Scored {
            job: generation,
            figures: direct,
        };
        assert_eq!(format!("{reply:?}"), format!("{:?}", Some(expected)));
    }
    let forget = Request::Forget { generation: 4 };
    assert_eq!(
        Request::decode(&forget.encode().message),
        Ok(forget.clone())
    );
    assert_eq!(worker.handle(forget), None);
    assert_eq!(worker.held_generations(), vec![3]);
    let gone = worker.handle(Request::Score {
        job: 9,
        generation: 4,
        config_json: json,
    });
    assert!(
        matches!(&gone, Some(Reply::Error { job: 9, message }) if message.contains("does not hold log 4")),
        "{gone:?}"
    );
}

/// A CSV with a text channel (the road truth), a NaN, and a unit, as a logger writes it.
const CSV: &str = "time,vx [km/h],road_true,omega_fl\n0,36,dry asphalt,33\n0.01,36,snow,NaN\n0.02,36,dry asphalt,33.1\n";

#[wasm_bindgen_test]
fn a_worker_parses_a_file_as_the_page_would() {
    let mut worker = Worker::default();
    let reply = worker.handle(Request::Parse {
        job: 11,
        name: "drive.csv".into(),
        input: ParseInput::Bytes(CSV.as_bytes().to_vec()),
        dbcs: Vec::new(),
    });
    let want = roadid_io::parse_log(CSV.as_bytes().to_vec(), "drive.csv", &[]).unwrap();
    let Some(Reply::Parsed {
        job: 11,
        parsed,
        sha256,
    }) = reply
    else {
        panic!("{reply:?}")
    };
    assert_eq!(sha256, roadid_report::html::sha256_hex(CSV.as_bytes()));
    // Through the message and back: text channels as labels and codes, NaN kept.
    let out = Reply::Parsed {
        job: 11,
        parsed: parsed.clone(),
        sha256: sha256.clone(),
    }
    .encode();
    let Ok(Reply::Parsed { parsed: back, .. }) = Reply::decode(&out.message) else {
        panic!("decode")
    };
    for (p, label) in [(&parsed, "worker"), (&back, "after the trip")] {
        assert_eq!(p.lines, want.lines, "{label}");
        assert_eq!(p.table.names(), want.table.names(), "{label}");
        assert_eq!(
            p.table.channel("road_true"),
            want.table.channel("road_true"),
            "{label}"
        );
        let omega = p
            .table
            .channel("omega_fl")
            .and_then(|c| c.numbers())
            .unwrap();
        assert!(omega[1].is_nan() && omega[2] == 33.1, "{label}");
        assert_eq!(
            p.table.channel("vx").map(|c| c.unit.as_str()),
            Some("km/h"),
            "{label}"
        );
    }
    // A file that is not a log: the reader's own message, for this job.
    let bad = worker.handle(Request::Parse {
        job: 12,
        name: "notes.csv".into(),
        input: ParseInput::Bytes(b"hello".to_vec()),
        dbcs: Vec::new(),
    });
    assert!(
        matches!(&bad, Some(Reply::Error { job: 12, message }) if message.contains("notes.csv")),
        "{bad:?}"
    );
}

/// A parse request for a `File`, and a parsed table with channels left unread, through
/// the messages and back: the file is the same file, the unread channels the same list.
/// (A worker reading the `File` is driven end to end in tests/e2e: `FileReaderSync` is
/// not on the page's main thread, where these tests run.)
#[wasm_bindgen_test]
fn a_file_and_the_unread_channels_survive_the_trip() {
    let parts = Array::of1(&js_sys::Uint8Array::from(CSV.as_bytes()));
    let file = web_sys::File::new_with_u8_array_sequence(&parts, "drive.csv").unwrap();
    let request = Request::Parse {
        job: 3,
        name: "drive.csv".into(),
        input: ParseInput::File {
            file: file.clone(),
            config_json: roadid_io::write_config(&Config::default()),
        },
        dbcs: Vec::new(),
    };
    let back = Request::decode(&request.encode().message).unwrap();
    let Request::Parse {
        input: ParseInput::File {
            file: got,
            config_json,
        },
        ..
    } = back
    else {
        panic!("{back:?}")
    };
    assert_eq!((got.name(), got.size()), (file.name(), CSV.len() as f64));
    assert_eq!(
        roadid_io::read_config(&config_json, "t").unwrap(),
        Config::default()
    );
    let mut parsed = roadid_io::parse_log(CSV.as_bytes().to_vec(), "drive.csv", &[]).unwrap();
    parsed.table.unread = vec![roadid_io::UnreadChannel {
        name: "BrakePressure".into(),
        unit: "bar".into(),
        position: 2,
    }];
    let reply = Reply::Parsed {
        job: 3,
        parsed: Box::new(parsed.clone()),
        sha256: "0".repeat(64),
    };
    let Ok(Reply::Parsed { parsed: again, .. }) = Reply::decode(&reply.encode().message) else {
        panic!("decode")
    };
    assert_eq!(again.table.unread, parsed.table.unread);
    assert_eq!(again.table.names()[2], "BrakePressure");
}

const RAW_CAN: &[u8] = include_bytes!("../../tests/fixtures/can/joint-braking.mf4");
const RAW_CAN_DBC: &[u8] = include_bytes!("../../tests/fixtures/can/joint-braking.dbc");

/// A raw CAN log and its DBC, sent to a worker through the message as the page sends
/// them: the worker decodes the frames into the same table as the native reader; a DBC
/// that is not DBC comes back as the reader's error, with its line.
#[wasm_bindgen_test]
fn a_worker_decodes_a_raw_can_log_with_the_dbc_sent_along() {
    use roadid_web::domain::log::DbcFile;
    let dbc = DbcFile {
        name: "joint-braking.dbc".into(),
        bytes: RAW_CAN_DBC.to_vec(),
    };
    let request = |dbc: DbcFile| Request::Parse {
        job: 21,
        name: "joint-braking.mf4".into(),
        input: ParseInput::Bytes(RAW_CAN.to_vec()),
        dbcs: vec![dbc],
    };
    // Through the message, as the page sends it.
    let sent = Request::decode(&request(dbc.clone()).encode().message).unwrap();
    let mut worker = Worker::default();
    let Some(Reply::Parsed { parsed, .. }) = worker.handle(sent) else {
        panic!("not parsed")
    };
    let database = roadid_io::Database::parse(RAW_CAN_DBC, "joint-braking.dbc").unwrap();
    let want = roadid_io::parse_log(RAW_CAN.to_vec(), "joint-braking.mf4", &[database]).unwrap();
    // The same channels and samples (bit for bit: NaN where a message had not come yet).
    assert_eq!(parsed.table.names(), want.table.names());
    for (a, b) in parsed.table.channels.iter().zip(&want.table.channels) {
        let bits = |c: &roadid_io::Channel| -> Vec<u64> {
            c.numbers().unwrap().iter().map(|v| v.to_bits()).collect()
        };
        assert_eq!((bits(a), &a.unit), (bits(b), &b.unit), "{}", a.name);
    }
    assert!(parsed.table.channel("WheelSpeedFL").is_some());
    let broken = DbcFile {
        bytes: b"VERSION \"\"\n\nBO_ 1 M: 8 X\n SG_ S : 0|8@1+ (1,0 [0|1] \"\" X\n".to_vec(),
        ..dbc
    };
    let reply = worker.handle(request(broken));
    assert!(
        matches!(&reply, Some(Reply::Error { job: 21, message }) if message.contains("joint-braking.dbc: line 4")),
        "{reply:?}"
    );
}

/// The buffers listed for transfer in `out`.
fn transferred(out: &roadid_web::workers::message::Outgoing) -> Vec<js_sys::ArrayBuffer> {
    out.transfer
        .iter()
        .map(|b| b.dyn_into::<js_sys::ArrayBuffer>().unwrap())
        .collect()
}

fn is_one_of(buffer: &js_sys::ArrayBuffer, among: &[js_sys::ArrayBuffer]) -> bool {
    among.iter().any(|b| Object::is(b, buffer))
}

#[wasm_bindgen_test]
fn a_results_buffers_are_filled_again_not_allocated() {
    let log = demo();
    let config = Config::default();
    let (series, skipped) =
        roadid_report::analyse_wheel(&log.log, &config, Wheel::RearLeft).unwrap();
    let reply = Reply::Result {
        job: 3,
        wheel: Wheel::RearLeft,
        series: Box::new(series.clone()),
        skipped,
        metrics: None,
    };
    let first = reply.encode();
    let first_buffers = transferred(&first);
    // The page has copied the columns out: it keeps the buffers ...
    assert!(Reply::decode(&first.message).is_ok());
    let mut page = Spares::default();
    page.reclaim_result(&first.message);
    assert_eq!(page.len(), WheelSeries::COLUMNS);
    // ... and hands them back with the next run, which still reads as that run.
    let run = Request::Run {
        job: 4,
        generation: 1,
        wheel: Wheel::RearLeft,
        config_json: roadid_io::write_config(&config),
    };
    let out = run.encode();
    page.attach(&out);
    assert!(page.is_empty());
    assert_eq!(out.transfer.length(), WheelSeries::COLUMNS as u32);
    assert_eq!(Request::decode(&out.message), Ok(run));
    let mut worker = Spares::default();
    worker.receive(&out.message);
    assert_eq!(worker.len(), WheelSeries::COLUMNS);
    // Plus one buffer too small for any column, which must not be used.
    let small = js_sys::ArrayBuffer::new(8);
    worker.keep(small.clone());
    let second = reply.encode_with(&mut worker);
    let second_buffers = transferred(&second);
    assert_eq!(second_buffers.len(), WheelSeries::COLUMNS);
    assert!(second_buffers.iter().all(|b| is_one_of(b, &first_buffers)));
    assert!(!is_one_of(&small, &second_buffers));
    assert_eq!(worker.len(), 1);
    match Reply::decode(&second.message) {
        Ok(Reply::Result { series: back, .. }) => assert!(same_series(&back, &series)),
        other => panic!("{other:?}"),
    }
}

#[wasm_bindgen_test]
fn spares_are_bounded_and_other_messages_give_none() {
    let mut spares = Spares::default();
    for _ in 0..MAX_SPARES + 5 {
        spares.keep(js_sys::ArrayBuffer::new(64));
    }
    assert_eq!(spares.len(), MAX_SPARES);
    // An error reply and a run without spares carry no buffers to keep.
    let mut none = Spares::default();
    let error = Reply::Error {
        job: 1,
        message: "no".into(),
    };
    none.reclaim_result(&error.encode().message);
    none.receive(&error.encode().message);
    assert!(none.is_empty());
}

#[wasm_bindgen_test]
fn a_run_sends_the_wheel_on_show_first() {
    use roadid_web::workers::pool::run_order;
    use Wheel::{FrontLeft as Fl, FrontRight as Fr, RearLeft as Rl, RearRight as Rr};
    assert_eq!(run_order(None), [Fl, Fr, Rl, Rr]);
    assert_eq!(run_order(Some(Fl)), [Fl, Fr, Rl, Rr]);
    assert_eq!(run_order(Some(Rl)), [Rl, Fl, Fr, Rr]);
    assert_eq!(run_order(Some(Rr)), [Rr, Fl, Fr, Rl]);
}

/// A worker's outbox posts one log per task, each with the messages before the next log,
/// in order; a log dropped before its turn leaves the messages around it.
#[wasm_bindgen_test]
fn an_outbox_sends_one_log_per_task_in_order() {
    use roadid_web::workers::message::Outgoing;
    use roadid_web::workers::outbox::{Outbox, Pending};
    let log = std::sync::Arc::new(demo());
    let message = |k: u32| {
        Pending::Message(Outgoing {
            message: JsValue::from(k),
            transfer: Array::new(),
        })
    };
    // Messages as numbers, logs as their generation plus 100.
    let seen = |batch: Vec<Pending>| -> Vec<u32> {
        batch
            .into_iter()
            .map(|p| match p {
                Pending::Message(out) => out.message.as_f64().unwrap_or(-1.0) as u32,
                Pending::Log(g, _) => 100 + g,
            })
            .collect()
    };
    let mut outbox = Outbox::default();
    assert!(outbox.is_empty());
    outbox.push(message(1));
    outbox.push(Pending::Log(7, log.clone()));
    outbox.push(message(2));
    outbox.push(Pending::Log(8, log.clone()));
    outbox.push(message(3));
    let (batch, more) = outbox.next_batch();
    assert_eq!((seen(batch), more), (vec![1, 107, 2], true));
    outbox.push(Pending::Log(9, log.clone()));
    outbox.push(message(4));
    assert!(outbox.drop_unsent_log(9));
    assert!(!outbox.drop_unsent_log(7), "already sent");
    let (batch, more) = outbox.next_batch();
    assert_eq!((seen(batch), more), (vec![108, 3, 4], false));
    assert!(outbox.is_empty());
    assert_eq!(seen(outbox.next_batch().0), Vec::<u32>::new());
}

/// An `export` through the messages, as the page sends it: the worker answers with the
/// CSV `roadid identify` writes (the one-thread writer, byte for byte), and a log it does
/// not hold is an error for that job.
#[wasm_bindgen_test]
fn a_worker_exports_the_identification_as_the_cli_writes_it() {
    let demo = demo();
    // The export worker's: the pool's with the Parquet writer.
    let mut worker = Worker::with_parquet(roadid_web::domain::export::identification_parquet);
    let log = Request::Log {
        generation: 5,
        log: Box::new(demo.log.clone()),
        truth: Box::new((*demo.truth).clone()),
    };
    assert!(worker
        .handle(Request::decode(&log.encode().message).unwrap())
        .is_none());
    let config_json = roadid_io::write_config(&Config::default());
    let mut export = |job, format| {
        let request = Request::Export {
            job,
            generation: 5,
            config_json: config_json.clone(),
            format,
            with_truth: false,
        };
        let reply = worker.handle(Request::decode(&request.encode().message).unwrap());
        let out = reply.expect("an answer").encode();
        match Reply::decode(&out.message) {
            Ok(Reply::Exported { job: j, bytes }) if j == job => bytes,
            _ => panic!("not exported"),
        }
    };
    let csv = export(8, ExportFormat::Csv);
    let mf4 = export(10, ExportFormat::Mf4);
    let parquet = export(11, ExportFormat::Parquet);
    let want = roadid_results::csv::identification_csv(
        &demo.log,
        &Config::default(),
        roadid_results::OutputOptions::default(),
    )
    .unwrap();
    assert!(csv == want, "{} bytes, {} wanted", csv.len(), want.len());
    assert!(csv.starts_with(b"time,wheel,"));
    let (want, _) = roadid_results::mf4::identification_mf4(
        &demo.log,
        &Config::default(),
        None,
        &mut |_, _| {},
    )
    .unwrap();
    assert!(
        mf4 == want,
        "{} MF4 bytes, {} wanted",
        mf4.len(),
        want.len()
    );
    let options = roadid_results::OutputOptions::default();
    let want =
        roadid_results::write::identification_parquet(&demo.log, &Config::default(), &options)
            .unwrap();
    assert!(
        parquet == want && parquet.starts_with(b"PAR1"),
        "{} Parquet bytes",
        parquet.len()
    );
    let gone = worker.handle(Request::Export {
        job: 9,
        generation: 6,
        config_json,
        format: ExportFormat::Csv,
        with_truth: false,
    });
    assert!(
        matches!(&gone, Some(Reply::Error { job: 9, message }) if message.contains("does not hold log 6"))
    );
}

/// The pool's worker has no Parquet writer (the export worker has), and says where
/// Parquet is written.
#[wasm_bindgen_test]
fn the_pools_worker_leaves_parquet_to_the_export_worker() {
    let demo = demo();
    let mut pool_worker = Worker::default();
    pool_worker.handle(Request::Log {
        generation: 5,
        log: Box::new(demo.log.clone()),
        truth: Box::new((*demo.truth).clone()),
    });
    let refused = pool_worker.handle(Request::Export {
        job: 12,
        generation: 5,
        config_json: roadid_io::write_config(&Config::default()),
        format: ExportFormat::Parquet,
        with_truth: false,
    });
    assert!(
        matches!(&refused, Some(Reply::Error { job: 12, message }) if message.contains("Parquet is written in")),
        "{refused:?}"
    );
}
