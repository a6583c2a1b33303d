//! One Parquet export in a Web Worker of its own, started for it and ended with it: the
//! `roadid-export-worker` binary ([`crate::workers::worker::start_exporting`]). The pool's
//! workers do not link the `parquet` crate's writer (about 0.8 MB of wasm), so the page
//! opens as fast as before; an export loads it once asked for.
//!
//! Contract: [`export_parquet`] calls `done` once, on the main thread, with the bytes the
//! CLI writes for `--out NAME.parquet` (its default options; with `with_truth`, the log's
//! truth as the marks' columns), or with why not (the worker did not start, or answered an
//! error). The worker is ended once it answered.

use std::cell::RefCell;
use std::rc::Rc;

use roadid_core::{Config, Log};
use roadid_io::Truth;
use wasm_bindgen::prelude::*;

use crate::domain::export::ExportFormat;
use crate::error::WebError;
use crate::workers::message::{Reply, Request};

/// A log's identification as a result file's bytes, or why not.
pub type ExportDone = Box<dyn FnOnce(Result<Vec<u8>, WebError>)>;

/// The export worker's script, as trunk names its loader.
pub const EXPORT_WORKER_SCRIPT: &str = "./roadid-export-worker_loader.js";

/// `log`'s identification under `config` as Parquet, made in a worker of its own.
pub fn export_parquet(
    log: &Log,
    truth: &Truth,
    config: &Config,
    with_truth: bool,
    done: ExportDone,
) {
    let Ok(worker) = web_sys::Worker::new(EXPORT_WORKER_SCRIPT) else {
        return done(Err(WebError::WorkerStopped));
    };
    let done = Rc::new(RefCell::new(Some(done)));
    let finish = {
        let (done, worker) = (done.clone(), worker.clone());
        move |result: Result<Vec<u8>, WebError>| {
            worker.terminate();
            if let Some(done) = done.borrow_mut().take() {
                done(result);
            }
        }
    };
    let requests = [
        Request::Log {
            generation: 1,
            log: Box::new(log.clone()),
            truth: Box::new(truth.clone()),
        },
        Request::Export {
            job: 1,
            generation: 1,
            config_json: roadid_io::write_config(config),
            format: ExportFormat::Parquet,
            with_truth,
        },
    ];
    let mut requests = Some(requests);
    let poster = worker.clone();
    let answer = finish.clone();
    let on_message =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |ev: web_sys::MessageEvent| {
            match Reply::decode(&ev.data()) {
                Ok(Reply::Ready) => {
                    for request in requests.take().into_iter().flatten() {
                        let out = request.encode();
                        if poster
                            .post_message_with_transfer(&out.message, &out.transfer)
                            .is_err()
                        {
                            return answer(Err(WebError::WorkerStopped));
                        }
                    }
                }
                Ok(Reply::Exported { bytes, .. }) => answer(Ok(bytes)),
                Ok(Reply::Error { message, .. }) => answer(Err(WebError::Worker(message))),
                Ok(_) => {}
                Err(e) => answer(Err(e.into())),
            }
        });
    let on_error =
        Closure::<dyn FnMut(web_sys::Event)>::new(move |_| finish(Err(WebError::WorkerStopped)));
    worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
    // The handlers live as long as the worker might call them; one pair per export.
    on_message.forget();
    on_error.forget();
}
