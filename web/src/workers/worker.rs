//! The Web Worker: the core's estimator off the page's main thread.
//!
//! Contract: [`start`] is the whole worker program (the `roadid-worker` binary, which
//! trunk builds as a worker with a loader shim). It keeps every log it is sent, by
//! generation, until the page says `forget` (the page bounds how many), and answers
//! each `run` with that wheel's series and metrics, computed by the same
//! [`roadid_report::analyse_wheel`] and [`roadid_report::wheel_metrics`] the CLI and the
//! page use, and each `parse` with the
//! file parsed by the same [`roadid_io::parse_log`] (a big plain MDF4 `File` read only in
//! its mapped channels, [`roadid_io::parse_selected`]), and each `score` with a sweep
//! cell's figures by the same [`roadid_tune::score_log`] as `roadid sweep`, and each
//! `export` with the log's identification as the file `roadid identify` writes
//! ([`crate::domain::export::identification_file`]). A job that
//! fails is answered with its error's text. [`Worker::handle`] is the logic, free of the
//! messaging, so the page's tests drive it directly.

use std::sync::Arc;

use roadid_core::{Log, Wheel};
use roadid_io::Truth;
use roadid_report::{analyse_wheel, wheel_metrics, WheelParts};

use crate::browser::blob_source::BlobSource;
use crate::domain::export::{
    identification_file, identification_parquet, ExportFailure, ExportFormat,
};
use crate::domain::log::{parse_file, parse_source, DbcFile, READ_CHANNELS_FROM_BYTES};
use crate::error::WebError;
use crate::workers::message::{Outgoing, ParseInput, Reply, Request, Spares};

/// A job for a log the worker was told to forget, or never sent.
#[derive(Debug, thiserror::Error)]
#[error("the worker does not hold log {0}")]
struct NotHeld(u32);

/// Job `job`'s error answer: the error's text, which is what crosses to the page. Taken by
/// `&dyn Display`, so that one function renders every crate's error.
fn failed(job: u32, error: &dyn std::fmt::Display) -> Reply {
    Reply::Error {
        job,
        message: error.to_string(),
    }
}

/// The value of `result`, or job `job`'s error answer returned.
macro_rules! or_answer {
    ($job:expr, $result:expr) => {
        match $result {
            Ok(value) => value,
            Err(e) => return failed($job, &e),
        }
    };
}

/// What a worker holds between messages: logs and their truth, by generation.
#[derive(Debug, Default)]
pub struct Worker {
    logs: Vec<(u32, Log, Truth)>,
    /// The Parquet writer, in the export worker only ([`start_exporting`]).
    parquet: Option<ParquetWriter>,
}

/// A log's identification as Parquet's bytes, with the marked truth if any.
pub type ParquetWriter = fn(
    &Log,
    &roadid_core::Config,
    Option<Arc<Truth>>,
) -> Result<Vec<u8>, roadid_results::WriteError>;

/// A `parse` job: the bytes parsed, or the `File` read piece by piece with the mapping of
/// the configuration that came with it.
fn parse(job: u32, name: &str, input: ParseInput, dbcs: &[DbcFile]) -> Reply {
    let parsed = match input {
        ParseInput::Bytes(bytes) => parse_file(name, bytes, dbcs).map_err(WebError::from),
        ParseInput::File { file, config_json } => {
            let config = or_answer!(
                job,
                roadid_io::read_config(&config_json, "the worker's job")
            );
            let source = or_answer!(job, BlobSource::new(&file, name));
            parse_source(name, &source, dbcs, &config, READ_CHANNELS_FROM_BYTES)
                .map_err(WebError::from)
        }
    };
    match parsed {
        Ok((parsed, sha256)) => Reply::Parsed {
            job,
            parsed: Box::new(parsed),
            sha256,
        },
        Err(e) => failed(job, &e),
    }
}

impl Worker {
    /// A worker that also writes Parquet (the export worker).
    pub fn with_parquet(writer: ParquetWriter) -> Worker {
        Worker {
            parquet: Some(writer),
            ..Worker::default()
        }
    }

    /// Answers one request; a log is kept and needs no answer.
    pub fn handle(&mut self, request: Request) -> Option<Reply> {
        match request {
            Request::Log {
                generation,
                log,
                truth,
            } => {
                self.logs.retain(|(g, ..)| *g != generation);
                self.logs.push((generation, *log, *truth));
                None
            }
            Request::Forget { generation } => {
                self.logs.retain(|(g, ..)| *g != generation);
                None
            }
            Request::Score {
                job,
                generation,
                config_json,
            } => Some(self.score(job, generation, &config_json)),
            Request::Run {
                job,
                generation,
                wheel,
                config_json,
            } => Some(self.run(job, generation, wheel, &config_json)),
            Request::Parse {
                job,
                name,
                input,
                dbcs,
            } => Some(parse(job, &name, input, &dbcs)),
            Request::Export {
                job,
                generation,
                config_json,
                format,
                with_truth,
            } => Some(self.export(job, generation, &config_json, (format, with_truth))),
        }
    }

    fn run(&self, job: u32, generation: u32, wheel: Wheel, json: &str) -> Reply {
        let (_, log, truth) = or_answer!(job, self.held(generation));
        let config = or_answer!(job, roadid_io::read_config(json, "the worker's job"));
        let (series, skipped) = or_answer!(job, analyse_wheel(log, &config, wheel));
        // Beside the series, in parallel with the other worker, not on the page.
        let parts = WheelParts::new(&series, &log.time_s, &config.roads, truth, wheel);
        Reply::Result {
            job,
            wheel,
            metrics: Some(Box::new(wheel_metrics(&parts))),
            series: Box::new(series),
            skipped,
        }
    }

    /// The held log's file in `format`, with its truth when `with_truth` (the marks).
    fn export(
        &self,
        job: u32,
        generation: u32,
        json: &str,
        (format, with_truth): (ExportFormat, bool),
    ) -> Reply {
        let (_, log, truth) = or_answer!(job, self.held(generation));
        let config = or_answer!(job, roadid_io::read_config(json, "the worker's job"));
        let marked = with_truth.then(|| Arc::new(truth.clone()));
        let bytes = if format.in_worker_only() {
            let Some(write) = self.parquet else {
                return failed(job, &ExportFailure::WorkerOnly);
            };
            or_answer!(job, write(log, &config, marked))
        } else {
            or_answer!(job, identification_file(log, &config, format, marked))
        };
        Reply::Exported { job, bytes }
    }

    fn held(&self, generation: u32) -> Result<&(u32, Log, Truth), NotHeld> {
        (self.logs.iter().find(|(g, ..)| *g == generation)).ok_or(NotHeld(generation))
    }

    /// The generations held, oldest first.
    pub fn held_generations(&self) -> Vec<u32> {
        self.logs.iter().map(|(g, ..)| *g).collect()
    }

    fn score(&self, job: u32, generation: u32, json: &str) -> Reply {
        let (_, log, truth) = or_answer!(job, self.held(generation));
        let scored = roadid_tune::ScoredLog {
            name: "the log",
            log,
            truth,
        };
        or_answer!(job, roadid_tune::check_truth(&scored));
        let config = or_answer!(job, roadid_io::read_config(json, "the sweep's cell"));
        let figures = or_answer!(job, roadid_tune::score_log(&scored, &config));
        Reply::Scored { job, figures }
    }
}

/// The pool's worker program: listen, answer, and say when it is listening.
pub fn start() {
    serve(Worker::default());
}

/// The export worker's program (the `roadid-export-worker` binary): the pool's, with the
/// Parquet writer, which only this binary links.
pub fn start_exporting() {
    serve(Worker::with_parquet(identification_parquet));
}

/// Serves `worker`'s answers to the page's requests.
fn serve(mut worker: Worker) {
    use wasm_bindgen::prelude::*;
    console_error_panic_hook::set_once();
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let reply_to = scope.clone();
    let post = move |out: Outgoing| {
        if reply_to
            .post_message_with_transfer(&out.message, &out.transfer)
            .is_err()
        {
            web_sys::console::error_1(&"roadid worker: a reply could not be posted".into());
        }
    };
    let post_ready = post.clone();
    // The page's emptied result buffers, filled again by the next results.
    let mut spares = Spares::default();
    let on_message =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |ev: web_sys::MessageEvent| {
            let data = ev.data();
            spares.receive(&data);
            match Request::decode(&data) {
                Ok(request) => {
                    if let Some(reply) = worker.handle(request) {
                        post(reply.encode_with(&mut spares));
                    }
                }
                Err(e) => web_sys::console::error_1(&e.to_string().into()),
            }
        });
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    // The worker lives as long as the page: its handler is never dropped.
    on_message.forget();
    post_ready(Reply::Ready.encode());
}
