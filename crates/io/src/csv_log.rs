//! CSV logs: parse from bytes (no file system, so it runs in wasm) and write back.
//!
//! Contract:
//! - One header row of `name` or `name [unit]`; the delimiter (`,`, `;` or tab) is
//!   detected from the header. Blank lines and lines starting with `#` are skipped.
//! - With `;` as delimiter a `,` decimal separator is accepted too (`0,25`), as European
//!   tools export. A UTF-8 byte-order mark is ignored; text that is not UTF-8 is read as
//!   Latin-1 (ISO 8859-1), whose every byte is a character, so no file is refused for it.
//! - A column whose first data cell is not a number is a text column (such as
//!   `road_true`); in a numeric column an empty cell is NaN, any other non-number is an
//!   error naming its line and column. `NaN` and `inf` are read as such: the estimator
//!   skips and counts those samples.
//! - A row with more or fewer fields than the header is an error naming its line; so is
//!   a quoted field that runs over a line end (an unclosed quote would otherwise swallow
//!   the rest of the file).
//! - Lines end in `\n`, `\r\n` or a lone `\r`; errors count lines in all three.
//! - UTF-16 (told by its byte-order mark) is read as such. Other text with NUL bytes is
//!   not a CSV log: refused, with where the first NUL is.
//! - Bounded: inputs over [`MAX_LOG_BYTES`] are refused before parsing, a header of more
//!   than [`MAX_COLUMNS`] columns or [`MAX_HEADER_BYTES`] bytes and a field of more than
//!   [`MAX_FIELD_BYTES`] bytes are errors; the duplicate-name check is by hash (linear).
//! - [`CsvTable::source_lines`]: each data row's line number in the file, for later errors.

use std::io::Write;

use crate::error::LogError;
use crate::table::{Channel, Table, Values};

/// The largest log accepted, in bytes.
pub const MAX_LOG_BYTES: u64 = 512 * 1024 * 1024;

/// The most columns a CSV header may have.
pub const MAX_COLUMNS: usize = 10_000;

/// The longest header line, in bytes.
pub const MAX_HEADER_BYTES: usize = 1024 * 1024;

/// The longest field, in bytes.
pub const MAX_FIELD_BYTES: usize = 64 * 1024;

/// A parsed CSV log with each row's line number in the file (1-based).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CsvTable {
    pub table: Table,
    pub source_lines: Vec<u64>,
}

/// The header line: the first that is neither blank nor a `#` comment (empty if none).
fn header_line(bytes: &[u8]) -> &[u8] {
    bytes
        .split(|&b| b == b'\n' || b == b'\r')
        .find(|l| !l.iter().all(u8::is_ascii_whitespace) && l.first() != Some(&b'#'))
        .unwrap_or_default()
}

fn detect_delimiter(bytes: &[u8]) -> u8 {
    let header = header_line(bytes);
    let count = |d: u8| header.iter().filter(|&&b| b == d).count();
    [b',', b';', b'\t']
        .into_iter()
        .max_by_key(|&d| count(d))
        .unwrap_or(b',')
}

/// Splits `name [unit]` into its parts.
pub fn split_header(field: &str) -> (String, String) {
    let field = field.trim().trim_start_matches('\u{feff}');
    match (field.find('['), field.ends_with(']')) {
        (Some(open), true) => (
            field[..open].trim().to_string(),
            field[open + 1..field.len() - 1].trim().to_string(),
        ),
        _ => (field.to_string(), String::new()),
    }
}

fn parse_number(text: &str, decimal_comma: bool) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return Some(f64::NAN);
    }
    t.parse::<f64>().ok().or_else(|| {
        decimal_comma
            .then(|| t.replace(',', ".").parse().ok())
            .flatten()
    })
}

/// Refuses a log over [`MAX_LOG_BYTES`]; call it with the file's size before reading it.
pub fn check_size(size: u64, file: &str) -> Result<(), LogError> {
    if size > MAX_LOG_BYTES {
        return Err(LogError::TooLarge {
            file: file.to_string(),
            size,
            limit: MAX_LOG_BYTES,
        });
    }
    Ok(())
}

/// Parses a CSV log. `file` names the source in error messages.
pub fn read_csv(bytes: &[u8], file: &str) -> Result<CsvTable, LogError> {
    check_size(bytes.len() as u64, file)?;
    match utf16_text(bytes) {
        Some(utf8) => read_text(&utf8, file),
        None => read_text(bytes, file),
    }
}

/// UTF-16 text (little- or big-endian, told by its byte-order mark) as UTF-8; `None`
/// for anything else. Unpaired surrogates become U+FFFD.
fn utf16_text(bytes: &[u8]) -> Option<Vec<u8>> {
    let little = match bytes {
        [0xFF, 0xFE, ..] => true,
        [0xFE, 0xFF, ..] => false,
        _ => return None,
    };
    let units = bytes[2..].chunks_exact(2).map(|pair| {
        let pair = [pair[0], pair[1]];
        if little {
            u16::from_le_bytes(pair)
        } else {
            u16::from_be_bytes(pair)
        }
    });
    let text: String = char::decode_utf16(units)
        .map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER))
        .collect();
    Some(text.into_bytes())
}

/// Refuses bytes that are not text before any parsing: a NUL byte, and a header line
/// over [`MAX_HEADER_BYTES`].
fn check_text(bytes: &[u8], file: &str) -> Result<(), LogError> {
    // `contains` on bytes is a memchr: the whole file at memory speed; the offset is
    // looked for only where there is a NUL.
    if bytes.contains(&0) {
        return Err(LogError::NotText {
            file: file.to_string(),
            offset: bytes.iter().position(|&b| b == 0).unwrap_or(0),
        });
    }
    let header_len = header_line(bytes).len();
    if header_len > MAX_HEADER_BYTES {
        return Err(LogError::HeaderTooLong {
            file: file.to_string(),
            bytes: header_len,
            limit: MAX_HEADER_BYTES,
        });
    }
    Ok(())
}

fn read_text(bytes: &[u8], file: &str) -> Result<CsvTable, LogError> {
    read_rows_above(bytes, file, PARALLEL_BYTES)
}

/// [`read_text`], parsing the rows in chunks on all cores above `parallel_above` bytes.
fn read_rows_above(bytes: &[u8], file: &str, parallel_above: usize) -> Result<CsvTable, LogError> {
    let file_name = || file.to_string();
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(LogError::Empty { file: file_name() });
    }
    check_text(bytes, file)?;
    let format = Format {
        delimiter: detect_delimiter(bytes),
        file,
        parallel_above,
    };
    let mut reader = format.reader(bytes);
    let mut records = reader.byte_records();
    let mut header: Option<Vec<(String, String)>> = None;
    let mut counter = LineCounter {
        bytes,
        offset: 0,
        line: 1,
    };
    // The header and the first data row, which sets each column's kind; the rest after.
    let mut first = None;
    for record in records.by_ref() {
        let record = record.map_err(|e| malformed(file, &e, &mut counter))?;
        let line = counter.line_at(record.position().map_or(0, |p| p.byte()));
        if record.iter().all(|f| f.iter().all(u8::is_ascii_whitespace)) {
            continue;
        }
        check_fields(&record, file, line)?;
        let fields = text_fields(&record);
        let Some(names) = &header else {
            header = Some(parse_header(&fields, file, line)?);
            continue;
        };
        format.check_width(fields.len(), names, line)?;
        let columns: Vec<Values> = fields
            .iter()
            .map(|f| first_cell(f, format.decimal_comma()))
            .collect();
        first = Some((columns, line));
        break;
    }
    let Some(names) = header else {
        return Err(LogError::Empty { file: file_name() });
    };
    let Some((mut columns, line)) = first else {
        return Err(LogError::HeaderOnly { file: file_name() });
    };
    // The rest starts at its first record's first byte, and is numbered from its line.
    let rest_at = record_start(
        bytes,
        (records.reader().position().byte() as usize).min(bytes.len()),
    );
    let rest_line = counter.line_at(rest_at as u64);
    let chunks = format.rest(&bytes[rest_at..], rest_line, &names, &columns)?;
    // Each column grown once to its length, not doubled as the chunks arrive.
    let rows = 1 + chunks.iter().map(|(_, l)| l.len()).sum::<usize>();
    let mut lines = Vec::with_capacity(rows);
    lines.push(line);
    for column in &mut columns {
        column.reserve(rows - column.len());
    }
    for (chunk, chunk_lines) in chunks {
        for (column, more) in columns.iter_mut().zip(chunk) {
            column.append(more);
        }
        lines.extend(chunk_lines);
    }
    let channels = names
        .into_iter()
        .zip(columns)
        .map(|((name, unit), values)| Channel { name, unit, values })
        .collect();
    Ok(CsvTable {
        table: Table {
            channels,
            time_base: None,
            notes: Vec::new(),
            unread: Vec::new(),
        },
        source_lines: lines,
    })
}

/// A run of rows: its columns, and each row's line.
type Parsed = (Vec<Values>, Vec<u64>);

/// Bytes above which the rows are parsed in chunks, on several threads natively.
const PARALLEL_BYTES: usize = 8 << 20;

/// How a file's rows are read: its delimiter, its name for errors, and the size above
/// which they are parsed in parallel.
struct Format<'a> {
    delimiter: u8,
    file: &'a str,
    parallel_above: usize,
}

impl Format<'_> {
    fn decimal_comma(&self) -> bool {
        self.delimiter == b';'
    }

    fn reader<'b>(&self, bytes: &'b [u8]) -> csv::Reader<&'b [u8]> {
        csv::ReaderBuilder::new()
            .delimiter(self.delimiter)
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(bytes)
    }

    /// A row of `found` fields against the header's `names`.
    fn check_width(
        &self,
        found: usize,
        names: &[(String, String)],
        line: u64,
    ) -> Result<(), LogError> {
        if found != names.len() {
            return Err(LogError::Ragged {
                file: self.file.to_string(),
                line,
                expected: names.len(),
                found,
            });
        }
        Ok(())
    }

    /// The rows of `bytes`, whose first line is line `first_line` of the file: parsed
    /// whole, or natively, for a large file without quotes, in chunks of whole lines on
    /// all cores. The chunks in file order; the first error in file order.
    fn rest(
        &self,
        bytes: &[u8],
        first_line: u64,
        names: &[(String, String)],
        kinds: &[Values],
    ) -> Result<Vec<Parsed>, LogError> {
        if bytes.len() > self.parallel_above && !bytes.contains(&b'"') {
            return self.rest_in_parallel(bytes, first_line, names, kinds);
        }
        let lines = (first_line, line_ends(bytes));
        Ok(vec![self.rows(bytes, lines, names, kinds)?])
    }

    /// [`Format::rest`] in one chunk of whole lines per core (one in wasm).
    fn rest_in_parallel(
        &self,
        bytes: &[u8],
        first_line: u64,
        names: &[(String, String)],
        kinds: &[Values],
    ) -> Result<Vec<Parsed>, LogError> {
        let threads = std::thread::available_parallelism().map_or(1, usize::from);
        let mut chunks = Vec::with_capacity(threads);
        let (mut start, mut line) = (0, first_line);
        for k in 1..=threads {
            let aim = (bytes.len() * k / threads).max(start);
            let end = match bytes[aim..].iter().position(|&b| b == b'\n') {
                Some(n) if k < threads => aim + n + 1,
                _ => bytes.len(),
            };
            let count = line_ends(&bytes[start..end]);
            chunks.push((&bytes[start..end], (line, count)));
            line += count;
            start = end;
        }
        #[cfg(not(target_arch = "wasm32"))]
        return std::thread::scope(|scope| {
            let jobs: Vec<_> = chunks
                .into_iter()
                .map(|(chunk, lines)| scope.spawn(move || self.rows(chunk, lines, names, kinds)))
                .collect();
            jobs.into_iter()
                .map(|job| job.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        });
        #[cfg(target_arch = "wasm32")]
        chunks
            .into_iter()
            .map(|(chunk, lines)| self.rows(chunk, lines, names, kinds))
            .collect()
    }

    /// Every data row of `bytes` (its lines numbered from `first_line`, `line_count` line
    /// ends in all), into empty columns of the kinds `kinds` has.
    fn rows(
        &self,
        bytes: &[u8],
        (first_line, line_count): (u64, u64),
        names: &[(String, String)],
        kinds: &[Values],
    ) -> Result<Parsed, LogError> {
        // At most one row per line: room for all, so that no column is copied as it grows.
        let room = line_count as usize + 1;
        let mut columns: Vec<Values> = kinds.iter().map(|k| k.empty_like(room)).collect();
        let mut lines = Vec::with_capacity(room);
        let mut counter = LineCounter {
            bytes,
            offset: 0,
            line: first_line,
        };
        // One record, read into again and again: no allocation per row.
        let mut reader = self.reader(bytes);
        let mut record = csv::ByteRecord::new();
        while reader
            .read_byte_record(&mut record)
            .map_err(|e| malformed(self.file, &e, &mut counter))?
        {
            let line = counter.line_at(record.position().map_or(0, |p| p.byte()));
            if record.iter().all(|f| f.iter().all(u8::is_ascii_whitespace)) {
                continue;
            }
            check_fields(&record, self.file, line)?;
            self.check_width(record.len(), names, line)?;
            let row = Row {
                record: &record,
                file: self.file,
                line,
                decimal_comma: self.decimal_comma(),
            };
            row.push_into(&mut columns, names)?;
            lines.push(line);
        }
        Ok((columns, lines))
    }
}

/// Line numbers from byte offsets, counted once over the file as the reader advances.
struct LineCounter<'a> {
    bytes: &'a [u8],
    offset: usize,
    line: u64,
}

impl LineCounter<'_> {
    /// The line of the first byte at or after `offset` that is neither a line end nor in
    /// a `#` comment (the reader's record positions can point at the blank lines and
    /// comments before a record).
    fn line_at(&mut self, offset: u64) -> u64 {
        let start = record_start(self.bytes, (offset as usize).min(self.bytes.len()));
        if start >= self.offset {
            self.line += line_ends(&self.bytes[self.offset..start]);
            self.offset = start;
        }
        self.line
    }
}

/// The first byte at or after `at` that is neither a line end nor in a `#` comment (no
/// record starts with `#`).
fn record_start(bytes: &[u8], mut at: usize) -> usize {
    loop {
        match bytes.get(at) {
            Some(b'\n' | b'\r') => at += 1,
            Some(b'#') => {
                let rest = &bytes[at..];
                at += rest
                    .iter()
                    .position(|&b| b == b'\n' || b == b'\r')
                    .unwrap_or(rest.len());
            }
            _ => return at,
        }
    }
}

/// How many line ends `bytes` holds: `\n`, `\r\n` and a lone `\r` count one each.
fn line_ends(bytes: &[u8]) -> u64 {
    // The `\n`s in one pass the compiler vectorises; the rarer `\r`s only where any is.
    let newlines = bytes.iter().filter(|&&b| b == b'\n').count();
    let lone_crs = if bytes.contains(&b'\r') {
        let inner = bytes.windows(2).filter(|w| w[0] == b'\r' && w[1] != b'\n');
        inner.count() + usize::from(bytes.last() == Some(&b'\r'))
    } else {
        0
    };
    (newlines + lone_crs) as u64
}

fn malformed(file: &str, e: &csv::Error, counter: &mut LineCounter) -> LogError {
    let line = e.position().map_or(0, |p| counter.line_at(p.byte()));
    LogError::Malformed {
        file: file.to_string(),
        line,
        message: e.to_string(),
    }
}

/// A record's fields within [`MAX_FIELD_BYTES`] and none running over a line end, which
/// only an unclosed quote does in a log.
fn check_fields(record: &csv::ByteRecord, file: &str, line: u64) -> Result<(), LogError> {
    // The record's fields lie end to end in one slice: one look at it clears them all.
    let all = record.as_slice();
    let line_end = all.iter().any(|&b| b == b'\n' || b == b'\r');
    if !line_end && all.len() <= MAX_FIELD_BYTES {
        return Ok(());
    }
    for (i, field) in record.iter().enumerate() {
        if field.contains(&b'\n') || field.contains(&b'\r') {
            return Err(LogError::UnclosedQuote {
                file: file.to_string(),
                line,
                column: i + 1,
            });
        }
        if field.len() > MAX_FIELD_BYTES {
            return Err(LogError::FieldTooLong {
                file: file.to_string(),
                line,
                column: i + 1,
                bytes: field.len(),
                limit: MAX_FIELD_BYTES,
            });
        }
    }
    Ok(())
}

/// The record's fields as text ([`text_field`]).
fn text_fields(record: &csv::ByteRecord) -> Vec<std::borrow::Cow<'_, str>> {
    record.iter().map(text_field).collect()
}

/// A field as text: UTF-8 where it is, Latin-1 where it is not.
fn text_field(field: &[u8]) -> std::borrow::Cow<'_, str> {
    match std::str::from_utf8(field) {
        Ok(text) => std::borrow::Cow::Borrowed(text),
        Err(_) => std::borrow::Cow::Owned(field.iter().map(|&b| char::from(b)).collect()),
    }
}

fn parse_header(
    fields: &[std::borrow::Cow<'_, str>],
    file: &str,
    line: u64,
) -> Result<Vec<(String, String)>, LogError> {
    if fields.len() > MAX_COLUMNS {
        return Err(LogError::TooManyColumns {
            file: file.to_string(),
            line,
            columns: fields.len(),
            limit: MAX_COLUMNS,
        });
    }
    let names: Vec<(String, String)> = fields.iter().map(|f| split_header(f)).collect();
    let mut first_of = std::collections::HashMap::with_capacity(names.len());
    for (i, (name, _)) in names.iter().enumerate() {
        if let Some(&first) = first_of.get(&name.to_ascii_lowercase()) {
            return Err(LogError::DuplicateChannel {
                file: file.to_string(),
                line,
                column: i + 1,
                first: first + 1,
                name: name.clone(),
            });
        }
        first_of.insert(name.to_ascii_lowercase(), i);
    }
    Ok(names)
}

fn first_cell(text: &str, decimal_comma: bool) -> Values {
    match parse_number(text, decimal_comma) {
        Some(v) => Values::Number(vec![v]),
        None => Values::Text(vec![text.trim().to_string()]),
    }
}

/// One data row, where it is in the file, and how its numbers are written.
struct Row<'a> {
    record: &'a csv::ByteRecord,
    file: &'a str,
    line: u64,
    decimal_comma: bool,
}

impl Row<'_> {
    fn push_into(
        &self,
        columns: &mut [Values],
        names: &[(String, String)],
    ) -> Result<(), LogError> {
        let fields = self.record.iter().map(text_field);
        for (i, (column, text)) in columns.iter_mut().zip(fields).enumerate() {
            match column {
                Values::Number(v) => {
                    v.push(parse_number(&text, self.decimal_comma).ok_or_else(|| {
                        LogError::NotANumber {
                            file: self.file.to_string(),
                            line: self.line,
                            column: i + 1,
                            channel: names[i].0.clone(),
                            text: text.trim().to_string(),
                        }
                    })?)
                }
                Values::Text(v) => v.push(text.trim().to_string()),
            }
        }
        Ok(())
    }
}

/// Writes a table as CSV with a `name [unit]` header (plain `name` where there is no unit).
pub fn write_csv(table: &Table, out: impl Write) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    let header: Vec<String> = table
        .channels
        .iter()
        .map(|c| {
            if c.unit.is_empty() {
                c.name.clone()
            } else {
                format!("{} [{}]", c.name, c.unit)
            }
        })
        .collect();
    writer.write_record(&header)?;
    let mut row: Vec<String> = Vec::with_capacity(table.channels.len());
    for r in 0..table.rows() {
        row.clear();
        for c in &table.channels {
            row.push(match &c.values {
                Values::Number(v) => format_number(v.get(r).copied().unwrap_or(f64::NAN)),
                Values::Text(v) => v.get(r).cloned().unwrap_or_default(),
            });
        }
        writer.write_record(&row)?;
    }
    writer.flush()
}

/// A text field for CSV output: quoted where it holds a delimiter, a quote or a line end,
/// and prefixed with `'` where a spreadsheet would run it as a formula (`=`, `+`, `-`,
/// `@`, tab or CR first), as OWASP's advice on CSV injection says.
pub fn csv_field(text: &str) -> std::borrow::Cow<'_, str> {
    let formula = text.starts_with(['=', '+', '-', '@', '\t', '\r']);
    let needs_quotes = text.contains([',', '"', '\n', '\r']);
    if !formula && !needs_quotes {
        return std::borrow::Cow::Borrowed(text);
    }
    let text = if formula {
        format!("'{text}")
    } else {
        text.to_string()
    };
    if needs_quotes {
        std::borrow::Cow::Owned(format!("\"{}\"", text.replace('"', "\"\"")))
    } else {
        std::borrow::Cow::Owned(text)
    }
}

/// Shortest text that reads back to the same f64; NaN as an empty cell.
pub fn format_number(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str =
        "# a comment\ntime [s],vx [km/h],road_true\n0.0,36,dry\n\n0.001,36.5,dry\n0.002,,wet\n";

    #[test]
    fn reads_units_comments_blank_lines_and_text() {
        let t = read_csv(GOOD.as_bytes(), "a.csv").unwrap();
        assert_eq!(t.table.names(), ["time", "vx", "road_true"]);
        assert_eq!(t.table.channel("vx").unwrap().unit, "km/h");
        let vx = t.table.channel("vx").unwrap().numbers().unwrap();
        assert_eq!(&vx[..2], &[36.0, 36.5]);
        assert!(vx[2].is_nan());
        assert_eq!(
            t.table.channel("road_true").unwrap().values,
            Values::Text(vec!["dry".into(), "dry".into(), "wet".into()])
        );
        assert_eq!(t.source_lines, [3, 5, 6]);
    }

    #[test]
    fn an_error_after_a_comment_names_its_own_line() {
        match read_csv(b"time,vx\n0,1\n# a note\nx,2\n", "c.csv") {
            Err(LogError::NotANumber { line: 4, .. }) => {}
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn detects_semicolon_and_tab() {
        for d in [";", "\t"] {
            let text = format!("time{d}vx\n0{d}1\n1{d}2\n");
            let t = read_csv(text.as_bytes(), "d.csv").unwrap();
            assert_eq!(
                t.table.channel("vx").unwrap().numbers().unwrap(),
                &[1.0, 2.0]
            );
        }
    }

    #[test]
    fn errors_name_their_place() {
        assert_eq!(
            read_csv(b"", "e.csv"),
            Err(LogError::Empty {
                file: "e.csv".into()
            })
        );
        assert_eq!(
            read_csv(b"time,vx\n", "h.csv"),
            Err(LogError::HeaderOnly {
                file: "h.csv".into()
            })
        );
        assert_eq!(
            read_csv(b"time,vx\n0,1\n0.1,x1\n", "n.csv"),
            Err(LogError::NotANumber {
                file: "n.csv".into(),
                line: 3,
                column: 2,
                channel: "vx".into(),
                text: "x1".into()
            })
        );
        assert_eq!(
            read_csv(b"time,vx\n0,1\n0.1,2,3\n", "r.csv"),
            Err(LogError::Ragged {
                file: "r.csv".into(),
                line: 3,
                expected: 2,
                found: 3
            })
        );
        assert!(matches!(
            read_csv(b"time,TIME\n0,1\n", "d.csv"),
            Err(LogError::DuplicateChannel {
                column: 2,
                first: 1,
                ..
            })
        ));
    }

    #[test]
    fn bom_latin_1_and_decimal_commas_are_read() {
        let t = read_csv(
            b"\xef\xbb\xbftime;Geschw\xe4 [km/h]\n0;1,5\n0,001;-2,25e1\n",
            "eu.csv",
        )
        .unwrap();
        let names: Vec<&str> = t.table.names();
        assert_eq!(names, ["time", "Geschw\u{e4}"]);
        assert_eq!(t.table.channels[1].unit, "km/h");
        assert_eq!(
            t.table.channel("time").unwrap().numbers().unwrap(),
            &[0.0, 0.001]
        );
        assert_eq!(t.table.channels[1].numbers().unwrap(), &[1.5, -22.5]);
        // With a comma delimiter a comma is a separator, never a decimal point.
        assert!(read_csv(b"time,vx\n0,1,5\n", "c.csv").is_err());
    }

    #[test]
    fn write_then_read_round_trips() {
        let table = Table {
            channels: vec![
                Channel::number("time", "s", vec![0.0, 0.1, 1.0 / 3.0]),
                Channel::number("mu", "", vec![f64::NAN, -0.25, 1e-17]),
                Channel::text("road", vec!["a".into(), "b, with comma".into(), "".into()]),
            ],
            time_base: None,
            notes: Vec::new(),
            unread: Vec::new(),
        };
        let mut bytes = Vec::new();
        write_csv(&table, &mut bytes).unwrap();
        let back = read_csv(&bytes, "rt.csv").unwrap().table;
        assert_eq!(
            back.channel("time").unwrap().numbers().unwrap(),
            &[0.0, 0.1, 1.0 / 3.0]
        );
        assert_eq!(
            back.channel("road").unwrap().values,
            table.channels[2].values
        );
        assert!(back.channel("mu").unwrap().numbers().unwrap()[0].is_nan());
    }

    /// Cases per fuzz property: 256 in CI; `ROADID_FUZZ_CASES=1000000` for a long run.
    #[cfg(not(target_arch = "wasm32"))]
    fn fuzz_cases() -> u32 {
        std::env::var("ROADID_FUZZ_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(256)
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(fuzz_cases()))]
        #[test]
        fn no_input_panics(bytes in proptest::collection::vec(proptest::num::u8::ANY, 0..400)) {
            let _ = read_csv(&bytes, "fuzz.csv");
        }

        /// Rows parsed in chunks (on threads, natively) give the same table, or the same
        /// first error at the same line, as rows parsed whole.
        #[test]
        fn rows_parse_alike_in_chunks_and_whole(text in "[a-z_ ,;\t#\\[\\]0-9.eE+-]{0,40}(\r?\n[0-9 ,;.eEnaif#+-]{0,60}){0,12}") {
            let whole = read_rows_above(text.as_bytes(), "p.csv", usize::MAX);
            let chunks = read_rows_above(text.as_bytes(), "p.csv", 0);
            // Compared as text: NaN cells are equal there.
            proptest::prop_assert_eq!(format!("{whole:?}"), format!("{chunks:?}"));
        }

        /// Text shaped like a log (delimiters, digits, quotes, newlines), through the
        /// whole reader: an error or a log, never a panic.
        #[test]
        fn log_shaped_text_never_panics(text in "[a-z_ ,;\t\"#\\[\\]0-9.eE+-]{0,40}(\n[0-9 ,;.\"eEnaif+-]{0,60}){0,8}") {
            let _ = crate::load_log(text.into_bytes(), "fuzz.csv", &roadid_core::Config::default());
        }
    }
}
