//! `roadid._roadid`, the native part of the `roadid` Python package: logs read and
//! identified by the same `roadid-io` mapping, `roadid-core` estimator and
//! `roadid-results` columns as the CLI. The package's Python code (`roadid/__init__.py`)
//! turns what this returns into numpy arrays.
//!
//! Contract:
//! - Arrays cross as `bytes` of little-endian values (`f64`, or the integer types
//!   `roadid_results::arrays` gives), never element by element.
//! - A log is bytes with a file name (CSV, MDF, CAN trace, told by content as in the
//!   CLI), a list of signals each on its own time axis (name, unit, times, values), or a
//!   list of columns on one time axis (`name [unit]`, values).
//! - `truth` is a truth file's text (`STEM.truth.json`, as the page saves it); where it is
//!   given, the result carries `road_true` and `mu_max_true` as the CLI's `--truth` writes
//!   them ([`roadid_results::arrays::TruthArrays`]).
//! - Every error is a Python `ValueError` with the CLI's message; nothing panics across
//!   the boundary. The computation runs with the GIL released.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use roadid_core::{Config, Wheel};
use roadid_io::{Channel, Database, LoadedLog, Signal, Table};
use roadid_results::arrays::{ResultArrays, TruthArrays};
use roadid_results::summary::{summary_fields, Figure};
use roadid_results::{OutputOptions, ResultFormat};

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// `values` as the little-endian bytes numpy reads them from (`to_le` is the type's
/// `to_le_bytes`).
fn le_bytes<T: Copy, const N: usize>(values: &[T], to_le: fn(T) -> [u8; N]) -> Vec<u8> {
    values.iter().flat_map(|&v| to_le(v)).collect()
}

/// `f64`s from little-endian bytes.
fn floats(bytes: &[u8], what: &str) -> PyResult<Vec<f64>> {
    if !bytes.len().is_multiple_of(8) {
        return Err(value_error(format!(
            "{what}: {} bytes is not a whole number of float64 values",
            bytes.len()
        )));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect())
}

fn config_of(json: Option<&str>) -> PyResult<Config> {
    match json {
        None => Ok(Config::default()),
        Some(text) => roadid_io::read_config(text, "config").map_err(value_error),
    }
}

fn databases(dbcs: &[(String, Vec<u8>)]) -> PyResult<Vec<Database>> {
    dbcs.iter()
        .map(|(name, bytes)| Database::parse(bytes, name).map_err(value_error))
        .collect()
}

/// roadid's default configuration, as JSON.
#[pyfunction]
fn default_config() -> String {
    roadid_io::write_config(&Config::default())
}

/// A table mapped to the estimator's log with `config`, as the CLI maps it.
fn mapped(table: &Table, lines: &[u64], name: &str, config: &Config) -> PyResult<LoadedLog> {
    roadid_io::log_from_table(table, lines, name, config).map_err(value_error)
}

/// The output options for the marks in `truth` (a truth file's text) on `loaded`'s time,
/// checked against `config`'s roads as the CLI checks a `--truth FILE`; the default
/// options without marks.
fn marked(loaded: &LoadedLog, truth: Option<&str>, config: &Config) -> PyResult<OutputOptions> {
    let Some(text) = truth else {
        return Ok(OutputOptions::default());
    };
    let marks = roadid_io::read_truth_marks(text, "truth", &config.roads).map_err(value_error)?;
    let truth = marks.truth(&loaded.log.time_s, &config.roads);
    Ok(OutputOptions::default().with_truth(Arc::new(truth)))
}

/// The identification's columns as a dict of bytes, with the roads' names and the log's
/// warnings; with marks in `truth`, their columns too.
fn result_dict<'py>(
    py: Python<'py>,
    loaded: &LoadedLog,
    config: &Config,
    truth: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let options = marked(loaded, truth, config)?;
    let arrays = py
        .detach(|| ResultArrays::identify(&loaded.log, config))
        .map_err(value_error)?
        .0;
    let out = PyDict::new(py);
    for (name, values) in arrays.numbers() {
        out.set_item(name, PyBytes::new(py, &le_bytes(values, f64::to_le_bytes)))?;
    }
    out.set_item("wheel", PyBytes::new(py, &arrays.wheel))?;
    let road = le_bytes(&arrays.road, i32::to_le_bytes);
    out.set_item("road", PyBytes::new(py, &road))?;
    let flags = le_bytes(&arrays.flags, u16::to_le_bytes);
    out.set_item("flags", PyBytes::new(py, &flags))?;
    let roads: Vec<&str> = config.roads.iter().map(|r| r.name.as_str()).collect();
    out.set_item("road_names", roads)?;
    out.set_item("warnings", loaded.summary.warnings())?;
    if options.truth.is_some() {
        let truth = TruthArrays::of(&options, loaded.log.len());
        let codes = le_bytes(&truth.road_true, i32::to_le_bytes);
        out.set_item("road_true", PyBytes::new(py, &codes))?;
        out.set_item("road_true_names", truth.road_names)?;
        let mu = le_bytes(&truth.mu_max_true, f64::to_le_bytes);
        out.set_item("mu_max_true", PyBytes::new(py, &mu))?;
    }
    Ok(out)
}

/// A log file's bytes (`name` for messages and its format), identified.
#[pyfunction]
#[pyo3(signature = (data, name, config=None, dbcs=Vec::new(), truth=None))]
fn identify_bytes<'py>(
    py: Python<'py>,
    data: Vec<u8>,
    name: &str,
    config: Option<&str>,
    dbcs: Vec<(String, Vec<u8>)>,
    truth: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = config_of(config)?;
    let databases = databases(&dbcs)?;
    let parsed = py
        .detach(|| roadid_io::parse_log(data, name, &databases))
        .map_err(value_error)?;
    let loaded = mapped(&parsed.table, &parsed.lines, name, &config)?;
    result_dict(py, &loaded, &config, truth)
}

/// Signals, each `(name, unit, times, values)` on its own time axis, identified.
#[pyfunction]
#[pyo3(signature = (signals, config=None, truth=None))]
fn identify_signals<'py>(
    py: Python<'py>,
    signals: Vec<(String, String, Vec<u8>, Vec<u8>)>,
    config: Option<&str>,
    truth: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = config_of(config)?;
    let signals = signals
        .into_iter()
        .map(|(name, unit, time, values)| {
            Ok(Signal {
                time_s: floats(&time, &name)?,
                values: floats(&values, &name)?,
                name,
                unit,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let table = roadid_io::signals_table(signals, "signals").map_err(value_error)?;
    let loaded = mapped(&table, &[], "signals", &config)?;
    result_dict(py, &loaded, &config, truth)
}

/// Columns on one time axis, each `("name [unit]", values)`, identified.
#[pyfunction]
#[pyo3(signature = (columns, config=None, truth=None))]
fn identify_columns<'py>(
    py: Python<'py>,
    columns: Vec<(String, Vec<u8>)>,
    config: Option<&str>,
    truth: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = config_of(config)?;
    let channels = columns
        .into_iter()
        .map(|(header, values)| {
            let (name, unit) = roadid_io::csv_log::split_header(&header);
            Ok(Channel::number(name, unit, floats(&values, &header)?))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let rows = channels.first().map_or(0, Channel::len);
    if let Some(c) = channels.iter().find(|c| c.len() != rows) {
        return Err(value_error(format!(
            "column {:?} has {} values where the first has {rows}",
            c.name,
            c.len()
        )));
    }
    let table = Table {
        channels,
        time_base: None,
        notes: Vec::new(),
        unread: Vec::new(),
    };
    let loaded = mapped(&table, &[], "columns", &config)?;
    result_dict(py, &loaded, &config, truth)
}

/// A log file's channels on its one time base, as roadid reads them: a list of
/// `(name, unit, values)`, text channels left out.
#[pyfunction]
#[pyo3(signature = (data, name, dbcs=Vec::new()))]
fn read_log(
    py: Python<'_>,
    data: Vec<u8>,
    name: &str,
    dbcs: Vec<(String, Vec<u8>)>,
) -> PyResult<Vec<(String, String, Py<PyBytes>)>> {
    let databases = databases(&dbcs)?;
    let parsed = py
        .detach(|| roadid_io::parse_log(data, name, &databases))
        .map_err(value_error)?;
    Ok(parsed
        .table
        .channels
        .iter()
        .filter_map(|c| {
            let values = c.numbers()?;
            let bytes = le_bytes(values, f64::to_le_bytes);
            Some((
                c.name.clone(),
                c.unit.clone(),
                PyBytes::new(py, &bytes).unbind(),
            ))
        })
        .collect())
}

/// One job of a fleet run: a log file's bytes identified, its result written at `result`
/// in `format` (`csv`, `parquet`, `mf4`), with the marks in `truth` as `roadid batch`
/// writes a log's sidecar, and each wheel's summary as a dict with the columns of `roadid
/// batch`'s summary.
#[pyfunction]
#[pyo3(signature = (data, name, result, format, config=None, dbcs=Vec::new(), truth=None))]
// Each argument is a keyword argument of the Python function.
#[allow(clippy::too_many_arguments)]
fn identify_to_file<'py>(
    py: Python<'py>,
    data: Vec<u8>,
    name: &str,
    result: PathBuf,
    format: &str,
    config: Option<&str>,
    dbcs: Vec<(String, Vec<u8>)>,
    truth: Option<&str>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let config = config_of(config)?;
    let format: ResultFormat = format.parse().map_err(value_error)?;
    let databases = databases(&dbcs)?;
    let wheels = py.detach(|| {
        let parsed = roadid_io::parse_log(data, name, &databases).map_err(value_error)?;
        let loaded = mapped(&parsed.table, &parsed.lines, name, &config)?;
        let options = marked(&loaded, truth, &config)?;
        roadid_results::identify_to_file(&loaded.log, &config, format, &options, &result)
            .map_err(value_error)
    })?;
    let roads: Vec<String> = config.roads.iter().map(|r| r.name.clone()).collect();
    Wheel::ALL
        .iter()
        .zip(&wheels)
        .map(|(wheel, summary)| {
            let row = PyDict::new(py);
            row.set_item("wheel", wheel.code())?;
            for (column, figure) in summary_fields(summary, &roads) {
                match figure {
                    Figure::Count(n) => row.set_item(column, n)?,
                    Figure::Value(v) => row.set_item(column, v)?,
                }
            }
            Ok(row)
        })
        .collect()
}

/// A log's truth sidecar, named as the CLI looks for it (`drive.truth.json` beside
/// `drive.mf4`).
#[pyfunction]
fn sidecar_path(log: PathBuf) -> PathBuf {
    roadid_io::sidecar_path(&log)
}

/// Each log's result file in `dir` for `format`, named as `roadid batch` names them.
#[pyfunction]
fn result_paths(logs: Vec<PathBuf>, dir: PathBuf, format: &str) -> PyResult<Vec<PathBuf>> {
    let format: ResultFormat = format.parse().map_err(value_error)?;
    Ok(roadid_results::result_paths(&logs, &dir, format))
}

/// The result's columns, in the CLI's order (`roadid_results::Column::ALL`).
#[pyfunction]
fn column_names() -> Vec<&'static str> {
    roadid_results::Column::ALL
        .map(roadid_results::Column::name)
        .to_vec()
}

/// Each quality flag's name and bit, as `roadid_core::SampleFlags` defines them.
#[pyfunction]
fn flag_names() -> Vec<(&'static str, u16)> {
    roadid_core::flags::FLAG_NAMES
        .iter()
        .map(|(flag, name)| (*name, flag.bits()))
        .collect()
}

#[pymodule]
fn _roadid(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(default_config, m)?)?;
    m.add_function(wrap_pyfunction!(flag_names, m)?)?;
    m.add_function(wrap_pyfunction!(column_names, m)?)?;
    m.add_function(wrap_pyfunction!(identify_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(identify_signals, m)?)?;
    m.add_function(wrap_pyfunction!(identify_columns, m)?)?;
    m.add_function(wrap_pyfunction!(read_log, m)?)?;
    m.add_function(wrap_pyfunction!(identify_to_file, m)?)?;
    m.add_function(wrap_pyfunction!(result_paths, m)?)?;
    m.add_function(wrap_pyfunction!(sidecar_path, m)?)?;
    Ok(())
}
