//! CDFX, the ASAM Calibration Data Format 2.0 (XML), written and read with `quick-xml`.
//!
//! Contract:
//! - [`write()`] gives an `MSRSW` document (category `CDF20`) with one `SW-INSTANCE` per
//!   parameter in one `SW-INSTANCE-TREE`: category `VALUE` (scalar), `VALUE_ARRAY`
//!   (list), `CURVE` (values with a `STD_AXIS`), or `ASCII` (text). Values are physical
//!   (`SW-VALUES-PHYS`), numbers in `V`, text in `VT`, written to read back to the same
//!   f64. Text is XML-escaped by `quick-xml`.
//! - [`read`] takes the `SW-INSTANCE`s of any CDF 2.0 file with those categories; other
//!   categories (maps, axes of their own) are skipped, and [`crate::apply`] skips names
//!   that are not roadid's. Text may come as character data, entities or CDATA.
//! - Malformed XML, and a file that ends with an element still open (cut off), are
//!   errors naming the byte position.

use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::{Reader, Writer};

use crate::{ExchangeError, Parameter, Value};

/// Writes the parameters as a CDF 2.0 document.
pub fn write(parameters: &[Parameter]) -> Result<String, ExchangeError> {
    let failed = |e: &dyn std::fmt::Display| ExchangeError::Write(e.to_string());
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .map_err(|e| failed(&e))?;
    w.write_event(Event::DocType(BytesText::from_escaped(
        r#"MSRSW PUBLIC "-//ASAM//DTD CALIBRATION DATA FORMAT:V2.0.0:LAI:IAI:XML:CDF200.XSD//EN" "cdf_v2.0.0.sl.dtd""#,
    )))
    .map_err(|e| failed(&e))?;
    element(&mut w, "MSRSW", |w| {
        text(w, "SHORT-NAME", "roadid")?;
        text(w, "CATEGORY", "CDF20")?;
        element(w, "SW-SYSTEMS", |w| {
            element(w, "SW-SYSTEM", |w| {
                text(w, "SHORT-NAME", "roadid")?;
                element(w, "SW-INSTANCE-SPEC", |w| {
                    element(w, "SW-INSTANCE-TREE", |w| {
                        text(w, "SHORT-NAME", "roadid")?;
                        text(w, "CATEGORY", "NO_VCD")?;
                        parameters.iter().try_for_each(|p| instance(w, p))
                    })
                })
            })
        })
    })
    .map_err(|e| failed(&e))?;
    String::from_utf8(w.into_inner()).map_err(|e| failed(&e))
}

type W = Writer<Vec<u8>>;

/// `<tag>…</tag>` with `inner` writing the content.
fn element(
    w: &mut W,
    tag: &str,
    inner: impl FnOnce(&mut W) -> std::io::Result<()>,
) -> std::io::Result<()> {
    w.create_element(tag).write_inner_content(inner)?;
    Ok(())
}

fn text(w: &mut W, tag: &str, content: &str) -> std::io::Result<()> {
    w.create_element(tag)
        .write_text_content(BytesText::new(content))?;
    Ok(())
}

fn numbers(w: &mut W, values: &[f64]) -> std::io::Result<()> {
    element(w, "SW-VALUES-PHYS", |w| {
        values
            .iter()
            .try_for_each(|v| text(w, "V", &format!("{v:?}")))
    })
}

fn instance(w: &mut W, p: &Parameter) -> std::io::Result<()> {
    let category = match p.value {
        Value::Scalar(_) => "VALUE",
        Value::Array(_) => "VALUE_ARRAY",
        Value::Curve { .. } => "CURVE",
        Value::Text(_) => "ASCII",
    };
    element(w, "SW-INSTANCE", |w| {
        text(w, "SHORT-NAME", &p.name)?;
        text(w, "LONG-NAME", &p.long_name)?;
        text(w, "CATEGORY", category)?;
        element(w, "SW-VALUE-CONT", |w| {
            if !matches!(p.value, Value::Text(_)) {
                text(w, "UNIT-DISPLAY-NAME", &p.unit)?;
            }
            match &p.value {
                Value::Scalar(x) => numbers(w, &[*x]),
                Value::Array(v) | Value::Curve { values: v, .. } => numbers(w, v),
                Value::Text(t) => element(w, "SW-VALUES-PHYS", |w| text(w, "VT", t)),
            }
        })?;
        match &p.value {
            Value::Curve { axis, .. } => element(w, "SW-AXIS-CONTS", |w| {
                element(w, "SW-AXIS-CONT", |w| {
                    text(w, "CATEGORY", "STD_AXIS")?;
                    text(w, "UNIT-DISPLAY-NAME", "-")?;
                    numbers(w, axis)
                })
            }),
            _ => Ok(()),
        }
    })
}

/// One `SW-INSTANCE` as it is read.
#[derive(Default)]
struct Instance {
    name: String,
    long_name: String,
    category: String,
    unit: String,
    values: Vec<f64>,
    axis: Vec<f64>,
    text: Option<String>,
}

impl Instance {
    fn finish(self) -> Result<Option<Parameter>, ExchangeError> {
        let value = match self.category.as_str() {
            "VALUE" | "BOOLEAN" => Value::scalar(&self.name, "a VALUE", &self.values)?,
            "VALUE_ARRAY" => Value::Array(self.values),
            "CURVE" => Value::curve(&self.name, self.axis, self.values)?,
            "ASCII" => Value::Text(self.text.unwrap_or_default()),
            _ => return Ok(None),
        };
        Ok(Some(Parameter {
            name: self.name,
            long_name: self.long_name,
            unit: if self.unit.is_empty() {
                "-".into()
            } else {
                self.unit
            },
            value,
        }))
    }
}

/// Reads the parameters of a CDF 2.0 document; `source` names it in errors.
pub fn read(xml: &str, source: &str) -> Result<Vec<Parameter>, ExchangeError> {
    let text = xml.trim_start_matches('\u{feff}');
    let mut reader = Reader::from_str(text);
    let error = |reader: &Reader<&[u8]>, message: String| ExchangeError::Syntax {
        source_name: source.into(),
        line: 0,
        message: format!("byte {}: {message}", reader.buffer_position()),
    };
    let mut path: Vec<String> = Vec::new();
    let mut current: Option<Instance> = None;
    // The text of the innermost open element: text nodes and entity references
    // (`&lt;` and the like arrive as their own events) joined.
    let mut pending = String::new();
    let mut out = Vec::new();
    let mut root_seen = false;
    loop {
        let event = reader.read_event().map_err(|e| {
            // A syntax error at the very end is a file cut off inside a tag.
            match path.last() {
                Some(open) if reader.buffer_position() >= text.len() as u64 => error(
                    &reader,
                    format!("the file ends inside <{open}>: it is cut off"),
                ),
                _ => error(&reader, e.to_string()),
            }
        })?;
        match event {
            Event::Start(e) => {
                let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if path.is_empty() {
                    if tag != "MSRSW" {
                        return Err(error(
                            &reader,
                            format!("not a CDF file: the root is <{tag}>, not <MSRSW>"),
                        ));
                    }
                    root_seen = true;
                }
                if tag == "SW-INSTANCE" {
                    current = Some(Instance::default());
                }
                pending.clear();
                path.push(tag);
            }
            Event::Text(t) => {
                let text = t.decode().map_err(|e| error(&reader, e.to_string()))?;
                pending.push_str(&text);
            }
            Event::CData(t) => {
                let text = t.decode().map_err(|e| error(&reader, e.to_string()))?;
                pending.push_str(&text);
            }
            Event::GeneralRef(r) => {
                let resolved = match r.resolve_char_ref() {
                    Ok(Some(c)) => Some(c.to_string()),
                    _ => {
                        let name = r.decode().map_err(|e| error(&reader, e.to_string()))?;
                        quick_xml::escape::resolve_xml_entity(&name).map(str::to_string)
                    }
                };
                let resolved =
                    resolved.ok_or_else(|| error(&reader, "an unknown entity reference".into()))?;
                pending.push_str(&resolved);
            }
            Event::End(_) => {
                if let Some(instance) = current.as_mut() {
                    take_text(instance, &path, pending.trim())
                        .map_err(|e| error(&reader, e.to_string()))?;
                }
                pending.clear();
                if path.pop().as_deref() == Some("SW-INSTANCE") {
                    if let Some(instance) = current.take() {
                        if let Some(p) = instance
                            .finish()
                            .map_err(|e| error(&reader, e.to_string()))?
                        {
                            out.push(p);
                        }
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = path.last() {
        return Err(error(
            &reader,
            format!("the file ends inside <{open}>: it is cut off"),
        ));
    }
    if !root_seen {
        return Err(error(&reader, "not a CDF file: no <MSRSW> element".into()));
    }
    Ok(out)
}

/// Files a text node of an `SW-INSTANCE` by where it stands.
fn take_text(instance: &mut Instance, path: &[String], content: &str) -> Result<(), ExchangeError> {
    let tail: Vec<&str> = path.iter().rev().take(4).map(String::as_str).collect();
    let in_axis = path.iter().any(|t| t == "SW-AXIS-CONT");
    let number = || {
        content.parse::<f64>().map_err(|_| ExchangeError::Shape {
            name: instance.name.clone(),
            message: format!("`{content}` is not a number"),
        })
    };
    match tail.as_slice() {
        ["SHORT-NAME", "SW-INSTANCE", ..] => instance.name = content.into(),
        ["LONG-NAME", "SW-INSTANCE", ..] => instance.long_name = content.into(),
        ["CATEGORY", "SW-INSTANCE", ..] => instance.category = content.into(),
        ["UNIT-DISPLAY-NAME", "SW-VALUE-CONT", ..] => instance.unit = content.into(),
        ["V", "SW-VALUES-PHYS", ..] if in_axis => instance.axis.push(number()?),
        ["V", "SW-VALUES-PHYS", ..] => instance.values.push(number()?),
        ["VT", "SW-VALUES-PHYS", ..] => instance.text = Some(content.into()),
        _ => {}
    }
    Ok(())
}
