//! The identification as an Apache Parquet file (`--out result.parquet`), for pandas,
//! polars, DuckDB and Spark as they are.
//!
//! Contract:
//! - One row per kept sample and wheel ([`crate::rows`]), the chosen columns in order.
//!   `time` is `DOUBLE`; `wheel` is `INT32` as an 8-bit integer, 0 to 3 for `fl`, `fr`,
//!   `rl`, `rr`; `road` is a `STRING`, dictionary-encoded; `flags` is `INT32` as an
//!   unsigned 16-bit integer holding `roadid_core::SampleFlags`' bits; every other column
//!   is a number, `FLOAT` (32-bit, seven significant digits) at a precision of 7 digits
//!   or fewer and `DOUBLE` above or at `full`. A value not available at a sample is null.
//! - Snappy-compressed; numbers that change every sample are byte-stream-split, the rest
//!   (held identification, wheel, flags, road) dictionary-encoded. Row groups hold at
//!   most [`ROW_GROUP_ROWS`] rows, so memory stays at one row group whatever the log's
//!   length.

use std::io::Write;
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, FloatType, Int32Type, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;
use parquet::schema::types::{ColumnPath, Type};
use roadid_core::{Wheel, WheelEstimate};

use crate::columns::Column;
use crate::number::Precision;
use crate::rows::{OutputOptions, RowFilter};
use crate::summary::{summary_fields, Figure, Outcome, WheelSummary};

/// Rows per row group: about 30 MB of buffered columns at most.
pub const ROW_GROUP_ROWS: usize = 1 << 18;

/// A column's buffered values and, for a nullable one, its definition levels.
enum Values {
    Double(Vec<f64>),
    Float(Vec<f32>),
    Int(Vec<i32>),
    Text(Vec<ByteArray>),
}

struct Buffer {
    column: Column,
    values: Values,
    /// 1 where a value is present, 0 for null; `None` for a required column.
    defined: Option<Vec<i16>>,
}

impl Buffer {
    fn number(&mut self, v: Option<f64>) {
        let v = v.filter(|v| v.is_finite());
        if let Some(defined) = &mut self.defined {
            defined.push(i16::from(v.is_some()));
        }
        match (&mut self.values, v) {
            (Values::Double(values), Some(v)) => values.push(v),
            (Values::Float(values), Some(v)) => values.push(v as f32),
            _ => {}
        }
    }

    fn clear(&mut self) {
        match &mut self.values {
            Values::Double(v) => v.clear(),
            Values::Float(v) => v.clear(),
            Values::Int(v) => v.clear(),
            Values::Text(v) => v.clear(),
        }
        if let Some(d) = &mut self.defined {
            d.clear();
        }
    }
}

/// Whether a column is one of the numbers that change from sample to sample.
fn varies(column: Column) -> bool {
    matches!(
        column,
        Column::Time
            | Column::Slip
            | Column::Mu
            | Column::Fx
            | Column::Fz
            | Column::Confidence
            | Column::MuSeen
            | Column::Scale
            | Column::ScaleStd
    )
}

/// A column's line in the Parquet schema.
fn schema_line(column: Column, precision: Precision) -> String {
    let number = match precision {
        Precision::Significant(p) if p <= 7 => "FLOAT",
        _ => "DOUBLE",
    };
    let name = column.name();
    match column {
        Column::Time => format!("REQUIRED DOUBLE {name};"),
        Column::Wheel => format!("REQUIRED INT32 {name} (INTEGER(8,true));"),
        Column::Road | Column::RoadTrue => format!("OPTIONAL BYTE_ARRAY {name} (STRING);"),
        Column::Flags => format!("REQUIRED INT32 {name} (INTEGER(16,false));"),
        Column::TargetSlip => format!("REQUIRED {number} {name};"),
        _ => format!("OPTIONAL {number} {name};"),
    }
}

/// Writes an identification's rows as its samples arrive, a row group at a time.
pub struct ParquetRows<W: Write + Send> {
    filter: RowFilter,
    /// The options, for the truth marked on the log.
    options: OutputOptions,
    roads: Vec<ByteArray>,
    buffers: Vec<Buffer>,
    rows: usize,
    writer: SerializedFileWriter<W>,
}

impl<W: Write + Send> ParquetRows<W> {
    /// Rows for a log of `samples` samples identified against `roads`, into `sink`.
    pub fn new(
        options: &OutputOptions,
        roads: &[String],
        samples: usize,
        sink: W,
    ) -> Result<Self, ParquetError> {
        let lines: Vec<String> = options
            .columns
            .iter()
            .map(|&c| schema_line(c, options.precision))
            .collect();
        let message = format!("message roadid_identification {{ {} }}", lines.join(" "));
        let schema = Arc::new(parse_message_type(&message)?);
        let mut properties = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS));
        for &column in options.columns.iter().filter(|&&c| varies(c)) {
            let path = ColumnPath::from(column.name());
            properties = properties
                .set_column_dictionary_enabled(path.clone(), false)
                .set_column_encoding(path, Encoding::BYTE_STREAM_SPLIT);
        }
        let writer = SerializedFileWriter::new(sink, schema, Arc::new(properties.build()))?;
        let double = matches!(options.precision, Precision::Significant(p) if p > 7)
            || options.precision == Precision::Full;
        let buffers = options
            .columns
            .iter()
            .map(|&column| Buffer {
                column,
                values: match column {
                    Column::Time => Values::Double(Vec::new()),
                    Column::Wheel | Column::Flags => Values::Int(Vec::new()),
                    Column::Road | Column::RoadTrue => Values::Text(Vec::new()),
                    _ if double => Values::Double(Vec::new()),
                    _ => Values::Float(Vec::new()),
                },
                defined: match column {
                    Column::Time | Column::Wheel | Column::Flags | Column::TargetSlip => None,
                    _ => Some(Vec::new()),
                },
            })
            .collect();
        Ok(ParquetRows {
            filter: RowFilter::new(options, roads, samples),
            options: options.clone(),
            roads: roads.iter().map(|r| ByteArray::from(r.as_str())).collect(),
            buffers,
            rows: 0,
            writer,
        })
    }

    /// Sample `i`'s rows (those the options keep), at `time` \[s\].
    pub fn sample(
        &mut self,
        i: usize,
        time: f64,
        estimates: &[WheelEstimate; 4],
    ) -> Result<(), ParquetError> {
        let keep = self.filter.keep(i, estimates);
        for (k, (e, keep)) in estimates.iter().zip(keep).enumerate() {
            if keep {
                self.row((k, i), time, e);
            }
        }
        if self.rows >= ROW_GROUP_ROWS {
            self.flush()?;
        }
        Ok(())
    }

    /// The row of `(wheel, sample)`.
    fn row(&mut self, (wheel, i): (usize, usize), time: f64, e: &WheelEstimate) {
        let id = e.identification;
        for buffer in &mut self.buffers {
            match buffer.column {
                Column::Time => buffer.number(Some(time)),
                Column::Wheel | Column::Flags => {
                    let v = if buffer.column == Column::Wheel {
                        wheel as i32
                    } else {
                        i32::from(e.flags.bits())
                    };
                    if let Values::Int(values) = &mut buffer.values {
                        values.push(v);
                    }
                }
                Column::Road => {
                    let road = id.and_then(|d| self.roads.get(d.road));
                    if let Some(defined) = &mut buffer.defined {
                        defined.push(i16::from(road.is_some()));
                    }
                    if let (Values::Text(values), Some(road)) = (&mut buffer.values, road) {
                        values.push(road.clone());
                    }
                }
                Column::RoadTrue => {
                    let road = self.options.road_true(wheel, i);
                    if let Some(defined) = &mut buffer.defined {
                        defined.push(i16::from(road.is_some()));
                    }
                    if let (Values::Text(values), Some(road)) = (&mut buffer.values, road) {
                        values.push(ByteArray::from(road));
                    }
                }
                Column::MuMaxTrue => buffer.number(self.options.mu_max_true(wheel, i)),
                numeric => buffer.number(numeric.number(e)),
            }
        }
        self.rows += 1;
    }

    /// The buffered rows as one row group.
    fn flush(&mut self) -> Result<(), ParquetError> {
        if self.rows == 0 {
            return Ok(());
        }
        let mut group = self.writer.next_row_group()?;
        for buffer in &mut self.buffers {
            let Some(mut column) = group.next_column()? else {
                break;
            };
            let defined = buffer.defined.as_deref();
            match &buffer.values {
                Values::Double(v) => column.typed::<DoubleType>().write_batch(v, defined, None)?,
                Values::Float(v) => column.typed::<FloatType>().write_batch(v, defined, None)?,
                Values::Int(v) => column.typed::<Int32Type>().write_batch(v, defined, None)?,
                Values::Text(v) => column
                    .typed::<ByteArrayType>()
                    .write_batch(v, defined, None)?,
            };
            column.close()?;
            buffer.clear();
        }
        group.close()?;
        self.rows = 0;
        Ok(())
    }

    /// The last row group and the file's footer written; the sink back.
    pub fn finish(mut self) -> Result<W, ParquetError> {
        self.flush()?;
        self.writer.into_inner()
    }
}

/// The same rows as `summary.csv` (`crate::summary`) as Parquet, into `sink`: the texts
/// as `STRING`, the counts as `INT64`, the figures as `DOUBLE`; null where the CSV's
/// field is empty.
pub fn write_summary<W: Write + Send>(
    sink: W,
    logs: &[(String, Outcome)],
    roads: &[String],
) -> Result<W, ParquetError> {
    let rows = summary_rows(logs, roads);
    let figures: Vec<(String, Figure)> = summary_fields(&WheelSummary::empty(roads.len()), roads);
    let text = |name: &str| {
        Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY)
            .with_repetition(Repetition::OPTIONAL)
            .with_logical_type(Some(LogicalType::String))
            .build()
    };
    let mut fields = Vec::new();
    for name in ["log", "wheel", "status", "result"] {
        fields.push(Arc::new(text(name)?));
    }
    for (name, figure) in &figures {
        let physical = match figure {
            Figure::Count(_) => PhysicalType::INT64,
            Figure::Value(_) => PhysicalType::DOUBLE,
        };
        fields.push(Arc::new(
            Type::primitive_type_builder(name, physical)
                .with_repetition(Repetition::OPTIONAL)
                .build()?,
        ));
    }
    fields.push(Arc::new(text("error")?));
    let schema = Type::group_type_builder("roadid_summary")
        .with_fields(fields)
        .build()?;
    let properties = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .build();
    let mut writer = SerializedFileWriter::new(sink, Arc::new(schema), Arc::new(properties))?;
    let mut group = writer.next_row_group()?;
    let leading: [Vec<Option<String>>; 4] = [
        rows.iter().map(|r| Some(r.log.clone())).collect(),
        rows.iter().map(|r| r.wheel.map(str::to_string)).collect(),
        rows.iter().map(|r| Some(r.status.to_string())).collect(),
        rows.iter().map(|r| r.result.clone()).collect(),
    ];
    for column in &leading {
        write_texts(&mut group, column)?;
    }
    for k in 0..figures.len() {
        let Some(mut column) = group.next_column()? else {
            break;
        };
        let cells: Vec<Option<Figure>> = rows
            .iter()
            .map(|r| r.figures.as_ref().map(|f| f[k].1))
            .collect();
        let defined: Vec<i16> = cells
            .iter()
            .map(|c| {
                i16::from(matches!(
                    c,
                    Some(Figure::Count(_)) | Some(Figure::Value(Some(_)))
                ))
            })
            .collect();
        match figures[k].1 {
            Figure::Count(_) => {
                let values: Vec<i64> = cells
                    .iter()
                    .filter_map(|c| match c {
                        Some(Figure::Count(n)) => Some(i64::try_from(*n).unwrap_or(i64::MAX)),
                        _ => None,
                    })
                    .collect();
                column
                    .typed::<Int64Type>()
                    .write_batch(&values, Some(&defined), None)?;
            }
            Figure::Value(_) => {
                let values: Vec<f64> = cells
                    .iter()
                    .filter_map(|c| match c {
                        Some(Figure::Value(v)) => *v,
                        _ => None,
                    })
                    .collect();
                column
                    .typed::<DoubleType>()
                    .write_batch(&values, Some(&defined), None)?;
            }
        }
        column.close()?;
    }
    let errors: Vec<Option<String>> = rows.iter().map(|r| r.error.clone()).collect();
    write_texts(&mut group, &errors)?;
    group.close()?;
    writer.into_inner()
}

/// One row of the summary, as its columns hold it.
struct SummaryRow {
    log: String,
    wheel: Option<&'static str>,
    status: &'static str,
    result: Option<String>,
    figures: Option<Vec<(String, Figure)>>,
    error: Option<String>,
}

fn summary_rows(logs: &[(String, Outcome)], roads: &[String]) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    for (log, outcome) in logs {
        match outcome {
            Outcome::Failed { .. } | Outcome::Interrupted => rows.push(SummaryRow {
                log: log.clone(),
                wheel: None,
                status: outcome.status(),
                result: None,
                figures: None,
                error: outcome.error(),
            }),
            Outcome::Identified { result, wheels } => {
                for (wheel, s) in Wheel::ALL.iter().zip(wheels.iter()) {
                    rows.push(SummaryRow {
                        log: log.clone(),
                        wheel: Some(wheel.code()),
                        status: "ok",
                        result: Some(result.clone()),
                        figures: Some(summary_fields(s, roads)),
                        error: None,
                    });
                }
            }
        }
    }
    rows
}

/// The next column of `group`, written from nullable texts.
fn write_texts<W: Write + Send>(
    group: &mut parquet::file::writer::SerializedRowGroupWriter<'_, W>,
    cells: &[Option<String>],
) -> Result<(), ParquetError> {
    let Some(mut column) = group.next_column()? else {
        return Ok(());
    };
    let defined: Vec<i16> = cells.iter().map(|c| i16::from(c.is_some())).collect();
    let values: Vec<ByteArray> = cells
        .iter()
        .flatten()
        .map(|c| ByteArray::from(c.as_str()))
        .collect();
    column
        .typed::<ByteArrayType>()
        .write_batch(&values, Some(&defined), None)?;
    column.close()
}
