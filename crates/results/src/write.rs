//! A log's identification written to a result file as it is computed: CSV, Parquet or
//! MF4, for `roadid identify`, `roadid batch` and the Python package's fleet runs alike.
//!
//! Contract:
//! - [`ResultFormat::of`] tells the format by a file's extension (`.parquet`, `.mf4`,
//!   else CSV).
//! - [`write_csv`] and [`write_parquet`] run the estimator on a thread of its own, which
//!   hands the writer blocks of samples through a bounded channel: identification and
//!   formatting overlap on two cores, and memory stays at a few blocks whatever the log's
//!   length. Each sample's estimates are also shown to `observe`.
//! - [`write_file`] writes under a temporary name and renames the file once whole; a
//!   path that is not a file (`/dev/null`, a named pipe, a terminal) is written in place,
//!   never replaced, and a symbolic link's target is the file renamed over.
//! - [`identify_to_file`] writes one log's result file and gives each wheel's
//!   [`WheelSummary`]: one job of a batch, a pure function of (log, configuration).
//! - Errors are [`WriteError`]s: the configuration, the file, the writer.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use roadid_core::{identify_log, Config, ConfigError, Log, Wheel, WheelEstimate, WheelTotals};
use thiserror::Error;

use crate::csv::{CsvFormat, CsvRows, RepeatedText};
use crate::rows::OutputOptions;
use crate::summary::{WheelSummary, WheelTally};

/// A result file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResultFormat {
    Csv,
    Mf4,
    #[cfg(feature = "parquet")]
    Parquet,
}

impl ResultFormat {
    /// The format a file's extension names: `.mf4`, `.parquet`, or CSV.
    pub fn of(path: &Path) -> ResultFormat {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        ext.as_deref()
            .and_then(|e| e.parse().ok())
            .unwrap_or(ResultFormat::Csv)
    }

    /// The format's file extension.
    pub fn extension(self) -> &'static str {
        match self {
            ResultFormat::Csv => "csv",
            ResultFormat::Mf4 => "mf4",
            #[cfg(feature = "parquet")]
            ResultFormat::Parquet => "parquet",
        }
    }
}

impl std::str::FromStr for ResultFormat {
    type Err = WriteError;

    /// `csv`, `mf4` or `parquet`, in any case.
    fn from_str(s: &str) -> Result<Self, WriteError> {
        match s.to_ascii_lowercase().as_str() {
            "csv" => Ok(ResultFormat::Csv),
            "mf4" => Ok(ResultFormat::Mf4),
            #[cfg(feature = "parquet")]
            "parquet" => Ok(ResultFormat::Parquet),
            _ => Err(WriteError::UnknownFormat(s.to_string())),
        }
    }
}

#[derive(Debug, Error)]
pub enum WriteError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{file}: {source}")]
    File {
        file: String,
        source: std::io::Error,
    },
    #[error(transparent)]
    Io(#[from] std::io::Error),
    #[cfg(feature = "parquet")]
    #[error("Parquet: {0}")]
    Parquet(#[from] parquet::errors::ParquetError),
    #[error("the estimator stopped unexpectedly")]
    EstimatorStopped,
    #[error("no result format {0:?}; the formats are csv, mf4 and parquet")]
    UnknownFormat(String),
}

/// Where each block of samples' estimates goes (its first sample, its estimates): a
/// writer, which may fail.
type Take<'a> = dyn FnMut(usize, Vec<[WheelEstimate; 4]>) -> Result<(), WriteError> + 'a;

/// Samples per block handed from the estimator to the writer.
const BLOCK: usize = 4096;

/// `log`'s identification as CSV into `w`; each wheel's totals (flag counts, torque
/// timing). The rows kept are chosen sample by sample on this thread; blocks of them are
/// formatted on one thread per core and written in order.
pub fn write_csv(
    log: &Log,
    config: &Config,
    options: OutputOptions,
    w: &mut dyn Write,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> Result<[WheelTotals; 4], WriteError> {
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    let CsvRows {
        format, mut filter, ..
    } = CsvRows::new(options, &roads, log.len());
    let mut header = Vec::new();
    format.header(&mut header);
    w.write_all(&header)?;
    let formatters = std::thread::available_parallelism()
        .map_or(1, usize::from)
        .clamp(1, 4);
    let (jobs, queue) = mpsc::sync_channel::<Job>(2 * formatters);
    let queue = std::sync::Mutex::new(queue);
    let (formatted, done) = mpsc::channel::<(usize, Vec<u8>)>();
    std::thread::scope(|scope| {
        for _ in 0..formatters {
            let (queue, formatted, format) = (&queue, formatted.clone(), &format);
            scope.spawn(move || format_jobs(queue, &formatted, format, &log.time_s));
        }
        drop(formatted);
        let mut order = InOrder::default();
        let mut seq = 0;
        let totals = identify_in_blocks(log, config, &mut |start, block| {
            let keep = block
                .iter()
                .enumerate()
                .map(|(k, e)| {
                    observe(start + k, e);
                    filter.keep(start + k, e)
                })
                .collect();
            let job = Job {
                seq,
                start,
                block,
                keep,
            };
            jobs.send(job).map_err(|_| WriteError::EstimatorStopped)?;
            seq += 1;
            order.take(done.try_iter(), w)
        });
        drop(jobs);
        let totals = totals?;
        order.take(done.iter(), w)?;
        Ok(totals)
    })
}

/// A block of samples to format: its place in the output, its first sample, the
/// estimates and which wheels' rows are kept.
struct Job {
    seq: usize,
    start: usize,
    block: Vec<[WheelEstimate; 4]>,
    keep: Vec<[bool; 4]>,
}

/// A formatter thread: jobs from the queue until it closes, each block's text sent back.
fn format_jobs(
    queue: &std::sync::Mutex<mpsc::Receiver<Job>>,
    formatted: &mpsc::Sender<(usize, Vec<u8>)>,
    format: &CsvFormat,
    time_s: &[f64],
) {
    loop {
        let job = match queue.lock() {
            Ok(queue) => queue.recv(),
            Err(_) => return,
        };
        let Ok(job) = job else { return };
        let mut out = Vec::with_capacity(job.block.len() * 4 * 128);
        // A block's first rows format every number; the rest copy the repeated ones.
        let mut repeated = RepeatedText::default();
        for (k, (e, keep)) in job.block.iter().zip(&job.keep).enumerate() {
            let i = job.start + k;
            format.sample(&mut out, (i, time_s[i]), e, *keep, &mut repeated);
        }
        if formatted.send((job.seq, out)).is_err() {
            return;
        }
    }
}

/// Formatted blocks as they come, written in their order.
#[derive(Default)]
struct InOrder {
    next: usize,
    waiting: std::collections::BTreeMap<usize, Vec<u8>>,
}

impl InOrder {
    fn take(
        &mut self,
        blocks: impl Iterator<Item = (usize, Vec<u8>)>,
        w: &mut dyn Write,
    ) -> Result<(), WriteError> {
        for (seq, bytes) in blocks {
            self.waiting.insert(seq, bytes);
            while let Some(bytes) = self.waiting.remove(&self.next) {
                w.write_all(&bytes)?;
                self.next += 1;
            }
        }
        Ok(())
    }
}

/// `log`'s identification as Parquet into `w`; each wheel's totals (flag counts, torque
/// timing).
#[cfg(feature = "parquet")]
pub fn write_parquet<W: Write + Send>(
    log: &Log,
    config: &Config,
    options: &OutputOptions,
    w: W,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> Result<[WheelTotals; 4], WriteError> {
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    let mut rows = crate::parquet::ParquetRows::new(options, &roads, log.len(), w)?;
    let totals = identify_in_blocks(log, config, &mut |start, block| {
        for (k, e) in block.iter().enumerate() {
            observe(start + k, e);
            rows.sample(start + k, log.time_s[start + k], e)?;
        }
        Ok(())
    })?;
    rows.finish()?;
    Ok(totals)
}

/// `log`'s identification as Parquet's bytes, on this thread: the bytes [`write_parquet`]
/// writes with the same options (it runs the estimator on a thread of its own), for the
/// browser, which has one.
#[cfg(feature = "parquet")]
pub fn identification_parquet(
    log: &Log,
    config: &Config,
    options: &OutputOptions,
) -> Result<Vec<u8>, WriteError> {
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    let mut rows = crate::parquet::ParquetRows::new(options, &roads, log.len(), Vec::new())?;
    let mut failed = None;
    identify_log(log, config, |i, e| {
        if failed.is_none() {
            failed = rows.sample(i, log.time_s[i], e).err();
        }
    })?;
    match failed {
        Some(e) => Err(e.into()),
        None => Ok(rows.finish()?),
    }
}

/// `log`'s identification as `format` into the file at `path` (options shape CSV and
/// Parquet); each wheel's totals (flag counts, torque timing). The file is written under
/// a temporary name ([`partial_path`]) and renamed to `path` once whole: a write that
/// fails leaves nothing under the final name, and no temporary file. A `path` that exists
/// and is not a file (a device such as `/dev/null`, a named pipe) is written straight
/// into: a rename would replace it (as root, `/dev/null` itself) with a regular file.
/// Through a symbolic link, the link's target is written and renamed over; the link
/// stays.
pub fn write_file(
    log: &Log,
    config: &Config,
    format: ResultFormat,
    options: &OutputOptions,
    path: &Path,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> Result<[WheelTotals; 4], WriteError> {
    // `/dev/stdout` and `/proc/self/fd/N` name whatever a descriptor is, even a file:
    // written into, so that the shell's redirection gets the result.
    let in_place = path.starts_with("/dev") || path.starts_with("/proc");
    let target = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    if in_place || std::fs::metadata(&target).is_ok_and(|m| !m.is_file()) {
        return write_to(log, config, format, options, &target, observe);
    }
    let partial = partial_path(&target);
    let written = write_to(log, config, format, options, &partial, observe).and_then(|totals| {
        std::fs::rename(&partial, &target).map_err(|source| WriteError::File {
            file: path.display().to_string(),
            source,
        })?;
        Ok(totals)
    });
    if written.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    written
}

/// Where a result is written before it is renamed to `path`: `.NAME.partial` beside it.
pub fn partial_path(path: &Path) -> std::path::PathBuf {
    let name = path
        .file_name()
        .map_or("result".into(), |n| n.to_string_lossy());
    path.with_file_name(format!(".{name}.partial"))
}

/// [`write_file`]'s writing, straight into `path`.
fn write_to(
    log: &Log,
    config: &Config,
    format: ResultFormat,
    options: &OutputOptions,
    path: &Path,
    observe: &mut dyn FnMut(usize, &[WheelEstimate; 4]),
) -> Result<[WheelTotals; 4], WriteError> {
    let in_file = |source| WriteError::File {
        file: path.display().to_string(),
        source,
    };
    if format == ResultFormat::Mf4 {
        let truth = options.truth.as_deref();
        let (bytes, estimator) = crate::mf4::identification_mf4(log, config, truth, observe)?;
        std::fs::write(path, bytes).map_err(in_file)?;
        return Ok(estimator.totals());
    }
    let mut w = BufWriter::new(std::fs::File::create(path).map_err(in_file)?);
    let totals = match format {
        #[cfg(feature = "parquet")]
        ResultFormat::Parquet => write_parquet(log, config, options, &mut w, observe)?,
        _ => write_csv(log, config, options.clone(), &mut w, observe)?,
    };
    w.flush().map_err(in_file)?;
    Ok(totals)
}

/// Each log's result file in a batch: its stem in `dir` (`-2`, `-3`, … where stems
/// repeat, in the order given, any case; never `summary`), with `format`'s extension.
pub fn result_paths(logs: &[PathBuf], dir: &Path, format: ResultFormat) -> Vec<PathBuf> {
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

/// One log's result file written at `path`, and each wheel's summary.
pub fn identify_to_file(
    log: &Log,
    config: &Config,
    format: ResultFormat,
    options: &OutputOptions,
    path: &Path,
) -> Result<[WheelSummary; 4], WriteError> {
    let roads = config.roads.len();
    let mut tallies = Wheel::ALL.map(|_| WheelTally::new(roads));
    let totals = write_file(log, config, format, options, path, &mut |i, estimates| {
        for (tally, e) in tallies.iter_mut().zip(estimates) {
            tally.add(log.time_s[i], e);
        }
    })?;
    Ok(std::array::from_fn(|w| {
        std::mem::take(&mut tallies[w]).summary(totals[w].torque_timing)
    }))
}

/// Runs the estimator over `log` on its own thread, handing its estimates to `take` on
/// this one in blocks of [`BLOCK`] samples; each wheel's totals (flag counts, torque
/// timing). The first error `take` returns stops the writing and is returned.
fn identify_in_blocks(
    log: &Log,
    config: &Config,
    take: &mut Take<'_>,
) -> Result<[WheelTotals; 4], WriteError> {
    config.validate()?;
    let (send, receive) = mpsc::sync_channel::<Vec<[WheelEstimate; 4]>>(4);
    std::thread::scope(|scope| {
        let estimator = scope.spawn(move || {
            let mut block = Vec::with_capacity(BLOCK);
            let estimator = identify_log(log, config, |_, e| {
                block.push(*e);
                if block.len() == BLOCK {
                    // A closed channel means the writer failed; its error is reported.
                    let _ = send.send(std::mem::replace(&mut block, Vec::with_capacity(BLOCK)));
                }
            });
            let _ = send.send(block);
            estimator
        });
        let mut start = 0;
        let written = receive.iter().try_for_each(|block| {
            let len = block.len();
            take(start, block)?;
            start += len;
            Ok::<(), WriteError>(())
        });
        drop(receive);
        let estimator = estimator
            .join()
            .map_err(|_| WriteError::EstimatorStopped)??;
        written?;
        Ok(estimator.totals())
    })
}
