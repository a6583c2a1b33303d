//! The messages between the workbench and its Web Workers.
//!
//! Contract: every message is a plain JS object with a `kind`:
//! - `log` (page → worker): a generation number, the log's eleven columns (time,
//!   vehicle speed, acceleration, four wheel speeds, four torques) and its truth per
//!   wheel. Sent once per log and worker, never per job.
//! - `run` (page → worker): a job number, the log generation it is for, a wheel (0–3) and
//!   the configuration as JSON (the project's config format, so the worker validates it
//!   with the same code as the page).
//! - `parse` (page → worker): a job number, a file's name and its bytes (transferred), or
//!   the `File` itself and the configuration as JSON: the worker parses it, so a big file
//!   does not freeze the page; a `File` it reads piece by piece, a big plain MDF4 file
//!   only in the channels the configuration's mapping uses.
//! - `score` (page → worker): a job number, a log generation and a configuration: one
//!   cell of a sweep, scored against the truth that came with the log (`scored` back:
//!   five figures).
//! - `export` (page → worker): a job number, a log generation, a configuration and a
//!   format (`csv` or `mf4`): the log's identification as the CLI's file (`exported`
//!   back: its bytes, transferred).
//! - `forget` (page → worker): a log generation the worker may drop. A worker holds every
//!   log it is sent until then; the page decides which (see `pool`).
//! - `ready`, `result`, `parsed`, `error` (worker → page): the worker is listening; one
//!   wheel's series (seven columns), skipped count and metrics (as JSON, computed beside
//!   the series so that the page need not); a parsed file (its channels, each
//!   numbers or text, text as distinct labels and one code per row, the names and units of
//!   the channels not read, its rows' CSV lines and the file's SHA-256); or why a job
//!   failed.
//!
//! Columns travel as `Float64Array`s whose buffers are transferred, not copied. Reading a
//! message never panics: a malformed one is an error naming what is missing.
//!
//! A result's buffers go back to the worker with the page's next `run`, under `spares`,
//! once the page has copied the columns out ([`Spares`]): the worker fills them instead
//! of faulting in fresh memory for every column.

use js_sys::{Array, ArrayBuffer, Float64Array, Object, Reflect, Uint32Array, Uint8Array};
use roadid_core::{Log, Wheel};
use roadid_io::{Channel, Labels, ParsedLog, Table, Truth, UnreadChannel, Values};
use roadid_report::{WheelMetrics, WheelSeries};
use roadid_tune::Figures;
use wasm_bindgen::{JsCast, JsValue};

use crate::domain::export::ExportFormat;
use crate::domain::log::DbcFile;
use crate::error::MessageError;

/// A message and the buffers to transfer with it.
pub struct Outgoing {
    pub message: JsValue,
    pub transfer: Array,
}

/// What a worker sends back for one job.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    Ready,
    Result {
        job: u32,
        wheel: Wheel,
        /// Boxed: ten columns' vectors would make every other reply as large.
        series: Box<WheelSeries>,
        skipped: u64,
        /// The wheel's metrics, computed in the worker beside its series. A cache: `None`
        /// when they did not come through (the page then computes them).
        metrics: Option<Box<WheelMetrics>>,
    },
    Parsed {
        job: u32,
        parsed: Box<ParsedLog>,
        sha256: String,
    },
    Scored {
        job: u32,
        figures: Figures,
    },
    /// A held log's identification as a result file's bytes.
    Exported {
        job: u32,
        bytes: Vec<u8>,
    },
    Error {
        job: u32,
        message: String,
    },
}

/// What the page asks of a worker.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    Log {
        generation: u32,
        log: Box<Log>,
        truth: Box<Truth>,
    },
    Run {
        job: u32,
        generation: u32,
        wheel: Wheel,
        config_json: String,
    },
    Parse {
        job: u32,
        name: String,
        input: ParseInput,
        dbcs: Vec<DbcFile>,
    },
    /// Score the held log and truth under a configuration (one cell of a sweep).
    Score {
        job: u32,
        generation: u32,
        config_json: String,
    },
    /// The held log's identification as `roadid identify` writes it.
    Export {
        job: u32,
        generation: u32,
        config_json: String,
        format: ExportFormat,
        /// Whether the held log's truth is the engineer's marks, which the file carries.
        with_truth: bool,
    },
    /// Drop a held log.
    Forget { generation: u32 },
}

/// What a `parse` request reads: a file's bytes, or the file itself and the configuration
/// whose mapping chooses the channels read.
#[derive(Debug, Clone, PartialEq)]
pub enum ParseInput {
    Bytes(Vec<u8>),
    File {
        file: web_sys::File,
        config_json: String,
    },
}

fn set(object: &Object, key: &str, value: &JsValue) {
    // Reflect.set on a fresh plain object cannot fail.
    let _ = Reflect::set(object, &JsValue::from_str(key), value);
}

/// `what` is not `expected`.
fn wrong(what: impl Into<String>, expected: &'static str) -> MessageError {
    MessageError::Wrong {
        what: what.into(),
        expected,
    }
}

/// The field `key`, named in backquotes as in the messages.
fn field(key: &str) -> String {
    format!("`{key}`")
}

fn get(object: &JsValue, key: &str) -> Result<JsValue, MessageError> {
    Reflect::get(object, &JsValue::from_str(key))
        .ok()
        .filter(|v| !v.is_undefined())
        .ok_or_else(|| MessageError::Missing(key.to_string()))
}

fn number(object: &JsValue, key: &str) -> Result<f64, MessageError> {
    get(object, key)?
        .as_f64()
        .ok_or_else(|| wrong(field(key), "a number"))
}

fn index(object: &JsValue, key: &str) -> Result<u32, MessageError> {
    let v = number(object, key)?;
    (v >= 0.0 && v <= u32::MAX as f64 && v.fract() == 0.0)
        .then_some(v as u32)
        .ok_or_else(|| MessageError::NotACount {
            key: key.to_string(),
            value: v,
        })
}

fn wheel(object: &JsValue) -> Result<Wheel, MessageError> {
    let w = index(object, "wheel")? as usize;
    Wheel::from_index(w).ok_or(MessageError::NoWheel(w))
}

fn kind(object: &JsValue) -> Result<String, MessageError> {
    text(object, "kind")
}

fn message(kind: &str) -> Object {
    let object = Object::new();
    set(&object, "kind", &JsValue::from_str(kind));
    object
}

/// A job on a held log under a configuration: its kind, job, generation and config.
fn job_message(kind: &str, job: u32, generation: u32, config_json: &str) -> Object {
    let object = message(kind);
    set(&object, "job", &job.into());
    set(&object, "generation", &generation.into());
    set(&object, "config", &JsValue::from_str(config_json));
    object
}

/// Columns copied out of wasm memory into `Float64Array`s, with their buffers listed for
/// transfer.
fn pack(columns: &[&[f64]], transfer: &Array) -> Array {
    pack_into(columns, transfer, &mut Spares::default())
}

/// [`pack`] into `spares`' buffers where they fit.
fn pack_into(columns: &[&[f64]], transfer: &Array, spares: &mut Spares) -> Array {
    columns
        .iter()
        .map(|c| {
            let array = spares.column(c);
            transfer.push(&array.buffer());
            array
        })
        .collect()
}

/// How many spare buffers a [`Spares`] keeps: two results' columns, and some.
pub const MAX_SPARES: usize = 16;

/// Emptied column buffers, kept to be filled again instead of allocated. The cost is
/// memory held between runs: at most [`MAX_SPARES`] buffers on each side of each worker
/// (one column of the log each), which without them would be garbage waiting for the
/// collector.
#[derive(Debug, Default)]
pub struct Spares {
    buffers: Vec<ArrayBuffer>,
}

impl Spares {
    pub fn len(&self) -> usize {
        self.buffers.len()
    }

    pub fn is_empty(&self) -> bool {
        self.buffers.is_empty()
    }

    /// Keeps `buffer`, dropping the oldest beyond [`MAX_SPARES`].
    pub fn keep(&mut self, buffer: ArrayBuffer) {
        if self.buffers.len() == MAX_SPARES {
            self.buffers.remove(0);
        }
        self.buffers.push(buffer);
    }

    /// `values` in a `Float64Array` of their length: in a kept buffer that holds them and
    /// is at most twice their size, or else in a new one.
    fn column(&mut self, values: &[f64]) -> Float64Array {
        let bytes = 8 * values.len() as u64;
        let fits = |b: &ArrayBuffer| {
            let n = u64::from(b.byte_length());
            n >= bytes && n <= 2 * bytes.max(8)
        };
        let length = values.len() as u32;
        let array = match self.buffers.iter().position(fits) {
            Some(i) => {
                let buffer = self.buffers.swap_remove(i);
                Float64Array::new_with_byte_offset_and_length(&buffer, 0, length)
            }
            None => Float64Array::new_with_length(length),
        };
        array.copy_from(values);
        array
    }

    /// Keeps the buffers a received message carries under `spares` (a page's `run`).
    pub fn receive(&mut self, message: &JsValue) {
        self.keep_all(message, "spares");
    }

    /// Keeps the column buffers of a received `result`, which [`Reply::decode`] has
    /// copied out.
    pub fn reclaim_result(&mut self, message: &JsValue) {
        if kind(message).is_ok_and(|k| k == "result") {
            self.keep_all(message, "columns");
        }
    }

    fn keep_all(&mut self, message: &JsValue, key: &str) {
        let Ok(list) = get(message, key).and_then(|v| {
            v.dyn_into::<Array>()
                .map_err(|_| wrong(field(key), "an array"))
        }) else {
            return;
        };
        for item in list.iter() {
            let buffer = match item.dyn_into::<Float64Array>() {
                Ok(column) => column.buffer(),
                Err(other) => match other.dyn_into::<ArrayBuffer>() {
                    Ok(buffer) => buffer,
                    Err(_) => continue,
                },
            };
            self.keep(buffer);
        }
    }

    /// Hands every kept buffer to `out`, under `spares`, for transfer.
    pub fn attach(&mut self, out: &Outgoing) {
        if self.buffers.is_empty() {
            return;
        }
        let list = Array::new();
        for buffer in self.buffers.drain(..) {
            out.transfer.push(&buffer);
            list.push(&buffer);
        }
        if let Some(object) = out.message.dyn_ref::<Object>() {
            set(object, "spares", &list);
        }
    }
}

fn unpack<const N: usize>(object: &JsValue) -> Result<[Vec<f64>; N], MessageError> {
    let columns: Array = get(object, "columns")?
        .dyn_into()
        .map_err(|_| wrong(field("columns"), "an array"))?;
    if columns.length() as usize != N {
        return Err(MessageError::Columns {
            found: columns.length(),
            expected: N,
        });
    }
    let mut out: [Vec<f64>; N] = std::array::from_fn(|_| Vec::new());
    for (i, slot) in out.iter_mut().enumerate() {
        let column: Float64Array = columns
            .get(i as u32)
            .dyn_into()
            .map_err(|_| wrong(format!("column {i}"), "a Float64Array"))?;
        *slot = column.to_vec();
    }
    Ok(out)
}

/// An export's `format`: the extension of a format the page writes.
fn export_format(object: &JsValue) -> Result<ExportFormat, MessageError> {
    let name = text(object, "format")?;
    ExportFormat::from_extension(&name).ok_or_else(|| wrong(field("format"), "csv, mf4 or parquet"))
}

fn text(object: &JsValue, key: &str) -> Result<String, MessageError> {
    get(object, key)?
        .as_string()
        .ok_or_else(|| wrong(field(key), "text"))
}

/// A table's channels: `{name, unit, numbers}` or `{name, unit, labels, codes}`, text held
/// as its distinct labels and one code per row (a road column has a handful of labels).
fn pack_channels(table: &Table, transfer: &Array) -> Array {
    table
        .channels
        .iter()
        .map(|c| {
            let object = Object::new();
            set(&object, "name", &JsValue::from_str(&c.name));
            set(&object, "unit", &JsValue::from_str(&c.unit));
            match &c.values {
                Values::Number(v) => set(&object, "numbers", &pack(&[v], transfer).get(0)),
                Values::Text(v) => pack_text(&object, v, transfer),
            }
            JsValue::from(object)
        })
        .collect()
}

/// Text as its distinct labels and one code per row, on `object` as `labels` and `codes`.
fn pack_text(object: &Object, text: &[String], transfer: &Array) {
    pack_labels(object, &Labels::from_texts(text), transfer);
}

fn pack_labels(object: &Object, column: &Labels, transfer: &Array) {
    let labels: Array = column
        .labels()
        .iter()
        .map(|l| JsValue::from_str(l))
        .collect();
    let codes = Uint32Array::from(column.codes());
    transfer.push(&codes.buffer());
    set(object, "labels", &labels);
    set(object, "codes", &codes);
}

/// What [`pack_labels`] put on `object`; `name` says whose it is in an error.
fn unpack_labels(object: &JsValue, name: &str) -> Result<Labels, MessageError> {
    let no = |part| MessageError::NoPart {
        owner: name.to_string(),
        part,
    };
    let labels: Array = get(object, "labels")?
        .dyn_into()
        .map_err(|_| no("labels"))?;
    let labels: Vec<String> = labels
        .iter()
        .map(|l| l.as_string().unwrap_or_default())
        .collect();
    let codes: Uint32Array = get(object, "codes")?.dyn_into().map_err(|_| no("codes"))?;
    Labels::from_parts(labels, codes.to_vec()).ok_or_else(|| MessageError::Labels(name.into()))
}

/// Per wheel, truth's μmax (a column or null) and road (labels and codes, or null).
fn pack_truth(object: &Object, truth: &Truth, transfer: &Array) {
    let mu: Array = truth
        .mu_max
        .iter()
        .map(|c| {
            c.as_ref()
                .map_or(JsValue::NULL, |v| pack(&[v], transfer).get(0))
        })
        .collect();
    let road: Array = truth
        .road
        .iter()
        .map(|c| {
            c.as_ref().map_or(JsValue::NULL, |v| {
                let o = Object::new();
                pack_labels(&o, v, transfer);
                o.into()
            })
        })
        .collect();
    set(object, "truth_mu_max", &mu);
    set(object, "truth_road", &road);
}

fn unpack_truth(object: &JsValue) -> Result<Truth, MessageError> {
    let per_wheel = |key: &str| -> Result<Array, MessageError> {
        let a: Array = get(object, key)?
            .dyn_into()
            .map_err(|_| wrong(field(key), "an array"))?;
        if a.length() != 4 {
            return Err(MessageError::Wheels {
                key: key.to_string(),
                found: a.length(),
            });
        }
        Ok(a)
    };
    let (mu, road) = (per_wheel("truth_mu_max")?, per_wheel("truth_road")?);
    let mut truth = Truth::default();
    for w in 0..4 {
        let m = mu.get(w as u32);
        if !m.is_null() {
            let column: Float64Array = m
                .dyn_into()
                .map_err(|_| wrong("truth μmax", "a Float64Array"))?;
            truth.mu_max[w] = Some(column.to_vec());
        }
        let r = road.get(w as u32);
        if !r.is_null() {
            truth.road[w] = Some(unpack_labels(&r, "truth road")?);
        }
    }
    Ok(truth)
}

/// A parsed file's notes; none where the message has none.
fn unpack_notes(object: &JsValue) -> Vec<String> {
    let notes = get(object, "notes")
        .ok()
        .and_then(|n| n.dyn_into::<Array>().ok());
    notes.map_or(Vec::new(), |n| {
        n.iter().filter_map(|v| v.as_string()).collect()
    })
}

fn unpack_channels(value: &JsValue) -> Result<Table, MessageError> {
    let channels: Array = value
        .clone()
        .dyn_into()
        .map_err(|_| wrong(field("channels"), "an array"))?;
    let mut table = Table::default();
    for c in channels.iter() {
        let (name, unit) = (text(&c, "name")?, text(&c, "unit")?);
        let values = if let Ok(numbers) = get(&c, "numbers") {
            let numbers: Float64Array = numbers
                .dyn_into()
                .map_err(|_| wrong(format!("channel {name}"), "numbers"))?;
            Values::Number(numbers.to_vec())
        } else {
            let column = unpack_labels(&c, &format!("channel {name}"))?;
            Values::Text(
                (0..column.len())
                    .filter_map(|i| column.get(i))
                    .map(String::from)
                    .collect(),
            )
        };
        table.channels.push(Channel { name, unit, values });
    }
    Ok(table)
}

/// A `log` request straight from the page's log and truth, without a copy in wasm memory.
pub fn log_request(generation: u32, log: &Log, truth: &Truth) -> Outgoing {
    let transfer = Array::new();
    let object = message("log");
    set(&object, "generation", &generation.into());
    let mut columns: Vec<&[f64]> = vec![
        &log.time_s,
        &log.vehicle_speed_m_s,
        &log.longitudinal_accel_m_s2,
    ];
    columns.extend(log.wheel_speed_rad_s.iter().map(Vec::as_slice));
    columns.extend(log.wheel_torque_nm.iter().map(Vec::as_slice));
    set(&object, "columns", &pack(&columns, &transfer));
    pack_truth(&object, truth, &transfer);
    Outgoing {
        message: object.into(),
        transfer,
    }
}

/// A `parse` request for a file the page holds as an `ArrayBuffer`: the buffer is
/// transferred, not copied (the page's copy is gone after the post).
/// DBC files as an array of `{name, bytes}` (copied: the page keeps its own).
fn encode_dbcs(dbcs: &[DbcFile]) -> Array {
    dbcs.iter()
        .map(|d| {
            let object = Object::new();
            set(&object, "name", &JsValue::from_str(&d.name));
            set(&object, "bytes", &Uint8Array::from(d.bytes.as_slice()));
            JsValue::from(object)
        })
        .collect()
}

/// A `Uint8Array` field's bytes.
fn bytes(object: &JsValue, key: &'static str) -> Result<Vec<u8>, MessageError> {
    Ok(get(object, key)?
        .dyn_into::<Uint8Array>()
        .map_err(|_| wrong(field(key), "a Uint8Array"))?
        .to_vec())
}

/// The DBC files of a parse request (none when the field is absent).
fn decode_dbcs(object: &JsValue) -> Result<Vec<DbcFile>, MessageError> {
    let Ok(list) = get(object, "dbcs") else {
        return Ok(Vec::new());
    };
    let list: Array = list
        .dyn_into()
        .map_err(|_| wrong(field("dbcs"), "an array"))?;
    list.iter()
        .map(|d| {
            Ok(DbcFile {
                name: text(&d, "name")?,
                bytes: bytes(&d, "bytes")?,
            })
        })
        .collect()
}

pub fn parse_request(
    job: u32,
    name: &str,
    buffer: &js_sys::ArrayBuffer,
    dbcs: &[DbcFile],
) -> Outgoing {
    let object = message("parse");
    set(&object, "job", &job.into());
    set(&object, "name", &JsValue::from_str(name));
    set(&object, "bytes", &Uint8Array::new(buffer));
    set(&object, "dbcs", &encode_dbcs(dbcs));
    Outgoing {
        message: object.into(),
        transfer: Array::of1(buffer),
    }
}

/// A `parse` request for a `File` (structured-cloned: the bytes stay on disk), read with
/// the configuration `config_json`'s mapping.
pub fn parse_file_request(
    job: u32,
    file: &web_sys::File,
    config_json: &str,
    dbcs: &[DbcFile],
) -> Outgoing {
    Request::Parse {
        job,
        name: file.name(),
        input: ParseInput::File {
            file: file.clone(),
            config_json: config_json.to_string(),
        },
        dbcs: dbcs.to_vec(),
    }
    .encode()
}

/// A parse request's input: its `file` and `config`, else its `bytes`.
fn parse_input(object: &JsValue) -> Result<ParseInput, MessageError> {
    match get(object, "file") {
        Ok(file) => Ok(ParseInput::File {
            file: file
                .dyn_into()
                .map_err(|_| wrong(field("file"), "a File"))?,
            config_json: text(object, "config")?,
        }),
        Err(_) => Ok(ParseInput::Bytes(bytes(object, "bytes")?)),
    }
}

/// The channels a file has and the table does not hold, as `{name, unit}` objects.
fn pack_unread(unread: &[UnreadChannel]) -> Array {
    unread
        .iter()
        .map(|c| {
            let object = Object::new();
            set(&object, "name", &JsValue::from_str(&c.name));
            set(&object, "unit", &JsValue::from_str(&c.unit));
            set(&object, "position", &(c.position as u32).into());
            JsValue::from(object)
        })
        .collect()
}

/// A parsed file's unread channels; none where the message has none.
fn unpack_unread(object: &JsValue) -> Result<Vec<UnreadChannel>, MessageError> {
    let Ok(list) = get(object, "unread") else {
        return Ok(Vec::new());
    };
    let list: Array = list
        .dyn_into()
        .map_err(|_| wrong(field("unread"), "an array"))?;
    list.iter()
        .map(|c| {
            Ok(UnreadChannel {
                name: text(&c, "name")?,
                unit: text(&c, "unit")?,
                position: index(&c, "position")? as usize,
            })
        })
        .collect()
}

impl Request {
    pub fn encode(&self) -> Outgoing {
        let transfer = Array::new();
        let object = match self {
            Request::Log {
                generation,
                log,
                truth,
            } => return log_request(*generation, log, truth),
            Request::Score {
                job,
                generation,
                config_json,
            } => job_message("score", *job, *generation, config_json),
            Request::Export {
                job,
                generation,
                config_json,
                format,
                with_truth,
            } => {
                let object = job_message("export", *job, *generation, config_json);
                set(&object, "with_truth", &(*with_truth).into());
                set(&object, "format", &JsValue::from_str(format.extension()));
                object
            }
            Request::Forget { generation } => {
                let object = message("forget");
                set(&object, "generation", &(*generation).into());
                object
            }
            Request::Run {
                job,
                generation,
                wheel,
                config_json,
            } => {
                let object = job_message("run", *job, *generation, config_json);
                set(&object, "wheel", &(*wheel as u32).into());
                object
            }
            Request::Parse {
                job,
                name,
                input,
                dbcs,
            } => {
                let object = message("parse");
                set(&object, "job", &(*job).into());
                set(&object, "name", &JsValue::from_str(name));
                match input {
                    ParseInput::Bytes(bytes) => {
                        let array = Uint8Array::from(bytes.as_slice());
                        transfer.push(&array.buffer());
                        set(&object, "bytes", &array);
                    }
                    ParseInput::File { file, config_json } => {
                        set(&object, "file", file);
                        set(&object, "config", &JsValue::from_str(config_json));
                    }
                }
                set(&object, "dbcs", &encode_dbcs(dbcs));
                object
            }
        };
        Outgoing {
            message: object.into(),
            transfer,
        }
    }

    pub fn decode(object: &JsValue) -> Result<Request, MessageError> {
        match kind(object)?.as_str() {
            "log" => {
                let [time_s, vehicle_speed_m_s, longitudinal_accel_m_s2, w0, w1, w2, w3, t0, t1, t2, t3] =
                    unpack::<11>(object)?;
                Ok(Request::Log {
                    generation: index(object, "generation")?,
                    log: Box::new(Log {
                        time_s,
                        vehicle_speed_m_s,
                        longitudinal_accel_m_s2,
                        wheel_speed_rad_s: [w0, w1, w2, w3],
                        wheel_torque_nm: [t0, t1, t2, t3],
                    }),
                    truth: Box::new(unpack_truth(object)?),
                })
            }
            "score" => Ok(Request::Score {
                job: index(object, "job")?,
                generation: index(object, "generation")?,
                config_json: text(object, "config")?,
            }),
            "export" => Ok(Request::Export {
                job: index(object, "job")?,
                generation: index(object, "generation")?,
                config_json: text(object, "config")?,
                format: export_format(object)?,
                with_truth: get(object, "with_truth")?
                    .as_bool()
                    .ok_or_else(|| wrong(field("with_truth"), "a boolean"))?,
            }),
            "forget" => Ok(Request::Forget {
                generation: index(object, "generation")?,
            }),
            "run" => Ok(Request::Run {
                job: index(object, "job")?,
                generation: index(object, "generation")?,
                wheel: wheel(object)?,
                config_json: text(object, "config")?,
            }),
            "parse" => Ok(Request::Parse {
                job: index(object, "job")?,
                name: text(object, "name")?,
                input: parse_input(object)?,
                dbcs: decode_dbcs(object)?,
            }),
            other => Err(MessageError::Unknown {
                direction: "request",
                kind: other.to_string(),
            }),
        }
    }
}

/// A `parsed` reply: the table's channels (their buffers in `transfer`), time base, notes
/// and unread channels, the rows' lines and the file's hash.
fn parsed_message(job: u32, parsed: &ParsedLog, sha256: &str, transfer: &Array) -> Object {
    let object = message("parsed");
    set(&object, "job", &job.into());
    set(&object, "sha256", &JsValue::from_str(sha256));
    set(&object, "channels", &pack_channels(&parsed.table, transfer));
    if let Some(i) = parsed.table.time_base {
        set(&object, "time_base", &(i as u32).into());
    }
    let notes: Array = (parsed.table.notes.iter())
        .map(|n| JsValue::from_str(n))
        .collect();
    set(&object, "notes", &notes);
    set(&object, "unread", &pack_unread(&parsed.table.unread));
    let lines: Vec<f64> = parsed.lines.iter().map(|&l| l as f64).collect();
    set(&object, "lines", &pack(&[&lines], transfer).get(0));
    object
}

impl Reply {
    pub fn encode(&self) -> Outgoing {
        self.encode_with(&mut Spares::default())
    }

    /// [`Reply::encode`], a result's columns in `spares`' buffers where they fit.
    pub fn encode_with(&self, spares: &mut Spares) -> Outgoing {
        let transfer = Array::new();
        let object = match self {
            Reply::Ready => message("ready"),
            Reply::Result {
                job,
                wheel,
                series: s,
                skipped,
                metrics,
            } => {
                let object = message("result");
                set(&object, "job", &(*job).into());
                set(&object, "wheel", &(*wheel as u32).into());
                set(&object, "skipped", &(*skipped as f64).into());
                let timing = s.torque_timing.unwrap_or(f64::NAN);
                set(&object, "torque_timing", &timing.into());
                // A few figures and names: as JSON (numbers round-trip exactly).
                if let Some(json) = metrics.as_ref().and_then(|m| serde_json::to_string(m).ok()) {
                    set(&object, "metrics", &JsValue::from_str(&json));
                }
                set(
                    &object,
                    "columns",
                    &pack_into(&s.columns(), &transfer, spares),
                );
                object
            }
            Reply::Parsed {
                job,
                parsed,
                sha256,
            } => parsed_message(*job, parsed, sha256, &transfer),
            Reply::Scored { job, figures: f } => {
                let object = message("scored");
                set(&object, "job", &(*job).into());
                let values = [
                    f.correct_road_share,
                    f.mu_max_error_median,
                    f.mu_max_error_p95,
                    f.latency_s,
                    f.false_switches_per_min,
                ];
                set(&object, "figures", &pack(&[&values], &transfer).get(0));
                object
            }
            Reply::Exported { job, bytes } => {
                let object = message("exported");
                set(&object, "job", &(*job).into());
                let array = Uint8Array::from(bytes.as_slice());
                transfer.push(&array.buffer());
                set(&object, "bytes", &array);
                object
            }
            Reply::Error { job, message: text } => {
                let object = message("error");
                set(&object, "job", &(*job).into());
                set(&object, "message", &JsValue::from_str(text));
                object
            }
        };
        Outgoing {
            message: object.into(),
            transfer,
        }
    }

    pub fn decode(object: &JsValue) -> Result<Reply, MessageError> {
        match kind(object)?.as_str() {
            "ready" => Ok(Reply::Ready),
            "result" => {
                let columns = unpack::<{ WheelSeries::COLUMNS }>(object)?;
                let mut series = WheelSeries::from_columns(columns);
                // A number, or NaN for none (an older page's worker sends no field).
                series.torque_timing = number(object, "torque_timing")
                    .ok()
                    .filter(|a| a.is_finite());
                Ok(Reply::Result {
                    job: index(object, "job")?,
                    wheel: wheel(object)?,
                    skipped: number(object, "skipped")? as u64,
                    metrics: text(object, "metrics")
                        .ok()
                        .and_then(|json| serde_json::from_str(&json).ok()),
                    series: Box::new(series),
                })
            }
            "parsed" => {
                let lines: Float64Array = get(object, "lines")?
                    .dyn_into()
                    .map_err(|_| wrong(field("lines"), "a Float64Array"))?;
                Ok(Reply::Parsed {
                    job: index(object, "job")?,
                    sha256: text(object, "sha256")?,
                    parsed: Box::new(ParsedLog {
                        table: Table {
                            time_base: (get(object, "time_base").is_ok())
                                .then(|| index(object, "time_base"))
                                .transpose()?
                                .map(|i| i as usize),
                            notes: unpack_notes(object),
                            unread: unpack_unread(object)?,
                            ..unpack_channels(&get(object, "channels")?)?
                        },
                        lines: lines.to_vec().into_iter().map(|l| l as u64).collect(),
                    }),
                })
            }
            "scored" => {
                let f: Float64Array = get(object, "figures")?
                    .dyn_into()
                    .map_err(|_| wrong(field("figures"), "a Float64Array"))?;
                let [correct_road_share, mu_max_error_median, mu_max_error_p95, latency_s, false_switches_per_min] =
                    <[f64; 5]>::try_from(f.to_vec()).map_err(|_| MessageError::Figures)?;
                Ok(Reply::Scored {
                    job: index(object, "job")?,
                    figures: Figures {
                        correct_road_share,
                        mu_max_error_median,
                        mu_max_error_p95,
                        latency_s,
                        false_switches_per_min,
                    },
                })
            }
            "exported" => Ok(Reply::Exported {
                job: index(object, "job")?,
                bytes: bytes(object, "bytes")?,
            }),
            "error" => Ok(Reply::Error {
                job: index(object, "job")?,
                message: get(object, "message")?
                    .as_string()
                    .unwrap_or_else(|| "the worker failed".into()),
            }),
            other => Err(MessageError::Unknown {
                direction: "reply",
                kind: other.to_string(),
            }),
        }
    }
}
