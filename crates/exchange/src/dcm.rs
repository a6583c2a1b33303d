//! DCM, the DAMOS data exchange format (`KONSERVIERUNG_FORMAT 2.0`), as INCA and CANape
//! read and write it.
//!
//! Contract:
//! - [`write()`] gives one block per parameter: `FESTWERT` (scalar), `FESTWERTEBLOCK n`
//!   (list), `KENNLINIE n` with `ST/X` (curve), `TEXTSTRING` (text), each with
//!   `LANGNAME` and `EINHEIT_W`. Numbers are written so that they read back to the same
//!   f64. Text with a double quote or a line break cannot be written in DCM: an error.
//! - [`read`] takes any DCM 2.0 file: comments (`*`, `!`), the header, and blocks of any
//!   kind. Blocks it does not model (`KENNFELD`, `STUETZSTELLENVERTEILUNG`,
//!   `FUNKTIONEN`, …) are skipped whole; [`crate::apply`] then skips names that are not
//!   roadid's. Errors name the line.
//! - Written by hand: DCM is a line format of a dozen keywords with no Rust crate for it.

use crate::{ExchangeError, Parameter, Value};

/// Writes the parameters as a DCM 2.0 file.
pub fn write(parameters: &[Parameter]) -> Result<String, ExchangeError> {
    let mut out = String::from(
        "* roadid calibration parameters (docs/calibration-exchange.md)\n\
         KONSERVIERUNG_FORMAT 2.0\n",
    );
    for p in parameters {
        out.push('\n');
        let values = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let head = match &p.value {
            Value::Scalar(_) => format!("FESTWERT {}", p.name),
            Value::Array(v) => format!("FESTWERTEBLOCK {} {}", p.name, v.len()),
            Value::Curve { values, .. } => format!("KENNLINIE {} {}", p.name, values.len()),
            Value::Text(_) => format!("TEXTSTRING {}", p.name),
        };
        out.push_str(&head);
        out.push('\n');
        out.push_str(&format!("   LANGNAME {}\n", quoted(&p.name, &p.long_name)?));
        if let Value::Curve { .. } = p.value {
            out.push_str("   EINHEIT_X \"-\"\n");
        }
        if !matches!(p.value, Value::Text(_)) {
            out.push_str(&format!("   EINHEIT_W {}\n", quoted(&p.name, &p.unit)?));
        }
        match &p.value {
            Value::Scalar(x) => out.push_str(&format!("   WERT {x:?}\n")),
            Value::Array(v) => out.push_str(&format!("   WERT {}\n", values(v))),
            Value::Curve { axis, values: v } => {
                out.push_str(&format!("   ST/X {}\n", values(axis)));
                out.push_str(&format!("   WERT {}\n", values(v)));
            }
            Value::Text(t) => out.push_str(&format!("   TEXT {}\n", quoted(&p.name, t)?)),
        }
        out.push_str("END\n");
    }
    Ok(out)
}

fn quoted(name: &str, text: &str) -> Result<String, ExchangeError> {
    if text.contains(['"', '\n', '\r']) {
        return Err(ExchangeError::Shape {
            name: name.into(),
            message: format!("{text:?}: DCM text cannot hold a double quote or a line break"),
        });
    }
    Ok(format!("\"{text}\""))
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Scalar,
    Array,
    Curve,
    Text,
    /// A block roadid does not model: skipped to its END.
    Other,
}

struct Block {
    kind: Kind,
    name: String,
    line: usize,
    /// The count in the block's head (`FESTWERTEBLOCK name 6`, `… 3 @ 2`), if any.
    declared: Option<usize>,
    long_name: String,
    unit: String,
    axis: Vec<f64>,
    values: Vec<f64>,
    text: Option<String>,
}

/// The text between the first and the last double quote.
fn unquote(rest: &str) -> Option<String> {
    let start = rest.find('"')?;
    let end = rest.rfind('"')?;
    (end > start).then(|| rest[start + 1..end].to_string())
}

fn numbers(rest: &str) -> Result<Vec<f64>, ExchangeError> {
    rest.split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| ExchangeError::NotANumber(t.to_string()))
        })
        .collect()
}

fn block_kind(keyword: &str) -> Option<Kind> {
    Some(match keyword {
        "FESTWERT" => Kind::Scalar,
        "FESTWERTEBLOCK" => Kind::Array,
        "KENNLINIE" | "FESTKENNLINIE" | "GRUPPENKENNLINIE" => Kind::Curve,
        "TEXTSTRING" => Kind::Text,
        "KENNFELD"
        | "FESTKENNFELD"
        | "GRUPPENKENNFELD"
        | "STUETZSTELLENVERTEILUNG"
        | "FUNKTIONEN"
        | "VARIANTENKODIERUNG"
        | "MODULKOPF" => Kind::Other,
        _ => return None,
    })
}

/// Reads the parameters of a DCM 2.0 file; `source` names it in errors.
pub fn read(text: &str, source: &str) -> Result<Vec<Parameter>, ExchangeError> {
    let error = |line: usize, message: String| ExchangeError::Syntax {
        source_name: source.into(),
        line,
        message,
    };
    let mut out = Vec::new();
    let mut header = false;
    let mut open: Option<Block> = None;
    for (i, raw) in text.trim_start_matches('\u{feff}').lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('*') || line.starts_with('!') {
            continue;
        }
        let (keyword, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let rest = rest.trim();
        match &mut open {
            None if keyword == "KONSERVIERUNG_FORMAT" => {
                if rest != "2.0" {
                    return Err(error(
                        line_no,
                        format!("KONSERVIERUNG_FORMAT {rest}: only 2.0 is read"),
                    ));
                }
                header = true;
            }
            None => {
                if !header {
                    return Err(error(
                        line_no,
                        "not a DCM file: no `KONSERVIERUNG_FORMAT 2.0` before the first block"
                            .into(),
                    ));
                }
                let kind = block_kind(keyword)
                    .ok_or_else(|| error(line_no, format!("`{keyword}` is not a DCM block")))?;
                let mut head = rest.split_whitespace();
                let name = head.next().unwrap_or("").to_string();
                let counts: Vec<usize> = head
                    .filter(|t| *t != "@")
                    .filter_map(|t| t.parse().ok())
                    .collect();
                let declared = (!counts.is_empty()).then(|| counts.iter().product());
                if name.is_empty() && kind != Kind::Other {
                    return Err(error(line_no, format!("{keyword} without a name")));
                }
                open = Some(Block {
                    kind,
                    name,
                    line: line_no,
                    declared,
                    long_name: String::new(),
                    unit: "-".into(),
                    axis: Vec::new(),
                    values: Vec::new(),
                    text: None,
                });
            }
            Some(block) if keyword == "END" => {
                let done = std::mem::replace(block, Block::placeholder());
                open = None;
                if let Some(p) = done.finish().map_err(|e| error(line_no, e.to_string()))? {
                    out.push(p);
                }
            }
            Some(block) if block.kind == Kind::Other => {}
            Some(block) => match keyword {
                "LANGNAME" => block.long_name = unquote(rest).unwrap_or_default(),
                "EINHEIT_W" => block.unit = unquote(rest).unwrap_or_else(|| "-".into()),
                "WERT" => block.values.extend(
                    numbers(rest).map_err(|m| error(line_no, format!("{}: {m}", block.name)))?,
                ),
                "ST/X" => block.axis.extend(
                    numbers(rest).map_err(|m| error(line_no, format!("{}: {m}", block.name)))?,
                ),
                "TEXT" => {
                    let t = unquote(rest).ok_or_else(|| {
                        error(line_no, format!("{}: TEXT needs a quoted text", block.name))
                    })?;
                    block.text = Some(t);
                }
                // Attributes that do not change a value.
                "EINHEIT_X" | "EINHEIT_Y" | "FUNKTION" | "DISPLAYNAME" | "VAR" | "ST/Y" => {}
                other => {
                    return Err(error(
                        line_no,
                        format!("{}: `{other}` is not a DCM attribute", block.name),
                    ))
                }
            },
        }
    }
    if let Some(block) = open {
        return Err(error(block.line, format!("{}: no END", block.name)));
    }
    if !header {
        return Err(error(
            1,
            "not a DCM file: no `KONSERVIERUNG_FORMAT 2.0`".into(),
        ));
    }
    Ok(out)
}

impl Block {
    fn placeholder() -> Block {
        Block {
            kind: Kind::Other,
            name: String::new(),
            line: 0,
            declared: None,
            long_name: String::new(),
            unit: String::new(),
            axis: Vec::new(),
            values: Vec::new(),
            text: None,
        }
    }

    fn finish(self) -> Result<Option<Parameter>, ExchangeError> {
        if let Some(n) = self
            .declared
            .filter(|_| matches!(self.kind, Kind::Array | Kind::Curve))
        {
            if self.values.len() != n {
                return Err(ExchangeError::Shape {
                    name: self.name,
                    message: format!("{n} values declared, {} given", self.values.len()),
                });
            }
        }
        let value = match self.kind {
            Kind::Other => return Ok(None),
            Kind::Scalar => Value::scalar(&self.name, "FESTWERT", &self.values)?,
            Kind::Array => Value::Array(self.values),
            Kind::Curve => Value::curve(&self.name, self.axis, self.values)?,
            Kind::Text => Value::Text(self.text.ok_or_else(|| ExchangeError::Shape {
                name: self.name.clone(),
                message: "TEXTSTRING without TEXT".into(),
            })?),
        };
        Ok(Some(Parameter {
            name: self.name,
            long_name: self.long_name,
            unit: self.unit,
            value,
        }))
    }
}
