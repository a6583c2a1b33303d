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
//! - `--jobs N` logs are identified at a time (all cores by default); each job holds one
//!   log and its result stream, so memory is bounded by the logs in flight. The summary
//!   lists the logs in the order given, whatever order the jobs finish in.
//! - Progress (logs done, rate, time left) goes to stderr on a terminal only.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use anyhow::anyhow;
use roadid_core::Config;
use roadid_io::Database;
use roadid_results::summary::{push_summary_rows, summary_header, LogOutcome, WheelSummary};
use roadid_results::{identify_to_file, OutputOptions, ResultFormat};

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
    prepare_directory(batch.out)?;
    let results = result_paths(&batch.logs, batch.out, batch.format);
    let roads: Vec<String> = batch.config.roads.iter().map(|r| r.name.clone()).collect();
    let rows: Vec<Mutex<Vec<u8>>> = batch.logs.iter().map(|_| Mutex::default()).collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let progress = Progress::new("batch", "logs");
    std::thread::scope(|scope| {
        for _ in 0..batch.jobs.clamp(1, batch.logs.len().max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(log) = batch.logs.get(k) else { break };
                let name = log.display().to_string();
                let mut out = Vec::new();
                match identify_one(log, &results[k], batch, &options) {
                    Ok(wheels) => {
                        let result = results[k].display().to_string();
                        let outcome = LogOutcome::Identified {
                            result: &result,
                            wheels: &wheels,
                        };
                        push_summary_rows(&mut out, &name, &roads, &outcome);
                    }
                    Err(e) => {
                        failed.fetch_add(1, Ordering::Relaxed);
                        let _ = fs::remove_file(&results[k]);
                        let error = format!("{e:#}");
                        push_summary_rows(
                            &mut out,
                            &name,
                            &roads,
                            &LogOutcome::Failed { error: &error },
                        );
                    }
                }
                if let Ok(mut slot) = rows[k].lock() {
                    *slot = out;
                }
                progress.update(done.fetch_add(1, Ordering::Relaxed) + 1, batch.logs.len());
            });
        }
    });
    progress.finish();
    let summary = batch.out.join("summary.csv");
    let mut text = summary_header(&roads).into_bytes();
    for row in rows {
        text.extend(row.into_inner().unwrap_or_default());
    }
    fs::write(&summary, text).map_err(|e| anyhow!("{}: {e}", summary.display()))?;
    match failed.into_inner() {
        0 => Ok(()),
        failed => Err(SomeFailed {
            failed,
            of: batch.logs.len(),
            summary,
        }
        .into()),
    }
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

/// Each log's result file: its stem in `dir`, numbered where stems repeat.
fn result_paths(logs: &[PathBuf], dir: &Path, format: ResultFormat) -> Vec<PathBuf> {
    let mut taken = std::collections::HashSet::new();
    logs.iter()
        .map(|log| {
            let stem = log
                .file_stem()
                .map_or("log".into(), |s| s.to_string_lossy().into_owned());
            let mut name = stem.clone();
            let mut n = 1;
            while !taken.insert(name.to_ascii_lowercase()) || name.eq_ignore_ascii_case("summary") {
                n += 1;
                name = format!("{stem}-{n}");
            }
            dir.join(format!("{name}.{}", format.extension()))
        })
        .collect()
}

/// One log read, identified and written to `result`; its wheels' summaries.
fn identify_one(
    log: &Path,
    result: &Path,
    batch: &Batch<'_>,
    options: &OutputOptions,
) -> anyhow::Result<[WheelSummary; 4]> {
    let loaded = crate::load_log_quietly(log, batch.dbcs, batch.config)?;
    Ok(identify_to_file(
        &loaded.log,
        batch.config,
        batch.format,
        options,
        result,
    )?)
}
