//! The result files the page exports: the bytes `roadid identify LOG --out FILE` writes.
//!
//! Contract: [`ExportFormat`] is a format the browser writes on one thread with no file
//! system (CSV with the CLI's default options, MF4, and Parquet); [`identification_file`]
//! makes its bytes from the same writers as the CLI's, so the file is the CLI's byte for
//! byte. With truth marked on the log, the file carries it as `roadid identify LOG --truth
//! MARKS` writes it (`road_true`, `mu_max_true`). Parquet is written by the export worker
//! only ([`ExportFormat::in_worker_only`], [`crate::workers::export_worker`]): neither the
//! page nor the pool's workers carry the `parquet` crate's writer.

use std::sync::Arc;

use roadid_core::{Config, ConfigError, Log};
use roadid_io::Truth;

/// A result file's format, as the page offers it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    Csv,
    Mf4,
    Parquet,
}

impl ExportFormat {
    pub const ALL: [ExportFormat; 3] =
        [ExportFormat::Csv, ExportFormat::Mf4, ExportFormat::Parquet];

    /// The file extension, which is also the format's name in a worker's message.
    pub fn extension(self) -> &'static str {
        match self {
            ExportFormat::Csv => "csv",
            ExportFormat::Mf4 => "mf4",
            ExportFormat::Parquet => "parquet",
        }
    }

    /// Whether only the worker writes it (see the module's contract).
    pub fn in_worker_only(self) -> bool {
        self == ExportFormat::Parquet
    }

    /// The format an extension names, if the page writes it.
    pub fn from_extension(text: &str) -> Option<ExportFormat> {
        Self::ALL.into_iter().find(|f| f.extension() == text)
    }

    /// The media type the download is offered as.
    pub fn media_type(self) -> &'static str {
        match self {
            ExportFormat::Csv => "text/csv",
            ExportFormat::Mf4 | ExportFormat::Parquet => "application/octet-stream",
        }
    }

    /// What the page's choice says.
    pub fn label(self) -> &'static str {
        match self {
            ExportFormat::Csv => "CSV",
            ExportFormat::Mf4 => "MF4 (asammdf, CANape)",
            ExportFormat::Parquet => "Parquet (pandas, DuckDB, Spark)",
        }
    }
}

/// `log`'s identification under `config` as a `format` file's bytes, with the truth
/// `marked` on it if any; Parquet is [`identification_parquet`]'s.
pub fn identification_file(
    log: &Log,
    config: &Config,
    format: ExportFormat,
    marked: Option<Arc<Truth>>,
) -> Result<Vec<u8>, ExportFailure> {
    let options = options(marked);
    match format {
        ExportFormat::Csv => Ok(roadid_results::csv::identification_csv(
            log, config, options,
        )?),
        ExportFormat::Mf4 => {
            let truth = options.truth.as_deref();
            Ok(roadid_results::mf4::identification_mf4(log, config, truth, &mut |_, _| {})?.0)
        }
        ExportFormat::Parquet => Err(ExportFailure::WorkerOnly),
    }
}

/// `log`'s identification under `config` as Parquet's bytes, with the truth `marked` on it
/// if any: the worker's (see the module's contract).
pub fn identification_parquet(
    log: &Log,
    config: &Config,
    marked: Option<Arc<Truth>>,
) -> Result<Vec<u8>, roadid_results::WriteError> {
    roadid_results::write::identification_parquet(log, config, &options(marked))
}

/// The CLI's default options, with the marked truth if any.
fn options(marked: Option<Arc<Truth>>) -> roadid_results::OutputOptions {
    let options = roadid_results::OutputOptions::default();
    match marked {
        Some(truth) => options.with_truth(truth),
        None => options,
    }
}

/// Why the page could not make a result file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportFailure {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(
        "export: Parquet is written in the page's export worker (roadid-export-worker), not here"
    )]
    WorkerOnly,
}

/// The stem of a download named after the log `source`: its file name without the
/// extension (`joint` of `joint.csv`), or a scenario's name without the `scenario ` prefix.
pub fn download_stem(source: &str) -> &str {
    let name = source.strip_prefix("scenario ").unwrap_or(source);
    name.rsplit_once('.').map_or(name, |(stem, _)| stem)
}

/// The download's name for a log's result: `joint.csv` gives `joint.result.mf4`; a
/// scenario's name without its prefix, spaces as dashes.
pub fn file_name(source: &str, format: ExportFormat) -> String {
    let stem = download_stem(source).replace(' ', "-");
    format!("{stem}.result.{}", format.extension())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_extensions_read_back() {
        for f in ExportFormat::ALL {
            assert_eq!(ExportFormat::from_extension(f.extension()), Some(f));
        }
        assert_eq!(ExportFormat::from_extension("xlsx"), None);
        assert_eq!(
            file_name("joint.csv", ExportFormat::Mf4),
            "joint.result.mf4"
        );
        assert_eq!(
            file_name("scenario paper-joint-braking", ExportFormat::Csv),
            "paper-joint-braking.result.csv"
        );
    }

    /// The MF4 bytes are those of the CLI's writer for the same log (roadid_results::write
    /// through a file), and asammdf's reading of them is tested in the CLI's tests.
    #[test]
    fn the_mf4_is_the_writers_file() {
        let sim = roadid_sim::simulate(
            &roadid_sim::scenario("paper-braking").expect("a scenario"),
            roadid_sim::SimOptions::default(),
        );
        let config = Config::default();
        let bytes =
            identification_file(&sim.log, &config, ExportFormat::Mf4, None).expect("written");
        let dir = std::env::temp_dir().join(format!("roadid-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a folder");
        let path = dir.join("r.mf4");
        let options = roadid_results::OutputOptions::default();
        let format = roadid_results::ResultFormat::Mf4;
        roadid_results::write_file(&sim.log, &config, format, &options, &path, &mut |_, _| {})
            .expect("written");
        let file = std::fs::read(&path).expect("read back");
        std::fs::remove_dir_all(&dir).ok();
        assert!(
            bytes.len() > 10_000 && bytes == file,
            "{} against {}",
            bytes.len(),
            file.len()
        );
        assert_eq!(&bytes[..3], b"MDF");
        // Parquet is the worker's; asked of the page's own writer, it says so.
        let parquet = identification_file(&sim.log, &config, ExportFormat::Parquet, None);
        assert_eq!(parquet, Err(ExportFailure::WorkerOnly));
    }
}
