//! The `roadid` command. Its names are a contract other tools rely on:
//! - `roadid config default|paper` prints a configuration as JSON;
//! - `roadid config export --format json|dcm|cdfx [--config FILE] --out FILE` writes the
//!   configuration for a calibration tool; `roadid config import FILE` reads JSON, DCM or
//!   CDFX and prints the configuration as JSON. Every `--config FILE` takes the three.
//! - `roadid roads [--config FILE]` prints `name,c1,c2,c3,mu_max,s_op`;
//! - `roadid identify LOG [--config FILE] [--out FILE]` writes one row per sample per
//!   wheel: `time,wheel,slip,mu,fx,fz,road,mu_max,s_op`, then extra columns
//!   (`roadid_results::Column`); `--precision N|full` (6 significant digits by default),
//!   `--columns A,B,…`, `--every N` and `--changes` shape the CSV; `--out FILE.mf4`
//!   writes MDF 4.10 instead;
//! - `roadid batch LOGS... --out DIR [--format csv|parquet|mf4] [--jobs N]` writes a result
//!   per log and `DIR/summary.csv` (`log,wheel,status,result,samples,duration_s,…`);
//!   exit status 1 when some logs failed, 130 when interrupted;
//! - `roadid segments LOG [--config FILE] [--out FILE]` prints the road segments, each
//!   wheel's runs of one recognised road in time order: `wheel,from_s,to_s,road,
//!   mu_max_median,mu_max_lo,mu_max_hi,s_op_median,mu_sliding_median,samples,flags`;
//! - `roadid inspect LOG [--config FILE]` prints how each signal is read (`signal,origin`),
//!   the log's summary, and what the plausibility screen found in each signal
//!   (`signal,plausible_range,non_finite,sentinels,out_of_range,first_bad_line,…`);
//! - `roadid simulate --list` and `roadid simulate NAME [--seed N] [--rate HZ] [--out FILE]`;
//! - `roadid plot LOG.csv [--config FILE] [--wheel fl|fr|rl|rr|all] --out FILE.svg`;
//! - `roadid report LOG [--config FILE] --out report.html`: the static report, the same
//!   as the workbench's "Export report" (`--config` also takes a report, whose
//!   configuration it reads back);
//! - `roadid gallery DIR [--app URL]` writes `DIR/index.html`, an index of its reports;
//! - `roadid sweep --logs DIR_OR_FILES --grid GRID.json [--objective NAME] [--config FILE]
//!   [--out results.csv] [--jobs N] [--cell K] [--no-header]` scores a parameter grid
//!   against the logs' truth: `cell,log,forgetting_factor,window_s,min_slip,road_value,
//!   score,correct_road_share,mu_max_error_median,mu_max_error_p95,latency_s,
//!   false_switches_per_min`.
//!
//! A log's truth sidecar `STEM.truth.json` beside it (marks of known road or μmax,
//! `roadid_io::truth_marks`), when there is one, is its truth in every command (said on
//! stderr); `identify`, `report` and `segments` take another with `--truth FILE`, `batch`
//! and `sweep` one per log (`--truth STEM.truth.json` for the log STEM). `identify` and
//! `batch` write the marks in the result as `road_true` and `mu_max_true`.
//!
//! Errors go to stderr, naming the file (and line and column where there is one),
//! with exit status 2 (1 and 130 only for `batch`, as above). Warnings (a log's implausible samples, flagged results) go to
//! stderr too; the exit status stays 0 and the output's `flags` column says where.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{anyhow, bail};
use clap::{Parser, Subcommand};
use roadid_core::{Config, Wheel};
use roadid_exchange::Format;
use roadid_io::Database;

mod batch;
mod output;
mod truth;
use output::CsvArgs;
use roadid_results::ResultFormat;

#[derive(Parser)]
#[command(
    name = "roadid",
    version,
    about = "Road friction identification by road type recognition"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Configurations: print one, or convert to and from calibration data formats.
    Config {
        #[command(subcommand)]
        action: ConfigAction,
    },
    /// Print the road table with the derived mu_max and s_op.
    Roads {
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Identify mu_max and s_op over a log: CSV, one row per sample per wheel; with
    /// `--out result.parquet` the same rows as Parquet; with `--out result.mf4` an MDF
    /// 4.10 file of the same results, per wheel a channel. With truth marks (--truth, or
    /// the log's sidecar) the result also carries road_true and mu_max_true.
    Identify {
        log: PathBuf,
        #[command(flatten)]
        dbc: DbcArgs,
        #[command(flatten)]
        truth: TruthArgs,
        #[arg(long)]
        config: Option<PathBuf>,
        /// The result file: CSV, or by its extension Parquet (.parquet) or MF4 (.mf4);
        /// CSV on stdout without one.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        csv: CsvArgs,
    },
    /// Print the road segments of a log: per wheel, in time order, each run of one
    /// recognised road (or of none), with its μmax, band, s_op (medians) and flags.
    Segments {
        log: PathBuf,
        #[command(flatten)]
        dbc: DbcArgs,
        #[command(flatten)]
        truth: TruthArgs,
        #[arg(long)]
        config: Option<PathBuf>,
        /// Write the table here instead of to stdout.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Show how a log (CSV or MDF4) is read: each signal's channel or derivation, and the
    /// log's summary. Nothing is identified.
    Inspect {
        log: PathBuf,
        #[command(flatten)]
        dbc: DbcArgs,
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Print every channel of a log (CSV or MDF4) as the file holds it, one CSV row each:
    /// group, name, unit, samples, min, max, master, bus (a raw bus-logging group's frame
    /// fields; with --dbc, the decoded messages follow as groups). Nothing is mapped or
    /// resampled.
    Channels {
        log: PathBuf,
        #[command(flatten)]
        dbc: DbcArgs,
    },
    /// Simulate a scenario into a log with truth columns.
    Simulate {
        name: Option<String>,
        #[arg(long)]
        list: bool,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long, default_value_t = 1000.0)]
        rate: f64,
        /// With `--out run.mf4`: the rate of each CAN message, in Hz.
        #[arg(long, default_value_t = 100.0)]
        can_rate: f64,
        /// A CSV log, or with an .mf4 name the raw CAN bus log, and its DBC beside it.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write the static HTML report of a log: plots, metrics, configuration, metadata.
    Report {
        log: PathBuf,
        #[command(flatten)]
        dbc: DbcArgs,
        #[command(flatten)]
        truth: TruthArgs,
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Write DIR/index.html: a gallery of the reports in DIR, each linked into the workbench.
    Gallery {
        dir: PathBuf,
        /// The workbench's URL as seen from DIR (`../` for a reports/ folder beside it).
        #[arg(long, default_value = "../")]
        app: String,
    },
    /// Sweep λ, T, the minimum slip (and a road coefficient) over logs with truth; CSV,
    /// one row per grid cell and log, then the cell's mean over the logs (log `*`).
    Sweep {
        /// Logs with truth: files, or folders whose .csv and .mf4 files are all taken.
        #[arg(long, num_args = 1.., required = true)]
        logs: Vec<PathBuf>,
        #[command(flatten)]
        dbc: DbcArgs,
        #[arg(long)]
        grid: PathBuf,
        /// wrong-road, mu-max-error-median, mu-max-error-p95, latency, false-switches, weighted.
        #[arg(long, default_value = "weighted")]
        objective: String,
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long)]
        out: Option<PathBuf>,
        /// Threads; all cores by default.
        #[arg(long)]
        jobs: Option<usize>,
        /// Only this cell of the grid (0-based): one job of a sweep split over machines.
        #[arg(long)]
        cell: Option<usize>,
        /// Leave the header out (for rows to be concatenated).
        #[arg(long)]
        no_header: bool,
        /// A truth file for one of the logs, `STEM.truth.json` for the log STEM, instead
        /// of its sidecar or truth columns; give it again for each further log.
        #[arg(long = "truth", value_name = "FILE")]
        truth: Vec<PathBuf>,
    },
    /// Identify many logs: one result file each in DIR, and DIR/summary.csv with a row
    /// per log and wheel (time on each road, mu_max quantiles, flag counts, or the
    /// error of a log that failed). Exit status 1 when some logs failed.
    Batch {
        /// Log files, or folders whose logs (.csv, .mf4, .mdf, .dat, .log, .asc) are all
        /// taken.
        #[arg(required = true)]
        logs: Vec<PathBuf>,
        /// The output directory (created if need be).
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        dbc: DbcArgs,
        #[arg(long)]
        config: Option<PathBuf>,
        /// The result files' format: csv, parquet or mf4.
        #[arg(long, default_value = "csv", value_parser = clap::value_parser!(ResultFormat))]
        format: ResultFormat,
        /// Logs identified at a time; all cores by default.
        #[arg(long)]
        jobs: Option<usize>,
        #[command(flatten)]
        csv: CsvArgs,
        /// A truth file for one of the logs, `STEM.truth.json` for the log STEM, instead
        /// of its sidecar; give it again for each further log. Its marks go in the log's
        /// result as road_true and mu_max_true.
        #[arg(long = "truth", value_name = "FILE")]
        truth: Vec<PathBuf>,
    },
    /// Draw the identification plot of a log as SVG.
    Plot {
        log: PathBuf,
        #[command(flatten)]
        dbc: DbcArgs,
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long, default_value = "fl")]
        wheel: String,
        #[arg(long)]
        out: PathBuf,
    },
}

/// Truth marked on a log by an engineer (`roadid_io::truth_marks`).
#[derive(clap::Args)]
struct TruthArgs {
    /// A truth file (`{"roadid_truth": 1, "marks": [...]}`) to score the log against,
    /// instead of its sidecar `STEM.truth.json` or its truth columns.
    #[arg(long = "truth", value_name = "FILE")]
    file: Option<PathBuf>,
}

/// The DBC files that decode a log's raw bus frames (MDF4 bus logging).
#[derive(clap::Args)]
struct DbcArgs {
    /// A DBC file that decodes the log's raw CAN, CAN FD or LIN frames; give it again for
    /// each further DBC (the first that defines an identifier decodes it).
    #[arg(long = "dbc", value_name = "FILE")]
    files: Vec<PathBuf>,
}

impl DbcArgs {
    fn read(&self) -> anyhow::Result<Vec<Database>> {
        self.files
            .iter()
            .map(|path| {
                let bytes = fs::read(path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
                Ok(Database::parse(&bytes, &path.display().to_string())?)
            })
            .collect()
    }
}

#[derive(Subcommand)]
enum ConfigAction {
    /// Print roadid's default configuration as JSON.
    Default,
    /// Print the paper's method (no gates, threshold 0.01) as JSON.
    Paper,
    /// Write a configuration (the default, or --config) as JSON, DCM or CDFX.
    Export {
        #[arg(long, value_enum)]
        format: FormatArg,
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Read a configuration in JSON, DCM or CDFX and print it as JSON.
    Import { file: PathBuf },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum FormatArg {
    Json,
    Dcm,
    Cdfx,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Format {
        match f {
            FormatArg::Json => Format::Json,
            FormatArg::Dcm => Format::Dcm,
            FormatArg::Cdfx => Format::Cdfx,
        }
    }
}

type CliResult = anyhow::Result<()>;

fn main() -> ExitCode {
    match run(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("roadid: {message}");
            // A batch that ran with some logs failed is not a usage error.
            if message.downcast_ref::<batch::SomeFailed>().is_some() {
                ExitCode::from(1)
            } else if message.downcast_ref::<batch::Interrupted>().is_some() {
                ExitCode::from(130)
            } else {
                ExitCode::from(2)
            }
        }
    }
}

fn run(command: Command) -> CliResult {
    match command {
        Command::Config { action } => config_command(action),
        Command::Roads { config } => roads(&load_config(config.as_deref())?),
        Command::Identify {
            log,
            dbc,
            truth,
            config,
            out,
            csv,
        } => identify(
            &log,
            (&dbc.read()?, truth.file.as_deref()),
            &load_config(config.as_deref())?,
            out.as_deref(),
            &csv,
        ),
        Command::Segments {
            log,
            dbc,
            truth,
            config,
            out,
        } => segments(
            &log,
            &dbc.read()?,
            truth.file.as_deref(),
            &load_config(config.as_deref())?,
            out.as_deref(),
        ),
        Command::Inspect { log, dbc, config } => {
            inspect(&log, &dbc.read()?, &load_config(config.as_deref())?)
        }
        Command::Channels { log, dbc } => channels(&log, &dbc.read()?),
        Command::Simulate { list: true, .. } | Command::Simulate { name: None, .. } => {
            write_out(None, |w| {
                for s in roadid_sim::all_scenarios() {
                    writeln!(w, "{:<22} {}", s.name, s.description)?;
                }
                Ok(())
            })
        }
        Command::Simulate {
            name: Some(name),
            seed,
            rate,
            can_rate,
            out,
            ..
        } => simulate(&name, seed, rate, can_rate, out.as_deref()),
        Command::Plot {
            log,
            dbc,
            config,
            wheel,
            out,
        } => plot(
            &log,
            &dbc.read()?,
            &load_config(config.as_deref())?,
            &wheel,
            &out,
        ),
        Command::Gallery { dir, app } => gallery(&dir, &app),
        Command::Batch {
            logs,
            out,
            dbc,
            config,
            format,
            jobs,
            csv,
            truth,
        } => batch::run(&batch::Batch {
            logs: log_files(&logs)?,
            out: &out,
            dbcs: &dbc.read()?,
            config: &load_config(config.as_deref())?,
            format,
            csv: &csv,
            jobs: jobs.unwrap_or_else(cores),
            truth: &truth,
        }),
        Command::Sweep {
            logs,
            dbc,
            grid,
            objective,
            config,
            out,
            jobs,
            cell,
            no_header,
            truth,
        } => {
            let options = SweepOptions {
                objective,
                jobs,
                cell,
                header: !no_header,
                truth,
            };
            sweep(
                &logs,
                &dbc.read()?,
                &grid,
                &load_config(config.as_deref())?,
                &options,
                out.as_deref(),
            )
        }
        Command::Report {
            log,
            dbc,
            truth,
            config,
            out,
        } => report(
            &log,
            &dbc.read()?,
            truth.file.as_deref(),
            &load_config(config.as_deref())?,
            &out,
        ),
    }
}

fn config_command(action: ConfigAction) -> CliResult {
    let print = |config: &Config| {
        let json = roadid_io::write_config(config);
        write_out(None, |w| writeln!(w, "{json}"))
    };
    match action {
        ConfigAction::Default => print(&Config::default()),
        ConfigAction::Paper => print(&Config::paper()),
        ConfigAction::Import { file } => print(&load_config(Some(&file))?),
        ConfigAction::Export {
            format,
            config,
            out,
        } => {
            let config = load_config(config.as_deref())?;
            let text = roadid_exchange::export(&config, format.into())?;
            fs::write(&out, text).map_err(|e| anyhow!("{}: {e}", out.display()))
        }
    }
}

/// A configuration file in JSON, DCM or CDFX (by content and name); the default without one.
fn load_config(path: Option<&Path>) -> anyhow::Result<Config> {
    let Some(path) = path else {
        return Ok(Config::default());
    };
    let text = fs::read_to_string(path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let name = path.display().to_string();
    let default = Config::default();
    Ok(roadid_report::html::read_parameter_file(
        &default, &name, &text,
    )?)
}

/// Reads a CSV or MDF log, its bus frames decoded with `dbcs`, its warnings on stderr. A
/// file over the size limit for one log is read only in the channels the mapping uses,
/// where it is a plain MDF4 file ([`roadid_io::parse_selected`]); another is refused
/// before it is read. Its truth sidecar, if it has one, is its truth.
fn load_log(
    path: &Path,
    dbcs: &[Database],
    config: &Config,
) -> anyhow::Result<roadid_io::LoadedLog> {
    load_log_with_truth(path, dbcs, config, None)
}

/// [`load_log`], its truth from the marks in `truth` (a `--truth FILE`) when given, else
/// from its sidecar; the file the truth came from said on stderr.
fn load_log_with_truth(
    path: &Path,
    dbcs: &[Database],
    config: &Config,
    truth: Option<&Path>,
) -> anyhow::Result<roadid_io::LoadedLog> {
    Ok(load_marked_log(path, dbcs, config, truth)?.0)
}

/// [`load_log_with_truth`], and the file of the marks its truth came from, if any.
fn load_marked_log(
    path: &Path,
    dbcs: &[Database],
    config: &Config,
    truth: Option<&Path>,
) -> anyhow::Result<(roadid_io::LoadedLog, Option<PathBuf>)> {
    let (loaded, marks) = read_log(path, dbcs, config, truth)?;
    warn_about(path, &loaded.summary);
    if let Some(marks) = &marks {
        eprintln!("roadid: {}: truth from {}", path.display(), marks.display());
    }
    Ok((loaded, marks))
}

/// A log parsed and mapped, its truth from the marks in `truth`, else in its sidecar
/// `STEM.truth.json` if there is one (replacing its truth columns); and the marks' file.
/// Nothing is said on stderr (`roadid batch`: the summary's flag counts say where samples
/// were implausible).
fn read_log(
    path: &Path,
    dbcs: &[Database],
    config: &Config,
    truth: Option<&Path>,
) -> anyhow::Result<(roadid_io::LoadedLog, Option<PathBuf>)> {
    let name = path.display().to_string();
    let parsed = parse_any(path, dbcs, config)?;
    let mut loaded = roadid_io::log_from_table(&parsed.table, &parsed.lines, &name, config)?;
    let marks = truth
        .map(Path::to_path_buf)
        .or_else(|| Some(roadid_io::sidecar_path(path)).filter(|p| p.exists()));
    if let Some(file) = &marks {
        loaded.truth = read_marks(file, config)?.truth(&loaded.log.time_s, &config.roads);
    }
    Ok((loaded, marks))
}

/// The truth marks in `path`, checked against `config`'s road table.
fn read_marks(path: &Path, config: &Config) -> anyhow::Result<roadid_io::TruthMarks> {
    let text = fs::read_to_string(path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let name = path.display().to_string();
    Ok(roadid_io::read_truth_marks(&text, &name, &config.roads)?)
}

/// The plausibility screen's findings, one line each on stderr: the output is still
/// written, and its `flags` say which samples they touched.
fn warn_about(path: &Path, summary: &roadid_io::LogSummary) {
    for warning in summary.warnings() {
        eprintln!("roadid: {}: warning: {warning}", path.display());
    }
}

/// A log parsed: whole, or, over the size limit for one log, only in the channels
/// `config`'s mapping uses where it is a plain MDF4 file.
fn parse_any(
    path: &Path,
    dbcs: &[Database],
    config: &Config,
) -> anyhow::Result<roadid_io::ParsedLog> {
    let name = path.display().to_string();
    let source = roadid_io::source::FileSource::open(path).map_err(|e| anyhow!("{name}: {e}"))?;
    let whole_below = roadid_io::MAX_LOG_BYTES + 1;
    Ok(roadid_io::parse_selected(
        &source,
        &name,
        config,
        dbcs,
        whole_below,
    )?)
}

fn read_log_bytes(path: &Path) -> anyhow::Result<Vec<u8>> {
    let name = path.display().to_string();
    let size = fs::metadata(path)
        .map_err(|e| anyhow!("{name}: {e}"))?
        .len();
    roadid_io::check_size(size, &name)?;
    fs::read(path).map_err(|e| anyhow!("{name}: {e}"))
}

/// The static HTML report of a log, as the workbench's "Export report" writes it.
fn report(
    path: &Path,
    dbcs: &[Database],
    truth: Option<&Path>,
    config: &Config,
    out: &Path,
) -> CliResult {
    let name = path.display().to_string();
    let source = roadid_io::source::FileSource::open(path).map_err(|e| anyhow!("{name}: {e}"))?;
    let sha256 = roadid_report::html::sha256_hex_of(&source).map_err(|e| anyhow!("{name}: {e}"))?;
    let loaded = load_log_with_truth(path, dbcs, config, truth)?;
    let analysis = roadid_report::analyse_on(cores(), &loaded.log, &loaded.truth, config)?;
    // The file's name, not its place on this machine: the workbench knows only that.
    let file_name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let meta = roadid_report::html::LogMeta::new(
        &file_name,
        Some(sha256),
        loaded.summary,
        &loaded.signals,
    );
    let html = roadid_report::html::render(&analysis, config, &meta, &now_utc());
    fs::write(out, html).map_err(|e| anyhow!("{}: {e}", out.display()))
}

struct SweepOptions {
    objective: String,
    jobs: Option<usize>,
    cell: Option<usize>,
    header: bool,
    /// Truth files for some of the logs ([`truth`]).
    truth: Vec<PathBuf>,
}

/// The log files named: files as given, folders' logs (CSV, MDF, CAN traces) in name
/// order.
fn log_files(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for path in paths {
        if !path.is_dir() {
            files.push(path.clone());
            continue;
        }
        let listing = fs::read_dir(path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        let mut inside: Vec<PathBuf> = listing
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                let ext = p
                    .extension()
                    .map(|e| e.to_string_lossy().to_ascii_lowercase());
                matches!(
                    ext.as_deref(),
                    Some("csv" | "mf4" | "mdf" | "dat" | "log" | "asc")
                )
            })
            .collect();
        inside.sort();
        if inside.is_empty() {
            bail!(
                "{}: no logs (.csv, .mf4, .mdf, .dat, .log, .asc) in this folder",
                path.display()
            );
        }
        files.extend(inside);
    }
    Ok(files)
}

fn sweep(
    paths: &[PathBuf],
    dbcs: &[Database],
    grid: &Path,
    base: &Config,
    o: &SweepOptions,
    out: Option<&Path>,
) -> CliResult {
    let objective = roadid_tune::Objective::parse(&o.objective)?;
    let text = fs::read_to_string(grid).map_err(|e| anyhow!("{}: {e}", grid.display()))?;
    let grid = roadid_tune::Grid::from_json(&text, &grid.display().to_string())?;
    let files = log_files(paths)?;
    truth::check_files(&o.truth, &files)?;
    let loaded = files
        .iter()
        .map(|f| {
            let given = truth::file_for(f, &o.truth);
            load_log_with_truth(f, dbcs, base, given).map(|l| (f.display().to_string(), l))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let logs: Vec<_> = loaded
        .iter()
        .map(|(name, l)| roadid_tune::ScoredLog {
            name,
            log: &l.log,
            truth: &l.truth,
        })
        .collect();
    let jobs = o.jobs.unwrap_or_else(cores);
    let progress = Progress::new("sweep", "(cell, log) pairs");
    let report = |done, total| progress.update(done, total);
    let rows =
        roadid_tune::sweep_with_progress(&logs, base, &grid, objective, jobs, o.cell, &report)?;
    progress.finish();
    write_out(out, |w| {
        if o.header {
            writeln!(w, "{}", roadid_tune::HEADER)?;
        }
        w.write_all(roadid_tune::write_rows(&rows).as_bytes())
    })
}

/// A progress bar on stderr (`indicatif`): done and total, the rate and the time left,
/// drawn only when stderr is a terminal (nothing in a pipe or a CI log).
pub(crate) struct Progress {
    bar: indicatif::ProgressBar,
}

impl Progress {
    pub(crate) fn new(what: &'static str, units: &'static str) -> Self {
        let bar = indicatif::ProgressBar::new(0);
        let template = format!(
            "{what}: {{pos}}/{{len}} {units} ({{percent}} %), {{per_sec}}, {{elapsed}}, about {{eta}} left"
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        Self { bar }
    }

    pub(crate) fn update(&self, done: usize, total: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }

    pub(crate) fn finish(&self) {
        self.bar.finish();
    }
}

fn gallery(dir: &Path, app: &str) -> CliResult {
    let listing = fs::read_dir(dir).map_err(|e| anyhow!("{}: {e}", dir.display()))?;
    let mut files: Vec<(String, String)> = Vec::new();
    for entry in listing {
        let path = entry.map_err(|e| anyhow!("{}: {e}", dir.display()))?.path();
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if !name.to_ascii_lowercase().ends_with(".html") || name == "index.html" {
            continue;
        }
        let html = fs::read_to_string(&path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        files.push((name, html));
    }
    files.sort();
    let entries: Vec<_> = files
        .iter()
        .map(|(file_name, html)| roadid_report::html::GalleryEntry { file_name, html })
        .collect();
    let out = dir.join("index.html");
    fs::write(&out, roadid_report::html::gallery(&entries, app))
        .map_err(|e| anyhow!("{}: {e}", out.display()))
}

/// Now in UTC; `SOURCE_DATE_EPOCH` (seconds), when set, stands in for the clock so that
/// reports can be made reproducibly.
fn now_utc() -> String {
    let from_env = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.parse().ok());
    let now = from_env.unwrap_or_else(|| {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs() as i64)
    });
    roadid_report::html::utc_timestamp(now)
}

/// Writes to `path`, or to stdout without one; names the file in any error.
fn write_out(
    path: Option<&Path>,
    body: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> CliResult {
    let name = path.map_or("stdout".to_string(), |p| p.display().to_string());
    let result = match path {
        Some(p) => fs::File::create(p).and_then(|f| {
            let mut w = BufWriter::new(f);
            body(&mut w)?;
            w.flush()
        }),
        None => {
            let mut w = BufWriter::new(io::stdout().lock());
            body(&mut w).and_then(|()| w.flush())
        }
    };
    result.map_err(|e| anyhow!("{name}: {e}"))
}

fn roads(config: &Config) -> CliResult {
    write_out(None, |w| {
        writeln!(w, "name,c1,c2,c3,mu_max,s_op")?;
        for r in &config.roads {
            let p = r.peak();
            writeln!(
                w,
                "{},{},{},{},{:.4},{:.4}",
                csv_text(&r.name),
                r.c1,
                r.c2,
                r.c3,
                p.mu_max,
                p.optimal_slip
            )?;
        }
        Ok(())
    })
}

/// A text field for CSV ([`roadid_io::csv_field`]: quoted, and safe from spreadsheets).
fn csv_text(s: &str) -> String {
    roadid_io::csv_field(s).into_owned()
}

/// `roadid identify`: the log's result, with its truth marks (`truth`, else its sidecar)
/// as `road_true` and `mu_max_true` where it has them.
fn identify(
    path: &Path,
    (dbcs, truth): (&[Database], Option<&Path>),
    config: &Config,
    out: Option<&Path>,
    csv: &CsvArgs,
) -> CliResult {
    let options = csv.options()?;
    let format = out.map_or(ResultFormat::Csv, ResultFormat::of);
    if let (Some(out), ResultFormat::Mf4) = (out, format) {
        csv.refuse_for_mf4(out)?;
    }
    let (mut loaded, marks) = load_marked_log(path, dbcs, config, truth)?;
    let options = output::with_marks(options, &mut loaded, marks.as_deref())?;
    let ignore = &mut |_: usize, _: &[roadid_core::WheelEstimate; 4]| {};
    let totals = match out {
        Some(file) => {
            roadid_results::write_file(&loaded.log, config, format, &options, file, ignore)?
        }
        None => {
            let mut totals = Default::default();
            let mut result = Ok(());
            write_out(None, |w| {
                result = roadid_results::write::write_csv(&loaded.log, config, options, w, ignore)
                    .map(|t| totals = t);
                Ok(())
            })?;
            result?;
            totals
        }
    };
    report_totals(path, &totals);
    Ok(())
}

/// Each wheel's flagged samples, one line on stderr per wheel that has any; then the
/// torque timing the log decided, where it decided one.
fn report_totals(path: &Path, totals: &[roadid_core::WheelTotals; 4]) {
    for (wheel, totals) in Wheel::ALL.iter().zip(totals) {
        let flagged: Vec<String> = totals
            .flags
            .named()
            .iter()
            .filter(|(_, n)| *n > 0)
            .map(|(name, n)| format!("{n} {name}"))
            .collect();
        if !flagged.is_empty() {
            eprintln!(
                "roadid: {}: wheel {}: flagged samples: {}",
                path.display(),
                wheel.code(),
                flagged.join(", ")
            );
        }
    }
    if let Some(line) = torque_timing_line(totals) {
        eprintln!("roadid: {}: {line}", path.display());
    }
}

/// The torque timing per wheel as one line, `None` where no wheel's log decided one.
fn torque_timing_line(totals: &[roadid_core::WheelTotals; 4]) -> Option<String> {
    totals.iter().any(|t| t.torque_timing.is_some()).then(|| {
        let wheels: Vec<String> = Wheel::ALL
            .iter()
            .zip(totals)
            .map(|(w, t)| match t.torque_timing {
                Some(alpha) => format!("{} {alpha:.2}", w.code()),
                None => format!("{} -", w.code()),
            })
            .collect();
        format!(
            "torque timing (where in each interval the logged torque acts: 0 its start sample, \
             0.5 the mean of both, 1 its end): {}",
            wheels.join(", ")
        )
    })
}

/// The machine's cores, for the runs that split the wheels across threads.
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

fn channels(path: &Path, dbcs: &[Database]) -> CliResult {
    let bytes = read_log_bytes(path)?;
    let list = roadid_io::list_channels(bytes, &path.display().to_string(), dbcs)?;
    write_out(None, |w| {
        writeln!(w, "group,name,unit,samples,min,max,master,bus")?;
        for c in &list {
            let (min, max) = c.range.unzip();
            writeln!(
                w,
                "{},{},{},{},{},{},{},{}",
                c.group,
                csv_text(&c.name),
                csv_text(&c.unit),
                c.samples,
                opt(min),
                opt(max),
                c.master,
                c.bus
            )?;
        }
        Ok(())
    })?;
    let raw: Vec<String> = list
        .iter()
        .filter(|c| c.bus && c.master && c.samples > 0)
        .map(|c| c.group.to_string())
        .collect();
    if dbcs.is_empty() && !raw.is_empty() {
        eprintln!(
            "roadid: {}: note: group {} log raw bus frames; --dbc FILE decodes them into signals",
            path.display(),
            raw.join(", ")
        );
    }
    Ok(())
}

/// The road segments of a log, as the workbench's segment table and the report show them.
fn segments(
    path: &Path,
    dbcs: &[Database],
    truth: Option<&Path>,
    config: &Config,
    out: Option<&Path>,
) -> CliResult {
    let loaded = load_log_with_truth(path, dbcs, config, truth)?;
    let analysis = roadid_report::analyse_on(cores(), &loaded.log, &loaded.truth, config)?;
    let table = roadid_report::segments::csv(&analysis);
    write_out(out, |w| w.write_all(table.as_bytes()))
}

fn inspect(path: &Path, dbcs: &[Database], config: &Config) -> CliResult {
    let name = path.display().to_string();
    let parsed = parse_any(path, dbcs, config)?;
    let loaded = match roadid_io::log_from_table(&parsed.table, &parsed.lines, &name, config) {
        Ok(l) => l,
        Err(e) => {
            // What was found and what was not, every signal, before the error.
            write_out(None, |w| {
                writeln!(w, "signal,origin")?;
                for (signal, found) in roadid_io::signal_sources(&parsed.table, &name, config) {
                    let origin = match found {
                        Ok(origin) => origin,
                        Err(roadid_io::LogError::MissingChannel { hint, .. }) => {
                            format!("not found ({hint})")
                        }
                        Err(e) => format!("not read: {e}"),
                    };
                    writeln!(w, "{signal},{}", csv_text(&origin))?;
                }
                writeln!(
                    w,
                    "\nchannels,{}",
                    csv_text(&parsed.table.names().join(" "))
                )
            })?;
            return Err(e.into());
        }
    };
    warn_about(path, &loaded.summary);
    let s = &loaded.summary;
    write_out(None, |w| {
        writeln!(w, "signal,origin")?;
        for signal in &loaded.signals {
            writeln!(
                w,
                "{},{}",
                signal.signal,
                csv_text(&signal.origin.to_string())
            )?;
        }
        writeln!(w)?;
        writeln!(w, "samples,{}", s.samples)?;
        writeln!(w, "duration_s,{}", s.duration_s)?;
        writeln!(w, "median_dt_s,{}", s.median_dt_s)?;
        writeln!(w, "irregular_intervals,{}", s.irregular_intervals)?;
        writeln!(w, "non_finite_samples,{}", s.non_finite_samples)?;
        let first = s
            .first_non_finite_line
            .map(|l| format!("line {l}"))
            .or_else(|| s.first_non_finite_sample.map(|i| format!("sample {i}")));
        writeln!(w, "first_non_finite,{}", first.unwrap_or_default())?;
        writeln!(w, "channels,{}", csv_text(&s.channels.join(" ")))?;
        writeln!(w)?;
        writeln!(
            w,
            "signal,plausible_range,non_finite,sentinels,out_of_range,first_bad_line,first_bad_time_s,first_bad_value,dead_value"
        )?;
        for c in &s.checks {
            let first = c.first;
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                c.signal,
                csv_text(&c.bounds.to_string()),
                c.non_finite,
                c.sentinels,
                c.out_of_range,
                first
                    .and_then(|f| f.line)
                    .map_or(String::new(), |l| l.to_string()),
                opt(first.map(|f| f.time_s)),
                opt(first.map(|f| f.value)),
                opt(c.dead),
            )?;
        }
        Ok(())
    })
}

/// A scenario's log: CSV, or for an `.mf4` output the raw CAN frames of its measured
/// signals at `can_rate` per message, with their DBC beside it (`run.dbc`).
fn simulate(name: &str, seed: u64, rate: f64, can_rate: f64, out: Option<&Path>) -> CliResult {
    let scenario = roadid_sim::scenario(name)
        .ok_or_else(|| anyhow!("no scenario {name:?}; `roadid simulate --list` lists them"))?;
    if !(rate.is_finite() && (1.0..=10_000.0).contains(&rate)) {
        bail!("--rate {rate}: must be between 1 and 10000 Hz");
    }
    let sim = roadid_sim::simulate(
        &scenario,
        roadid_sim::SimOptions {
            seed,
            rate_hz: rate,
        },
    );
    let raw_can = out.filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("mf4")));
    let Some(path) = raw_can else {
        return write_out(out, |w| roadid_io::write_csv(&sim.to_table(), w));
    };
    if !(can_rate.is_finite() && (1.0..=1000.0).contains(&can_rate)) {
        bail!("--can-rate {can_rate}: must be between 1 and 1000 Hz");
    }
    let raw = sim.to_raw_can(can_rate);
    let dbc = path.with_extension("dbc");
    fs::write(path, &raw.mf4).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    fs::write(&dbc, raw.dbc).map_err(|e| anyhow!("{}: {e}", dbc.display()))?;
    eprintln!(
        "roadid: wrote {} (raw CAN at {can_rate} Hz) and its DBC {}",
        path.display(),
        dbc.display()
    );
    Ok(())
}

fn plot(path: &Path, dbcs: &[Database], config: &Config, wheel: &str, out: &Path) -> CliResult {
    let plotted = roadid_report::plot::Plotted::from_code(wheel)
        .ok_or_else(|| anyhow!("--wheel {wheel:?}: must be one of fl, fr, rl, rr, all"))?;
    let loaded = load_log(path, dbcs, config)?;
    let analysis = roadid_report::analyse_on(cores(), &loaded.log, &loaded.truth, config)?;
    let svg = roadid_report::identification_svg(&analysis, plotted, (1000, 860))?;
    write_out(Some(out), |w| w.write_all(svg.as_bytes()))
}
