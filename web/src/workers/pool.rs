//! Where the identification runs: a pool of Web Workers, or the main thread.
//!
//! Contract:
//! - [`Analyser::run`] identifies a log under a configuration and calls `done` once, on
//!   the main thread, with the assembled [`Analysis`] or an error message. The four
//!   wheels are independent ([`roadid_core::identify_wheel`]), so they are four jobs,
//!   spread over the workers. Each worker computes its wheel's metrics beside the series,
//!   and the analysis carries them, so the page computes none of a run's.
//! - A run can name the wheel on show: that wheel is sent first, and `preview` is called
//!   once with an analysis of that wheel alone (the others empty) as soon as it is in,
//!   before `done` (not at all if it comes in last, or the run falls back to the main
//!   thread). The plot can then redraw while the other wheels are still running.
//! - Latest wins: while a run is in flight, a newer request waits, and replaces any
//!   request that was already waiting (its `done` is dropped, never called). An edit
//!   typed quickly therefore costs one run, not one per keystroke.
//! - A log is sent to each worker once, when it first runs, not once per job. Workers
//!   hold the logs the page still needs (the one identified last, the run's, the
//!   sweep's) and the page tells them to forget the others when it sends a new one.
//! - A new log is copied out for each worker in a task of its own, the first worker's
//!   (the plotted wheel's) first, so that no one task of the page copies a long log for
//!   every worker. Whatever is posted to a worker meanwhile waits behind its log, in order.
//! - [`Analyser::sweep`] scores each (cell, log) pair of a sweep as one job, in
//!   [`sweep_workers`] workers, each with one job at a time; [`Analyser::cancel_sweep`]
//!   sends no more and drops the answers still on their way.
//! - [`Analyser::export`] writes a log's identification as the CLI's CSV or MF4 in the first
//!   worker, which holds the log already, or as its Parquet in a worker started for it
//!   ([`export_worker`]); its bytes come back transferred.
//! - If a worker cannot start (its script is missing, say on a page served without it),
//!   the pool falls back to the main thread for good and says so in [`Finished::place`].
//! - A result's column buffers, once decoded (copied into the page's memory), go back
//!   to the worker that sent them with its next run ([`crate::workers::message::Spares`]):
//!   it fills them rather than fault in fresh memory.
//! - [`Analyser::parse`] reads a file in a worker too: its bytes are transferred there,
//!   parsed and hashed, and the table comes back. [`Analyser::parse_file`] sends the
//!   `File` itself, which the worker reads piece by piece (a big plain MDF4 file only in
//!   its mapped channels): the page never holds its bytes.
//! - The pool is re-entrant by construction: its state changes only inside `Pool::with`,
//!   which queues every callback it owes (a `Call`) and runs them once the pool's borrow
//!   has ended, so a callback may call the pool again.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::{Rc, Weak};
use std::sync::Arc;

use roadid_core::{Config, Wheel};
use roadid_io::ParsedLog;
use roadid_report::{analyse, Analysis, WheelMetrics, WheelSeries};
use roadid_tune::Figures;
use wasm_bindgen::prelude::*;

use crate::domain::export::{identification_file, ExportFormat};
use crate::domain::log::{parse_file, DbcFile, LoadedLog};
use crate::error::{MessageError, WebError};
use crate::workers::export_worker;
use crate::workers::message::{
    log_request, parse_file_request, parse_request, Outgoing, Reply, Request, Spares,
};
use crate::workers::outbox::{Outbox, Pending};

/// The most workers the page starts: each holds its own copy of the logs.
pub const MAX_WORKERS: usize = 8;

/// The worker's loader script, as trunk emits it beside `index.html`.
pub const WORKER_SCRIPT: &str = "./roadid-worker_loader.js";

/// A finished run.
#[derive(Debug, Clone)]
pub struct Finished {
    pub analysis: Analysis,
    /// Wall time from the request to the assembled analysis \[ms\].
    pub elapsed_ms: f64,
    /// Where it ran, for the status line: "in the background (2 workers)", or "on the page
    /// itself (no background workers)" (the main thread).
    pub place: String,
}

pub type Done = Box<dyn FnOnce(Result<Finished, WebError>)>;
/// The wheel on show and what to call with its analysis alone, ahead of the whole run.
pub type Preview = (Wheel, Box<dyn FnOnce(Analysis)>);
/// A parsed file and its SHA-256, or why not.
pub type ParseDone = Box<dyn FnOnce(Result<(ParsedLog, String), WebError>)>;
pub use crate::workers::export_worker::ExportDone;
/// One (cell, log) pair of a sweep scored, by their indexes, or why not.
pub type CellDone = Rc<dyn Fn(usize, usize, Result<Figures, WebError>)>;
/// The four wheels' series, shared by a run's preview and its complete analysis.
type Wheels = [(Arc<WheelSeries>, u64); 4];
/// The four wheels' metrics, where a worker computed them.
type Metrics = [Option<WheelMetrics>; 4];

/// Runs identifications, in workers when it can.
#[derive(Clone)]
pub enum Analyser {
    MainThread,
    Workers(Rc<RefCell<Pool>>),
}

impl Analyser {
    /// A pool of `count` workers loaded from `script`, or the main thread if the browser
    /// refuses to create one.
    pub fn workers(script: &str, count: usize) -> Analyser {
        Pool::spawn(script, count.clamp(1, MAX_WORKERS))
            .map_or(Analyser::MainThread, Analyser::Workers)
    }

    /// How many workers to use here: one per core for a run (at most one per wheel),
    /// and one per core but one for a sweep; at most eight, as each holds its own copy
    /// of the logs.
    pub fn worker_count() -> usize {
        let cores = cores();
        cores
            .clamp(1, 4)
            .max(cores.saturating_sub(1))
            .min(MAX_WORKERS)
    }

    pub fn run(&self, log: Arc<LoadedLog>, config: Config, shown: Option<Preview>, done: Done) {
        match self {
            Analyser::MainThread => done(on_main_thread(&log, &config, now_ms())),
            Analyser::Workers(pool) => {
                let job = Job {
                    log,
                    config,
                    shown,
                    done,
                };
                Pool::with(pool, |p| p.request(job))
            }
        }
    }

    /// Scores `configs` (a sweep's cells) against each log's truth, calling
    /// `done(cell, log, …)` once per pair as results arrive: in [`sweep_workers`]
    /// workers, or here. A new sweep or [`Analyser::cancel_sweep`] drops what is left of
    /// the previous one.
    pub fn sweep(&self, logs: Vec<Arc<LoadedLog>>, configs: Vec<Config>, done: CellDone) {
        match self.pool() {
            Some(pool) => Pool::with(pool, |p| p.sweep(logs, configs, done)),
            None => {
                for (k, config) in configs.iter().enumerate() {
                    for (l, log) in logs.iter().enumerate() {
                        done(k, l, score_here(log, config));
                    }
                }
            }
        }
    }

    /// Stops a sweep: nothing more is sent, and results still on their way are dropped.
    pub fn cancel_sweep(&self) {
        if let Analyser::Workers(pool) = self {
            Pool::with(pool, |p| p.sweep = None);
        }
    }

    /// Parses a file's bytes (CSV or MDF4, raw bus frames decoded with `dbcs`) and hashes
    /// them, in a worker when there is one: a big file then does not freeze the page.
    /// `done` is called once, on the main thread.
    pub fn parse(
        &self,
        name: &str,
        buffer: js_sys::ArrayBuffer,
        dbcs: &[DbcFile],
        done: ParseDone,
    ) {
        match self.pool() {
            Some(pool) => Pool::with(pool, |p| p.parse(name, buffer, dbcs, done)),
            None => done(parse_here(name, &buffer, dbcs)),
        }
    }

    /// Parses a `File` (CSV, MDF4, a CAN trace) in a worker, which reads it piece by piece:
    /// a big plain MDF4 file only in the channels `config`'s mapping uses. Without workers
    /// the file is read whole here, within the log readers' size limit. `done` is called
    /// once, on the main thread.
    pub fn parse_file(
        &self,
        file: web_sys::File,
        dbcs: &[DbcFile],
        config: &Config,
        done: ParseDone,
    ) {
        match self.pool() {
            Some(pool) => {
                let json = roadid_io::write_config(config);
                Pool::with(pool, |p| p.parse_file(&file, &json, dbcs, done));
            }
            None => {
                let name = file.name();
                let dbcs = dbcs.to_vec();
                let failed: Rc<RefCell<Option<ParseDone>>> = Rc::new(RefCell::new(Some(done)));
                let on_error = failed.clone();
                crate::browser::files::read_log_file(
                    file,
                    move |e| {
                        if let Some(done) = on_error.borrow_mut().take() {
                            done(Err(e));
                        }
                    },
                    move |buffer| {
                        if let Some(done) = failed.borrow_mut().take() {
                            done(parse_here(&name, &buffer, &dbcs));
                        }
                    },
                );
            }
        }
    }

    /// `log`'s identification under `config` as the file `roadid identify` writes, made in
    /// a worker (on the main thread without one); `done` is called once, on the main thread.
    /// With `with_truth`, the log's truth (the engineer's marks) goes in the file too.
    pub fn export(
        &self,
        log: &Arc<LoadedLog>,
        config: &Config,
        (format, with_truth): (ExportFormat, bool),
        done: ExportDone,
    ) {
        if format.in_worker_only() {
            return export_worker::export_parquet(&log.log, &log.truth, config, with_truth, done);
        }
        match self.pool() {
            Some(pool) => Pool::with(pool, |p| p.export(log, config, (format, with_truth), done)),
            None => {
                let marked = with_truth.then(|| log.truth.clone());
                let file = identification_file(&log.log, config, format, marked);
                done(file.map_err(WebError::from))
            }
        }
    }

    /// The pool, while its workers run.
    fn pool(&self) -> Option<&Rc<RefCell<Pool>>> {
        match self {
            Analyser::Workers(pool) if !pool.borrow().failed => Some(pool),
            _ => None,
        }
    }
}

fn score_here(log: &LoadedLog, config: &Config) -> Result<Figures, WebError> {
    let scored = log.scored();
    roadid_tune::check_truth(&scored)?;
    Ok(roadid_tune::score_log(&scored, config)?)
}

/// The browser's logical cores (at least one).
fn cores() -> usize {
    web_sys::window()
        .map(|w| w.navigator().hardware_concurrency() as usize)
        .unwrap_or(1)
        .max(1)
}

/// How many workers a sweep uses: one per core but one, which the page keeps, and at
/// most the pool's.
pub fn sweep_workers(pool_size: usize) -> usize {
    cores().saturating_sub(1).clamp(1, pool_size.max(1))
}

fn parse_here(
    name: &str,
    buffer: &js_sys::ArrayBuffer,
    dbcs: &[DbcFile],
) -> Result<(ParsedLog, String), WebError> {
    let bytes = js_sys::Uint8Array::new(buffer).to_vec();
    Ok(parse_file(name, bytes, dbcs)?)
}

fn now_ms() -> f64 {
    js_sys::Date::now()
}

/// The four wheels identified here, on the main thread.
fn on_main_thread(log: &LoadedLog, config: &Config, started: f64) -> Result<Finished, WebError> {
    let analysis = analyse(&log.log, &log.truth, config)?;
    Ok(Finished {
        analysis,
        elapsed_ms: now_ms() - started,
        place: "on the page itself (no background workers)".into(),
    })
}

/// The analysis of the wheels in, with the metrics the workers computed beside them.
fn assemble(log: &LoadedLog, config: &Config, wheels: Wheels, metrics: Metrics) -> Analysis {
    let mut analysis = Analysis::assemble(&log.axes, &log.truth, config, wheels);
    for (wheel, m) in Wheel::ALL.into_iter().zip(metrics) {
        if let Some(m) = m {
            analysis.set_metrics(wheel, m);
        }
    }
    analysis
}

struct Job {
    log: Arc<LoadedLog>,
    config: Config,
    shown: Option<Preview>,
    done: Done,
}

/// The order a run sends its wheels in: the one on show first, then the others in order.
pub fn run_order(shown: Option<Wheel>) -> [Wheel; 4] {
    let mut order = Wheel::ALL;
    if let Some(at) = shown.and_then(|w| order.iter().position(|&o| o == w)) {
        order[..=at].rotate_right(1);
    }
    order
}

struct Running {
    id: u32,
    job: Job,
    started: f64,
    wheels: [Option<(Arc<WheelSeries>, u64)>; 4],
    metrics: Metrics,
}

/// A sweep in flight: its logs (and their generations in the workers), its cells'
/// configurations, the (cell, log) pairs still to send, and per job in flight the pair
/// and the worker.
struct Sweep {
    logs: Vec<(Arc<LoadedLog>, u32)>,
    configs: Vec<String>,
    queue: VecDeque<(usize, usize)>,
    in_flight: Vec<InFlight>,
    done: CellDone,
}

struct InFlight {
    job: u32,
    cell: usize,
    log: usize,
    slot: usize,
}

/// A callback the pool owes, run once its borrow has ended ([`Pool::with`]).
enum Call {
    Done(Done, Result<Finished, WebError>),
    Preview(Box<dyn FnOnce(Analysis)>, Analysis),
    Parsed(ParseDone, Result<(ParsedLog, String), WebError>),
    Cell(CellDone, usize, usize, Result<Figures, WebError>),
    Exported(ExportDone, Result<Vec<u8>, WebError>),
    /// A run no worker will answer: it runs here, on the main thread.
    Here(Job),
}

impl Call {
    fn run(self) {
        match self {
            Call::Done(done, result) => done(result),
            Call::Preview(call, analysis) => call(analysis),
            Call::Parsed(done, result) => done(result),
            Call::Cell(done, cell, log, result) => done(cell, log, result),
            Call::Exported(done, result) => done(result),
            Call::Here(job) => (job.done)(on_main_thread(&job.log, &job.config, now_ms())),
        }
    }
}

struct Slot {
    worker: web_sys::Worker,
    ready: bool,
    outbox: Outbox,
    /// The buffers of this worker's results, emptied, for its next run.
    spares: Spares,
}

impl Slot {
    /// Posts `out` to the worker now; false if the post failed (no reply will come).
    fn post_now(&self, out: &Outgoing) -> bool {
        self.worker
            .post_message_with_transfer(&out.message, &out.transfer)
            .is_ok()
    }
}

/// The workers and the one run in flight.
pub struct Pool {
    slots: Vec<Slot>,
    /// The logs the workers hold, by generation, oldest first.
    shipped: Vec<(u32, Arc<LoadedLog>)>,
    /// The log identified last: kept in the workers for the next edit.
    current: Option<Arc<LoadedLog>>,
    generation: u32,
    next_id: u32,
    running: Option<Running>,
    waiting: Option<Job>,
    /// Files being parsed, by job number.
    parsing: Vec<(u32, ParseDone)>,
    exporting: Vec<(u32, ExportDone)>,
    sweep: Option<Sweep>,
    failed: bool,
    /// The callbacks owed, run when the pool is released.
    calls: Vec<Call>,
    /// The pool itself, for the tasks it schedules.
    me: Weak<RefCell<Pool>>,
    /// The handlers, kept alive as long as the pool.
    _handlers: Vec<Closure<dyn FnMut(JsValue)>>,
}

impl Pool {
    /// Changes the pool by `change`, then runs the callbacks it owes, with the pool
    /// released: the one way in, so that a callback may call the pool again.
    fn with(pool: &Rc<RefCell<Pool>>, change: impl FnOnce(&mut Pool)) {
        let calls = {
            let mut p = pool.borrow_mut();
            change(&mut p);
            std::mem::take(&mut p.calls)
        };
        for call in calls {
            call.run();
        }
    }

    fn spawn(script: &str, count: usize) -> Option<Rc<RefCell<Pool>>> {
        let pool = Rc::new_cyclic(|me| {
            RefCell::new(Pool {
                me: me.clone(),
                slots: Vec::new(),
                shipped: Vec::new(),
                current: None,
                generation: 0,
                next_id: 0,
                running: None,
                waiting: None,
                parsing: Vec::new(),
                exporting: Vec::new(),
                sweep: None,
                failed: false,
                calls: Vec::new(),
                _handlers: Vec::new(),
            })
        });
        for index in 0..count {
            let worker = web_sys::Worker::new(script).ok()?;
            let handlers = [on_message(&pool, index), on_error(&pool)];
            worker.set_onmessage(Some(handlers[0].as_ref().unchecked_ref()));
            worker.set_onerror(Some(handlers[1].as_ref().unchecked_ref()));
            Pool::with(&pool, |p| {
                p._handlers.extend(handlers);
                p.slots.push(Slot {
                    worker,
                    ready: false,
                    outbox: Outbox::default(),
                    spares: Spares::default(),
                });
            });
        }
        Some(pool)
    }

    fn request(&mut self, job: Job) {
        if self.failed {
            self.calls.push(Call::Here(job));
        } else if self.running.is_some() {
            self.waiting = Some(job);
        } else {
            self.start(job);
            self.run_unanswered();
        }
    }

    /// If a post failed, no worker will answer the run in flight: it runs here.
    fn run_unanswered(&mut self) {
        if self.failed {
            if let Some(r) = self.running.take() {
                self.calls.push(Call::Here(r.job));
            }
        }
    }

    fn parse(
        &mut self,
        name: &str,
        buffer: js_sys::ArrayBuffer,
        dbcs: &[DbcFile],
        done: ParseDone,
    ) {
        self.send_parse(done, |id| parse_request(id, name, &buffer, dbcs));
    }

    fn parse_file(
        &mut self,
        file: &web_sys::File,
        config_json: &str,
        dbcs: &[DbcFile],
        done: ParseDone,
    ) {
        self.send_parse(done, |id| parse_file_request(id, file, config_json, dbcs));
    }

    /// Sends the parse request `request` makes for a new job number to the last worker
    /// (the first ones take wheels 0 and 1 of a run); `done` gets its answer.
    fn send_parse(&mut self, done: ParseDone, request: impl FnOnce(u32) -> Outgoing) {
        self.next_id += 1;
        let id = self.next_id;
        self.parsing.push((id, done));
        let last = self.slots.len().saturating_sub(1);
        self.send(last, request(id));
    }

    /// The generation of `log` in the workers, sending it to them if it is new; the
    /// workers then forget every log the page no longer needs.
    fn ship(&mut self, log: &Arc<LoadedLog>) -> u32 {
        if let Some((g, _)) = self.shipped.iter().find(|(_, l)| Arc::ptr_eq(l, log)) {
            return *g;
        }
        let needed = self.needed();
        let (keep, forget): (Vec<_>, Vec<_>) = std::mem::take(&mut self.shipped)
            .into_iter()
            .partition(|(_, l)| needed.iter().any(|n| Arc::ptr_eq(n, l)));
        self.shipped = keep;
        self.generation += 1;
        let g = self.generation;
        for i in 0..self.slots.len() {
            for (generation, _) in &forget {
                let generation = *generation;
                // A log still waiting to be copied out is dropped, not sent and forgotten.
                let unsent = (self.slots.get_mut(i))
                    .is_some_and(|slot| slot.outbox.drop_unsent_log(generation));
                if !unsent {
                    self.post(i, Request::Forget { generation });
                }
            }
            // Each worker gets its own copy, one worker per task, the first (the plotted
            // wheel's) first; whatever is posted to it meanwhile waits behind it.
            if let Some(slot) = self.slots.get_mut(i) {
                slot.outbox.push(Pending::Log(g, log.clone()));
            }
            self.flush_later(i);
        }
        self.shipped.push((g, log.clone()));
        g
    }

    /// Flushes worker `index`'s outbox in a task of its own.
    fn flush_later(&self, index: usize) {
        let me = self.me.clone();
        leptos::prelude::set_timeout(
            move || {
                if let Some(pool) = me.upgrade() {
                    Pool::with(&pool, |p| {
                        p.flush(index);
                        p.run_unanswered();
                    });
                }
            },
            std::time::Duration::ZERO,
        );
    }

    /// Posts what waits for worker `index`, if it is listening: messages up to and with
    /// the first log, then, if more waits, the rest in a later task.
    fn flush(&mut self, index: usize) {
        let Some(slot) = self.slots.get_mut(index).filter(|s| s.ready) else {
            return;
        };
        let (batch, more) = slot.outbox.next_batch();
        for pending in batch {
            let out = match pending {
                Pending::Message(out) => out,
                Pending::Log(g, log) => log_request(g, &log.log, &log.truth),
            };
            if !slot.post_now(&out) {
                // No reply will come: see `request`.
                self.failed = true;
            }
        }
        if more {
            self.flush_later(index);
        }
    }

    /// The logs the workers must keep: the last identified, the run's and the waiting
    /// one's, and the sweep's.
    fn needed(&self) -> Vec<Arc<LoadedLog>> {
        let runs = [
            self.current.as_ref(),
            self.running.as_ref().map(|r| &r.job.log),
            self.waiting.as_ref().map(|j| &j.log),
        ];
        let sweep = self
            .sweep
            .iter()
            .flat_map(|s| s.logs.iter().map(|(l, _)| l));
        runs.into_iter().flatten().chain(sweep).cloned().collect()
    }

    fn sweep(&mut self, logs: Vec<Arc<LoadedLog>>, configs: Vec<Config>, done: CellDone) {
        let slots = sweep_workers(self.slots.len());
        let queue = (0..configs.len())
            .flat_map(|c| (0..logs.len()).map(move |l| (c, l)))
            .collect();
        self.sweep = Some(Sweep {
            logs: logs.iter().map(|l| (l.clone(), 0)).collect(),
            configs: configs.iter().map(roadid_io::write_config).collect(),
            queue,
            in_flight: Vec::new(),
            done,
        });
        for (k, log) in logs.iter().enumerate() {
            let g = self.ship(log);
            if let Some(s) = self.sweep.as_mut() {
                s.logs[k].1 = g;
            }
        }
        for slot in 0..slots {
            self.next_cell(slot);
        }
    }
    /// Sends the sweep's next (cell, log) pair to worker `slot`, if any is left.
    fn next_cell(&mut self, slot: usize) {
        self.next_id += 1;
        let job = self.next_id;
        let Some(sweep) = self.sweep.as_mut() else {
            return;
        };
        let Some((cell, log)) = sweep.queue.pop_front() else {
            return;
        };
        sweep.in_flight.push(InFlight {
            job,
            cell,
            log,
            slot,
        });
        let request = Request::Score {
            job,
            generation: sweep.logs[log].1,
            config_json: sweep.configs[cell].clone(),
        };
        self.post(slot, request);
    }

    /// A sweep's job came back: its callback, and the worker's next job.
    fn cell_done(&mut self, job: u32, result: Result<Figures, WebError>) {
        let Some(sweep) = self.sweep.as_mut() else {
            return;
        };
        let Some(at) = sweep.in_flight.iter().position(|f| f.job == job) else {
            return;
        };
        let InFlight {
            cell, log, slot, ..
        } = sweep.in_flight.remove(at);
        self.calls
            .push(Call::Cell(sweep.done.clone(), cell, log, result));
        self.next_cell(slot);
    }
    fn start(&mut self, job: Job) {
        let started = now_ms();
        let generation = self.ship(&job.log);
        self.current = Some(job.log.clone());
        self.next_id += 1;
        let id = self.next_id;
        let config_json = roadid_io::write_config(&job.config);
        let order = run_order(job.shown.as_ref().map(|(w, _)| *w));
        for (k, wheel) in order.into_iter().enumerate() {
            let request = Request::Run {
                job: id,
                generation,
                wheel,
                config_json: config_json.clone(),
            };
            let slot = k % self.run_slots();
            let out = request.encode();
            if let Some(s) = self.slots.get_mut(slot) {
                s.spares.attach(&out);
            }
            self.send(slot, out);
        }
        self.running = Some(Running {
            id,
            job,
            started,
            wheels: Default::default(),
            metrics: Default::default(),
        });
    }

    /// The workers a run uses: one per wheel at most.
    fn run_slots(&self) -> usize {
        self.slots.len().clamp(1, Wheel::ALL.len())
    }

    fn post(&mut self, index: usize, request: Request) {
        self.send(index, request.encode());
    }

    fn send(&mut self, index: usize, out: Outgoing) {
        let Some(slot) = self.slots.get_mut(index) else {
            return;
        };
        if slot.ready && slot.outbox.is_empty() {
            if !slot.post_now(&out) {
                // No reply will come: see `request`.
                self.failed = true;
            }
        } else {
            slot.outbox.push(Pending::Message(out));
        }
    }

    fn receive(&mut self, index: usize, reply: Result<Reply, MessageError>) {
        match reply {
            Ok(Reply::Ready) => {
                self.ready(index);
                self.run_unanswered();
            }
            Ok(Reply::Result {
                job,
                wheel,
                series,
                skipped,
                metrics,
            }) => self.wheel_in(job, wheel, (*series, skipped), metrics.map(|m| *m)),
            Ok(Reply::Parsed {
                job,
                parsed,
                sha256,
            }) => {
                if let Some(done) = take(&mut self.parsing, job) {
                    self.calls.push(Call::Parsed(done, Ok((*parsed, sha256))));
                }
            }
            Ok(Reply::Scored { job, figures }) => self.cell_done(job, Ok(figures)),
            Ok(Reply::Exported { job, bytes }) => {
                if let Some(done) = take(&mut self.exporting, job) {
                    self.calls.push(Call::Exported(done, Ok(bytes)));
                }
            }
            Ok(Reply::Error { job, message }) => self.job_failed(job, WebError::Worker(message)),
            Err(e) => {
                if let Some(r) = self.running.take() {
                    self.end_run(r.job.done, Err(e.into()));
                }
            }
        }
    }

    /// One wheel of the run in flight is in: the preview if it is the wheel on show,
    /// the whole result if it is the last.
    fn wheel_in(
        &mut self,
        job: u32,
        wheel: Wheel,
        series: (WheelSeries, u64),
        metrics: Option<WheelMetrics>,
    ) {
        let Some(running) = self.running.as_mut().filter(|r| r.id == job) else {
            return;
        };
        let w = wheel.index();
        running.wheels[w] = Some((Arc::new(series.0), series.1));
        running.metrics[w] = metrics;
        if running.wheels.iter().any(Option::is_none) {
            if let Some((_, call)) = running.job.shown.take_if(|(shown, _)| *shown == wheel) {
                let (mut wheels, mut metrics): (Wheels, Metrics) = Default::default();
                wheels[w] = running.wheels[w].clone().unwrap_or_default();
                metrics[w] = running.metrics[w].clone();
                let analysis = assemble(&running.job.log, &running.job.config, wheels, metrics);
                self.calls.push(Call::Preview(call, analysis));
            }
            return;
        }
        let count = self.run_slots();
        if let Some(r) = self.running.take() {
            let wheels = r.wheels.map(Option::unwrap_or_default);
            let place = format!(
                "in the background ({count} worker{})",
                if count == 1 { "" } else { "s" }
            );
            let result = Finished {
                analysis: assemble(&r.job.log, &r.job.config, wheels, r.metrics),
                elapsed_ms: now_ms() - r.started,
                place,
            };
            self.end_run(r.job.done, Ok(result));
        }
    }

    /// Job `job` failed in a worker: a sweep's cell, a file's parse or the run's.
    fn job_failed(&mut self, job: u32, error: WebError) {
        let is_cell =
            (self.sweep.as_ref()).is_some_and(|s| s.in_flight.iter().any(|f| f.job == job));
        if is_cell {
            self.cell_done(job, Err(error));
        } else if let Some(done) = take(&mut self.parsing, job) {
            self.calls.push(Call::Parsed(done, Err(error)));
        } else if let Some(done) = take(&mut self.exporting, job) {
            self.calls.push(Call::Exported(done, Err(error)));
        } else if let Some(r) = self.running.take_if(|r| r.id == job) {
            self.end_run(r.job.done, Err(error));
        }
    }

    /// The run in flight ended: its callback, then the request that waited behind it.
    fn end_run(&mut self, done: Done, result: Result<Finished, WebError>) {
        self.calls.push(Call::Done(done, result));
        if let Some(job) = self.waiting.take() {
            self.request(job);
        }
    }

    /// Sends `log`'s export under `config` to the first worker.
    fn export(
        &mut self,
        log: &Arc<LoadedLog>,
        config: &Config,
        (format, with_truth): (ExportFormat, bool),
        done: ExportDone,
    ) {
        let generation = self.ship(log);
        self.next_id += 1;
        let job = self.next_id;
        self.exporting.push((job, done));
        let config_json = roadid_io::write_config(config);
        self.post(
            0,
            Request::Export {
                job,
                generation,
                config_json,
                format,
                with_truth,
            },
        );
    }

    fn ready(&mut self, index: usize) {
        let Some(slot) = self.slots.get_mut(index) else {
            return;
        };
        slot.ready = true;
        self.flush(index);
    }

    /// A worker could not start: every run from now on is on the main thread.
    fn fail(&mut self) {
        if self.failed {
            return;
        }
        self.failed = true;
        for slot in &self.slots {
            slot.worker.terminate();
        }
        if let Some(s) = self.sweep.take() {
            let pairs =
                (s.in_flight.iter().map(|f| (f.cell, f.log))).chain(s.queue.iter().copied());
            for (cell, log) in pairs {
                self.calls.push(Call::Cell(
                    s.done.clone(),
                    cell,
                    log,
                    Err(WebError::WorkerStopped),
                ));
            }
        }
        // The files were handed to the worker and are gone from the page.
        for (_, done) in std::mem::take(&mut self.parsing) {
            self.calls
                .push(Call::Parsed(done, Err(WebError::WorkerStoppedReading)));
        }
        for (_, done) in std::mem::take(&mut self.exporting) {
            self.calls
                .push(Call::Exported(done, Err(WebError::WorkerStopped)));
        }
        web_sys::console::warn_1(
            &"roadid: the Web Worker could not start; identifying on the main thread".into(),
        );
        let running = self.running.take().map(|r| r.job);
        for job in running.into_iter().chain(self.waiting.take()) {
            self.request(job);
        }
    }
}

/// Worker `index`'s message handler: the reply into the pool, its buffers kept for the
/// worker's next run.
fn on_message(pool: &Rc<RefCell<Pool>>, index: usize) -> Closure<dyn FnMut(JsValue)> {
    let pool = Rc::downgrade(pool);
    Closure::new(move |ev: JsValue| {
        let data = ev
            .dyn_ref::<web_sys::MessageEvent>()
            .map(|e| e.data())
            .unwrap_or(JsValue::UNDEFINED);
        if let Some(pool) = pool.upgrade() {
            let reply = Reply::decode(&data);
            Pool::with(&pool, |p| {
                // Copied out: the buffers go back to the worker with its next run.
                if let Some(slot) = p.slots.get_mut(index) {
                    slot.spares.reclaim_result(&data);
                }
                p.receive(index, reply);
            });
        }
    })
}

/// A worker's error handler: the pool falls back to the main thread.
fn on_error(pool: &Rc<RefCell<Pool>>) -> Closure<dyn FnMut(JsValue)> {
    let pool = Rc::downgrade(pool);
    Closure::new(move |ev: JsValue| {
        if let Some(e) = ev.dyn_ref::<web_sys::Event>() {
            e.prevent_default();
        }
        if let Some(pool) = pool.upgrade() {
            Pool::with(&pool, Pool::fail);
        }
    })
}

/// The callback of job `job` in `pending`, taken out.
fn take<T>(pending: &mut Vec<(u32, T)>, job: u32) -> Option<T> {
    let at = pending.iter().position(|(id, _)| *id == job)?;
    Some(pending.remove(at).1)
}
