//! `roadid batch LOGS... --out DIR`: many logs identified, one result file each, and a
//! `summary.csv` with a row per log and wheel.
//!
//! Contract:
//! - The output directory is created if need be and checked writable before any log is
//!   read. Each log's result is `DIR/STEM.csv` (or `.mf4` with `--format mf4`); a stem
//!   that two logs share gets `-2`, `-3`, … in the order the logs are given.
//! - A log that cannot be read or identified does not stop the batch: its summary row
//!   says `failed` and why, and no result file is left for it. The exit status is 0 when
//!   every log was identified, 1 when some failed (the summary is still written), 2 for a
//!   usage error before any work.
//! - Ctrl-C stops the batch: no new log is started, those in flight finish, and the
//!   summary is written with the logs not done as `interrupted` (exit status 130); a
//!   second Ctrl-C stops at once. A result is written under a temporary name and renamed
//!   once whole, so no half-written result is left under a final name.
//! - `--jobs N` logs are identified at a time (all cores by default); each job holds one
//!   log and its result stream, so memory is bounded by the logs in flight. The summary
//!   lists the logs in the order given, whatever order the jobs finish in.
//! - `DIR/summary.csv` is written at the end, and with `--format parquet`
//!   `DIR/summary.parquet` too, the same rows.
//! - Progress (logs done, rate, time left) goes to stderr on a terminal only.
//! - A log's truth marks, from a `--truth STEM.truth.json` given for it (paired by stem;
//!   one that names no log is a usage error) or else its sidecar beside it, go in its
//!   result file as `road_true` and `mu_max_true`.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use anyhow::anyhow;
use roadid_core::Config;
use roadid_io::Database;
use roadid_results::summary::{push_summary_rows, summary_header, Outcome, WheelSummary};
use roadid_results::{identify_to_file, result_paths, OutputOptions, ResultFormat};

use crate::output::CsvArgs;
use crate::Progress;

/// What a batch is asked to do.
pub struct Batch<'a> {
    pub logs: Vec<PathBuf>,
    pub out: &'a Path,
    pub dbcs: &'a [Database],
    pub config: &'a Config,
    pub format: ResultFormat,
    pub csv: &'a CsvArgs,
    pub jobs: usize,
    /// Truth files given for some of the logs, each `STEM.truth.json` for the log `STEM`.
    pub truth: &'a [PathBuf],
}

/// A batch in which some logs could not be identified (exit status 1); the summary says
/// why.
#[derive(Debug)]
pub struct SomeFailed {
    pub failed: usize,
    pub of: usize,
    pub summary: PathBuf,
}

impl std::fmt::Display for SomeFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} logs could not be identified; {} says why",
            self.failed,
            self.of,
            self.summary.display()
        )
    }
}

impl std::error::Error for SomeFailed {}

/// Runs the batch: an error for what stops it before any work, or [`SomeFailed`] once
/// the summary is written.
pub fn run(batch: &Batch<'_>) -> anyhow::Result<()> {
    let options = batch.csv.options()?;
    if batch.format == ResultFormat::Mf4 {
        batch.csv.refuse_for_mf4(Path::new("--format mf4"))?;
    }
    batch.config.validate()?;
    crate::truth::check_files(batch.truth, &batch.logs)?;
    prepare_directory(batch.out)?;
    let results = result_paths(&batch.logs, batch.out, batch.format);
    let roads: Vec<String> = batch.config.roads.iter().map(|r| r.name.clone()).collect();
    let outcomes: Vec<Mutex<Option<Outcome>>> =
        batch.logs.iter().map(|_| Mutex::default()).collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let stop = stop_on_interrupt();
    let progress = Progress::new("batch", "logs");
    std::thread::scope(|scope| {
        for _ in 0..batch.jobs.clamp(1, batch.logs.len().max(1)) {
            scope.spawn(|| loop {
                if stop.load(Ordering::Relaxed) {
                    break;
                }
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(log) = batch.logs.get(k) else { break };
                let outcome = match identify_one(log, &results[k], batch, &options) {
                    Ok(wheels) => Outcome::Identified {
                        result: results[k].display().to_string(),
                        wheels: Box::new(wheels),
                    },
                    Err(e) => {
                        let _ = fs::remove_file(&results[k]);
                        Outcome::Failed {
                            error: format!("{e:#}"),
                        }
                    }
                };
                if let Ok(mut slot) = outcomes[k].lock() {
                    *slot = Some(outcome);
                }
                progress.update(done.fetch_add(1, Ordering::Relaxed) + 1, batch.logs.len());
            });
        }
    });
    progress.finish();
    let logs: Vec<(String, Outcome)> = batch
        .logs
        .iter()
        .zip(outcomes)
        .map(|(log, outcome)| {
            // A log no job took: the batch was interrupted before it.
            let outcome = outcome.into_inner().ok().flatten();
            let outcome = outcome.unwrap_or(Outcome::Interrupted);
            (log.display().to_string(), outcome)
        })
        .collect();
    let summary = write_summary(batch.out, &logs, &roads, batch.format)?;
    let count = |status: &str| logs.iter().filter(|(_, o)| o.status() == status).count();
    let of = batch.logs.len();
    if stop.load(Ordering::Relaxed) {
        let missing = count("interrupted");
        return Err(Interrupted {
            missing,
            of,
            summary,
        }
        .into());
    }
    match count("failed") {
        0 => Ok(()),
        failed => Err(SomeFailed {
            failed,
            of,
            summary,
        }
        .into()),
    }
}

/// A flag raised by the first Ctrl-C (the jobs then start no new log; those in flight
/// finish); a second Ctrl-C stops at once, with status 130.
fn stop_on_interrupt() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let raised = Arc::clone(&stop);
    let handler = ctrlc::set_handler(move || {
        if raised.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!(
            "\nroadid: batch: interrupted; finishing the logs in flight (Ctrl-C again stops now)"
        );
    });
    if let Err(e) = handler {
        eprintln!("roadid: batch: Ctrl-C will stop at once ({e})");
    }
    stop
}

/// A batch stopped by Ctrl-C (exit status 130): the summary lists the logs not done.
#[derive(Debug)]
pub struct Interrupted {
    pub missing: usize,
    pub of: usize,
    pub summary: PathBuf,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "interrupted: {} of {} logs not identified; {} lists them",
            self.missing,
            self.of,
            self.summary.display()
        )
    }
}

impl std::error::Error for Interrupted {}

/// `DIR/summary.csv`, and with Parquet results `DIR/summary.parquet` too; the CSV's path.
fn write_summary(
    dir: &Path,
    logs: &[(String, Outcome)],
    roads: &[String],
    format: ResultFormat,
) -> anyhow::Result<PathBuf> {
    let csv = dir.join("summary.csv");
    let mut text = summary_header(roads).into_bytes();
    for (log, outcome) in logs {
        push_summary_rows(&mut text, log, roads, outcome);
    }
    fs::write(&csv, text).map_err(|e| anyhow!("{}: {e}", csv.display()))?;
    if format == ResultFormat::Parquet {
        let path = dir.join("summary.parquet");
        let bytes = roadid_results::parquet::write_summary(Vec::new(), logs, roads)
            .map_err(|e| anyhow!("{}: {e}", path.display()))?;
        fs::write(&path, bytes).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    }
    Ok(csv)
}

/// Creates `dir` if need be and proves it writable, before any work.
fn prepare_directory(dir: &Path) -> anyhow::Result<()> {
    fs::create_dir_all(dir)
        .map_err(|e| anyhow!("{}: cannot create the output directory: {e}", dir.display()))?;
    let probe = dir.join(".roadid-write-check");
    fs::write(&probe, b"").map_err(|e| {
        anyhow!(
            "{}: the output directory is not writable: {e}",
            dir.display()
        )
    })?;
    fs::remove_file(&probe).map_err(|e| anyhow!("{}: {e}", probe.display()))?;
    Ok(())
}

/// One log read, identified and written to `result`; its wheels' summaries.
fn identify_one(
    log: &Path,
    result: &Path,
    batch: &Batch<'_>,
    options: &OutputOptions,
) -> anyhow::Result<[WheelSummary; 4]> {
    let given = crate::truth::file_for(log, batch.truth);
    let (mut loaded, marks) = crate::read_log(log, batch.dbcs, batch.config, given)?;
    let options = crate::output::with_marks(options.clone(), &mut loaded, marks.as_deref())?;
    Ok(identify_to_file(
        &loaded.log,
        batch.config,
        batch.format,
        &options,
        result,
    )?)
}
