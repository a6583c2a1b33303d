//! The workbench's shared state, given to every panel by context ([`Workbench::provide`],
//! [`use_workbench`]), as leptos's own examples share theirs.
//!
//! Contract:
//! - Four signals are the page's state: the log, the configuration, the runs
//!   ([`crate::domain::run::Runs`]) and the error on show; the plotted wheel and its
//!   zoomed time range, the status line and undo go with them. Panels read them and change them through the methods
//!   here, which keep the rules in one place: an edit goes through the core's validation
//!   ([`Workbench::apply`]), an error keeps what is open, and every change of the log or
//!   the configuration starts a run ([`Workbench::connect`]).
//! - The configuration survives a reload (`localStorage`); an unreadable stored one is
//!   ignored.

use std::sync::Arc;

use leptos::prelude::*;
use roadid_core::Config;
use roadid_io::{read_truth_marks, write_truth_marks, TruthMarks};
use roadid_report::plot::Plotted;

use crate::browser::{files, heap, storage, url};
use crate::domain::channels::Layout;
use crate::domain::history::Undo;
use crate::domain::log::{open_parsed, scenario_log, with_dbc, DbcFile, LoadedLog, DEMO_SCENARIO};
use crate::domain::parameters::{stored_config, STORAGE_KEY};
use crate::domain::run::{RunId, Runs};
use crate::domain::second::{self, Align};
use crate::domain::share;
use crate::domain::truth;
use crate::error::WebError;
use crate::workers::pool::{Analyser, Done, ParseDone};

/// The signals every panel shares. Copy: each is a handle.
#[derive(Clone, Copy)]
pub struct Workbench {
    pub analyser: StoredValue<Analyser, LocalStorage>,
    pub log: RwSignal<Option<Arc<LoadedLog>>>,
    pub config: RwSignal<Config>,
    pub runs: RwSignal<Runs>,
    pub error: RwSignal<Option<WebError>>,
    pub plotted: RwSignal<Plotted>,
    /// The plot's zoomed time range \[s\]; `None`: the whole log. The segment table sets
    /// it too.
    pub view_s: RwSignal<Option<(f64, f64)>>,
    /// The measurement cursors A (click) and B (shift-click) on the plots' time axis.
    pub cursor_a: RwSignal<Option<f64>>,
    pub cursor_b: RwSignal<Option<f64>>,
    /// The channel panels under the plot ([`crate::domain::channels`]), kept in
    /// `localStorage`.
    pub channel_layout: RwSignal<Layout>,
    /// The width the plot and the channel panels are drawn at \[px\]
    /// ([`crate::domain::view::plot_width_px`]).
    pub plot_width: RwSignal<u32>,
    /// The truth marked on the open log ([`crate::domain::truth`]).
    pub marks: RwSignal<TruthMarks>,
    /// A note for the engineer that stays until a log is opened (what a share link did
    /// not bring).
    pub notice: RwSignal<Option<String>>,
    pub status: RwSignal<Option<String>>,
    pub undo: RwSignal<Undo>,
    /// The DBC files given while the page is open: they decode the raw CAN frames of the
    /// logs opened after them.
    pub dbcs: RwSignal<Vec<DbcFile>>,
    /// A second log overlaid on the plot, and how it lines up ([`crate::domain::second`]).
    pub second: RwSignal<Option<Arc<LoadedLog>>>,
    pub second_align: RwSignal<Align>,
    /// Its shift onto the open log's time axis \[s\], found once per change of either log
    /// or of the alignment (a first braking is a search of both logs), not per redraw.
    pub second_shift: Memo<Option<f64>>,
    /// The second log identified with the configuration in use, on the main thread.
    pub second_analysis: RwSignal<Option<Arc<roadid_report::Analysis>>>,
}

/// Where the channel panels are kept.
const LAYOUT_KEY: &str = "roadid.channel-panels";

/// The workbench of the page, as [`Workbench::provide`] gave it.
pub fn use_workbench() -> Workbench {
    expect_context::<Workbench>()
}

impl Workbench {
    /// The page's state on opening: the demo scenario and the stored configuration.
    pub fn new(analyser: Analyser) -> Workbench {
        let demo = scenario_log(DEMO_SCENARIO).ok().map(Arc::new);
        let config = stored_config(storage::load(STORAGE_KEY).as_deref()).unwrap_or_default();
        let log = RwSignal::new(demo);
        let second: RwSignal<Option<Arc<LoadedLog>>> = RwSignal::new(None);
        let second_align = RwSignal::new(Align::Start);
        let second_shift = Memo::new(move |_| {
            let (open, other) = (log.get()?, second.get()?);
            second::shift_s(&open.log, &other.log, second_align.get())
        });
        Workbench {
            analyser: StoredValue::new_local(analyser),
            log,
            undo: RwSignal::new(Undo::new(config.clone())),
            config: RwSignal::new(config),
            runs: RwSignal::new(Runs::default()),
            error: RwSignal::new(None),
            plotted: RwSignal::new(Plotted::One(roadid_core::Wheel::FrontLeft)),
            view_s: RwSignal::new(None),
            cursor_a: RwSignal::new(None),
            cursor_b: RwSignal::new(None),
            plot_width: RwSignal::new(1000),
            channel_layout: RwSignal::new(
                storage::load(LAYOUT_KEY)
                    .and_then(|text| Layout::from_json(&text))
                    .unwrap_or_default(),
            ),
            marks: RwSignal::new(TruthMarks::new()),
            notice: RwSignal::new(None),
            status: RwSignal::new(None),
            dbcs: RwSignal::new(Vec::new()),
            second,
            second_align,
            second_shift,
            second_analysis: RwSignal::new(None),
        }
    }

    /// Reads `file` as the second log (in a worker, as the open log is read) and overlays
    /// it; the open log stays.
    pub fn load_second(self, file: web_sys::File) {
        let name = file.name();
        let config = self.config.get_untracked();
        let mapping = config.clone();
        let open: ParseDone = Box::new(move |parsed| {
            let loaded =
                parsed.and_then(|(parsed, sha256)| open_parsed(&name, parsed, sha256, &mapping));
            match loaded {
                Ok(l) => self.second.set(Some(Arc::new(l))),
                Err(e) => self.fail(e),
            }
        });
        let dbcs = self.dbcs.get_untracked();
        self.analyser
            .with_value(|a| a.parse_file(file, &dbcs, &config, open));
    }

    /// Keeps the second log's identification up to date with the configuration in use.
    fn identify_the_second_log(self) {
        Effect::new(move |_| {
            let config = self.config.get();
            let analysis = self.second.get().and_then(|l| {
                roadid_report::analyse(&l.log, &l.truth, &config)
                    .ok()
                    .map(Arc::new)
            });
            self.second_analysis.set(analysis);
        });
    }

    /// The second log as the plot draws it: its identification, its shift onto the open
    /// log's time axis and its name; `None` without one, or where the alignment's event is
    /// missing from either log.
    pub fn second_overlay(self) -> Option<(Arc<roadid_report::Analysis>, f64, String)> {
        let analysis = self.second_analysis.get()?;
        let shift = self.second_shift.get()?;
        let name = self.second.with(|s| s.as_ref().map(|l| l.source.clone()))?;
        Some((analysis, shift, name))
    }

    /// Gives the workbench to every component below.
    pub fn provide(self) {
        provide_context(self);
    }

    /// Shows `error`; what is open stays.
    pub fn fail(self, error: impl Into<WebError>) {
        self.error.set(Some(error.into()));
    }

    pub fn clear_error(self) {
        self.error.set(None);
    }

    /// Applies a configuration that passed the core's validation, or shows why not; true
    /// if it was applied.
    pub fn apply(self, next: Result<Config, WebError>) -> bool {
        match next {
            Ok(config) => {
                self.clear_error();
                self.config.set(config);
                true
            }
            Err(e) => {
                self.fail(e);
                false
            }
        }
    }

    /// Sets the channel panels, and keeps them for the next visit.
    pub fn set_layout(self, layout: Layout) {
        storage::save(LAYOUT_KEY, &layout.to_json());
        self.channel_layout.set(layout);
    }

    /// Makes `log` the current log, with the truth marks kept for its file, if any.
    pub fn open(self, log: LoadedLog) {
        let roads = self.config.with_untracked(|c| c.roads.clone());
        let stored = (log.sha256.as_deref())
            .and_then(|sha| storage::load(&truth::storage_key(sha)))
            .and_then(|text| read_truth_marks(&text, "the stored marks", &roads).ok());
        let marks = stored.unwrap_or_default();
        let log = truth::marked(log, &marks, &roads);
        self.marks.set(marks);
        self.log.set(Some(Arc::new(log)));
    }

    /// Makes `marks` the open log's truth: checked against the road table, kept for its
    /// file, and scored against from the next run. A refused one is shown and not kept.
    pub fn set_marks(self, marks: TruthMarks) {
        let roads = self.config.with_untracked(|c| c.roads.clone());
        if let Err(e) = marks.check("the marks", &roads) {
            return self.fail(e);
        }
        let Some(log) = self.log.get_untracked() else {
            return;
        };
        if let Some(sha) = &log.sha256 {
            storage::save(&truth::storage_key(sha), &write_truth_marks(&marks));
        }
        self.log.set(Some(Arc::new(truth::marked(
            (*log).clone(),
            &marks,
            &roads,
        ))));
        self.marks.set(marks);
        self.clear_error();
    }

    /// Marks the plot's view (the whole log when it is not zoomed), or with `between_cursors`
    /// the range from cursor A to cursor B, as what is `known`; it wins over the marks it
    /// overlaps.
    pub fn mark_view(self, known: &truth::Known, between_cursors: bool) {
        let Some(log) = self.log.get_untracked() else {
            return;
        };
        let t = &log.log.time_s;
        let span = (
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(0.0),
        );
        let range = if between_cursors {
            match (self.cursor_a.get_untracked(), self.cursor_b.get_untracked()) {
                (Some(a), Some(b)) if a != b => Some((a.min(b), a.max(b))),
                _ => return,
            }
        } else {
            self.view_s.get_untracked()
        };
        let mark = truth::view_mark(range, span, known);
        let marks = self.marks.with_untracked(|m| truth::with_mark(m, mark));
        self.set_marks(marks);
    }

    /// Undoes (or, `back` false, redoes) the last change of the configuration.
    pub fn step(self, back: bool) {
        let target = self
            .undo
            .try_update(|u| if back { u.undo() } else { u.redo() })
            .flatten();
        if let Some(config) = target {
            self.clear_error();
            self.config.set(config);
        }
    }

    /// Reads `file` and opens it as the current log: read and parsed in a Web Worker (the
    /// page stays responsive, and a big MDF4 file is read only in the channels the mapping
    /// uses) with the DBC files given so far, mapped here. (A DBC file goes through
    /// [`Workbench::load_files`].)
    pub fn load_file(self, file: web_sys::File) {
        self.notice.set(None);
        let open = self.opener(file.name(), None, Some(file.clone()));
        let dbcs = self.dbcs.get_untracked();
        let config = self.config.get_untracked();
        self.analyser
            .with_value(|a| a.parse_file(file, &dbcs, &config, open));
    }

    /// Reads the current log's file again with `config`'s mapping (another channel was
    /// chosen for a file read only in its mapped channels) and opens it; `config` becomes
    /// the page's once it has. A failure is shown, and the current log and configuration
    /// stay.
    pub fn reread_with(self, config: Config) {
        let Some(current) = self.log.get_untracked() else {
            return;
        };
        let Some(file) = current.file.clone() else {
            return;
        };
        self.status.set(Some(format!(
            "reading {} again for the channel chosen…",
            current.source
        )));
        let name = current.source.clone();
        let (url, kept) = (current.url.clone(), file.clone());
        let mapping = config.clone();
        let open: ParseDone = Box::new(move |parsed| {
            let loaded = parsed.and_then(|(parsed, sha256)| {
                crate::domain::log::map_file(&name, Arc::new(parsed), Some(sha256), &mapping)
            });
            self.status.set(None);
            match loaded {
                Ok(mut l) => {
                    l.url = url;
                    l.file = Some(kept);
                    self.config.set(mapping);
                    self.open(l);
                    self.clear_error();
                }
                Err(e) => self.fail(e),
            }
        });
        let dbcs = self.dbcs.get_untracked();
        self.analyser
            .with_value(|a| a.parse_file(file, &dbcs, &config, open));
    }

    /// Opens the files chosen or dropped together: the DBC files are read and kept
    /// first, so that they decode the log among them.
    pub fn load_files(self, chosen: Vec<web_sys::File>) {
        let (dbcs, logs): (Vec<_>, Vec<_>) =
            chosen.into_iter().partition(|f| DbcFile::is_dbc(&f.name()));
        leptos::task::spawn_local(async move {
            for file in dbcs {
                match files::read_bytes(file.clone()).await {
                    Ok(bytes) => self.keep_dbc(file.name(), bytes),
                    Err(e) => self.fail(e),
                }
            }
            for file in logs {
                self.load_file(file);
            }
        });
    }

    /// Keeps a DBC file (replacing one of the same name) once it parses; one that does
    /// not parse is shown and not kept.
    fn keep_dbc(self, name: String, bytes: Vec<u8>) {
        match roadid_io::Database::parse(&bytes, &name) {
            Ok(db) => {
                let messages = db.messages.len();
                self.dbcs.update(|d| {
                    *d = with_dbc(
                        d,
                        DbcFile {
                            name: name.clone(),
                            bytes,
                        },
                    )
                });
                self.clear_error();
                self.status.set(Some(format!(
                    "{name}: {messages} messages; it decodes the CAN frames of the logs opened next"
                )));
            }
            Err(e) => self.fail(roadid_io::LogError::from(e)),
        }
    }

    /// What becomes of a parsed file: mapped with the configuration and made the current
    /// log. `url` is where it was fetched from; a file the engineer opened also clears the
    /// error on show.
    fn opener(self, name: String, url: Option<String>, file: Option<web_sys::File>) -> ParseDone {
        Box::new(move |parsed| {
            let loaded = parsed.and_then(|(parsed, sha256)| {
                open_parsed(&name, parsed, sha256, &self.config.get_untracked())
            });
            match loaded {
                Ok(mut l) => {
                    if url.is_none() {
                        self.clear_error();
                    }
                    l.url = url;
                    l.file = file;
                    self.open(l);
                }
                Err(e) => self.fail(e),
            }
        })
    }

    /// Opens what the page's URL names: a share link's state (`#s=`), else `?config=`;
    /// then the log of the share link or of `?log=`. The parameter set comes first, so
    /// the log is mapped with its channel names. Failures show; what is open stays.
    pub fn open_from_url(self) {
        let mut log_url = url::query("log");
        let mut config_url = url::query("config");
        match share::decode(&url::fragment()) {
            Ok(Some(shared)) => {
                self.config.set(shared.config);
                if let Some(panels) = shared.panels {
                    self.set_layout(panels);
                }
                config_url = None;
                if shared.log_url.is_none() && log_url.is_none() {
                    self.notice.set(Some(
                        "the shared parameters are applied; the sender's log did not come with \
                         the link (a log opened from a file stays on its machine): open it here"
                            .into(),
                    ));
                }
                log_url = shared.log_url.or(log_url);
            }
            Ok(None) => {}
            Err(e) => self.fail(e),
        }
        if config_url.is_none() && log_url.is_none() {
            return;
        }
        leptos::task::spawn_local(async move {
            if let Some(at) = config_url {
                let read = self.fetch_config(&at).await;
                if let Err(e) = read {
                    self.fail(e);
                }
            }
            if let Some(at) = log_url {
                if let Err(e) = self.fetch_log(at).await {
                    self.fail(e);
                }
            }
        });
    }

    async fn fetch_config(self, at: &str) -> Result<(), WebError> {
        let bytes = url::fetch_bytes(at, share::MAX_CONFIG_BYTES).await?;
        let text = String::from_utf8(bytes)
            .map_err(|_| WebError::fetch(at, crate::error::FetchFailure::NotText))?;
        let current = self.config.get_untracked();
        let config = roadid_report::html::read_parameter_file(&current, at, &text)?;
        self.config.set(config);
        Ok(())
    }

    async fn fetch_log(self, at: String) -> Result<(), WebError> {
        let name = share::file_name(&at);
        let buffer = url::fetch_buffer(&at, roadid_io::MAX_LOG_BYTES).await?;
        let open = self.opener(name.clone(), Some(at), None);
        let dbcs = self.dbcs.get_untracked();
        self.analyser
            .with_value(|a| a.parse(&name, buffer, &dbcs, open));
        Ok(())
    }

    /// The page's rules over time: the configuration is stored and recorded for undo as it
    /// changes, and every change of the log or the configuration starts a run.
    pub fn connect(self) {
        self.identify_the_second_log();
        Effect::new(move |_| {
            let config = self.config.get();
            // Where storage refuses, the configuration lasts as long as the page.
            storage::save(STORAGE_KEY, &roadid_io::write_config(&config));
            let changed = self.undo.with_untracked(|u| u.current() != &config);
            if changed {
                self.undo.update(|u| {
                    u.observe(&config);
                });
            }
        });
        Effect::new(move |_| {
            let Some(log) = self.log.get() else { return };
            let config = self.config.get();
            self.run(log, config);
        });
    }

    /// Identifies `log` under `config`, the plotted wheel first.
    fn run(self, log: Arc<LoadedLog>, config: Config) {
        self.status.set(Some("identifying…".into()));
        let run = self.runs.try_update(Runs::start).unwrap_or_default();
        let shown = match self.plotted.get_untracked() {
            Plotted::One(wheel) => {
                let previewed = log.clone();
                let call = move |analysis| {
                    self.runs.update(|r| {
                        r.preview(run, wheel, &previewed, analysis);
                    })
                };
                Some((wheel, Box::new(call) as Box<dyn FnOnce(_)>))
            }
            Plotted::AllFour => None,
        };
        let done = self.on_done(run, log.clone());
        self.analyser
            .with_value(|a| a.run(log, config, shown, done));
    }

    /// What a run's end does: the result goes to the runs, the status line says how long
    /// it took, an error shows.
    fn on_done(self, run: RunId, log: Arc<LoadedLog>) -> Done {
        Box::new(move |outcome| match outcome {
            Ok(finished) => {
                let (elapsed_ms, place) = (finished.elapsed_ms, finished.place);
                let analysis = finished.analysis;
                let Some(finish) = self
                    .runs
                    .try_update(|r| r.finish(run, log, analysis))
                    .flatten()
                else {
                    return;
                };
                if finish.new_log {
                    // A new log: the next two edits would grow the heap by an analysis each.
                    let bytes = self.runs.with_untracked(|r| {
                        r.result()
                            .map_or(0, |a| a.wheels.iter().map(|w| w.bytes()).sum::<usize>())
                    });
                    heap::warm(2 * bytes);
                }
                self.status
                    .set(Some(format!("identified in {elapsed_ms:.0} ms, {place}")));
            }
            Err(e) => {
                self.runs.update(|r| r.fail(run));
                self.status.set(None);
                self.fail(e);
            }
        })
    }
}
