//! Calibration data exchange: roadid's configuration as the parameters calibration tools
//! (INCA, CANape, …) import, in DCM and CDFX.
//!
//! Contract:
//! - [`parameters`] lists a configuration's calibration parameters: every field of
//!   `vehicle`, `estimator`, `input.driveline` and `input.brakes` under the name
//!   `roadid_<section>_<key>` (the config keys, so the CLI's contract names them too),
//!   and the road table as `roadid_road_c1|c2|c3` (one value per road, in table order),
//!   `roadid_road_name_<i>` (text), and the derived `roadid_road_mu_max` and
//!   `roadid_road_s_op` as curves over the road index. `docs/calibration-exchange.md`
//!   lists them all.
//! - [`apply`] is the inverse: parameters onto a base configuration (usually the
//!   default). The base's JSON shape is the schema: a known name takes the type of the
//!   field it names (a flag from 0/1, a text, a number or a list), an unknown `roadid_`
//!   name is an error (a typo must not pass silently), other names are another
//!   function's data and are skipped. A road table, if present, is replaced whole and
//!   needs c1, c2, c3 and the names with one value per road. The derived curves are not
//!   read back: they follow from c1–c3. The channel mapping is not calibration data; it
//!   stays the base's. The result is validated by the core.
//! - [`dcm`] and [`cdfx`] write and read these parameters; `config → format → config`
//!   gives the same configuration back (tests check it).

pub mod cdfx;
pub mod dcm;

use roadid_core::{Config, Road};
use serde_json::{Map, Value as Json};

/// A parameter's value, in the shapes both formats know.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// DCM `FESTWERT`, CDFX `VALUE`.
    Scalar(f64),
    /// DCM `FESTWERTEBLOCK`, CDFX `VALUE_ARRAY`.
    Array(Vec<f64>),
    /// DCM `KENNLINIE`, CDFX `CURVE`: values over an axis.
    Curve { axis: Vec<f64>, values: Vec<f64> },
    /// DCM `TEXTSTRING`, CDFX `ASCII`.
    Text(String),
}

impl Value {
    /// The one value of a scalar block (`block` names its kind in the error).
    pub fn scalar(name: &str, block: &str, values: &[f64]) -> Result<Value, ExchangeError> {
        match values {
            [x] => Ok(Value::Scalar(*x)),
            _ => Err(shape(
                name,
                format!("{block} has {} values, not one", values.len()),
            )),
        }
    }

    /// A curve whose axis and values pair up.
    pub fn curve(name: &str, axis: Vec<f64>, values: Vec<f64>) -> Result<Value, ExchangeError> {
        if axis.len() != values.len() {
            return Err(shape(
                name,
                format!("{} axis points and {} values", axis.len(), values.len()),
            ));
        }
        Ok(Value::Curve { axis, values })
    }
}

/// One calibration parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    /// What an engineer reads in the tool (DCM `LANGNAME`, CDFX `LONG-NAME`).
    pub long_name: String,
    /// Physical unit of the values ("-" when none).
    pub unit: String,
    pub value: Value,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExchangeError {
    #[error("{source_name}:{line}: {message}")]
    Syntax {
        source_name: String,
        line: usize,
        message: String,
    },
    #[error("{0}: not a roadid parameter (the names are in docs/calibration-exchange.md)")]
    Unknown(String),
    #[error("{name}: {message}")]
    Shape { name: String, message: String },
    #[error("road table: {0}")]
    Roads(String),
    #[error("{0}")]
    Invalid(String),
    #[error("`{0}` is not a number")]
    NotANumber(String),
    #[error(transparent)]
    Config(#[from] roadid_io::ConfigFileError),
    /// An error of the file `name` that does not say its place itself.
    #[error("{name}: {error}")]
    In {
        name: String,
        error: Box<ExchangeError>,
    },
    #[error("CDFX: the document could not be written: {0}")]
    Write(String),
}

const PREFIX: &str = "roadid_";

/// The configuration sections that are calibration data: (name part, JSON path).
const SECTIONS: [(&str, &[&str]); 4] = [
    ("vehicle", &["vehicle"]),
    ("estimator", &["estimator"]),
    ("driveline", &["input", "driveline"]),
    ("brakes", &["input", "brakes"]),
];

/// The unit a config key's suffix states, and the key without it.
fn unit_of(key: &str) -> (&'static str, &str) {
    const SUFFIXES: [(&str, &str); 8] = [
        ("_kg_m2", "kg*m^2"),
        ("_nm_per_bar", "Nm/bar"),
        ("_m_s", "m/s"),
        ("_kg", "kg"),
        ("_m", "m"),
        ("_s", "s"),
        ("_n", "N"),
        ("_nm", "Nm"),
    ];
    SUFFIXES
        .iter()
        .find_map(|(suffix, unit)| Some((*unit, key.strip_suffix(suffix)?)))
        .unwrap_or(("-", key))
}

fn section<'a>(json: &'a Json, path: &[&str]) -> Option<&'a Map<String, Json>> {
    path.iter()
        .try_fold(json, |node, key| node.get(key))?
        .as_object()
}

fn section_mut<'a>(json: &'a mut Json, path: &[&str]) -> Option<&'a mut Map<String, Json>> {
    path.iter()
        .try_fold(json, |node, key| node.get_mut(key))?
        .as_object_mut()
}

fn leaf(part: &str, key: &str, value: &Json) -> Option<Parameter> {
    let name = format!("{PREFIX}{part}_{key}");
    let (unit, quantity) = unit_of(key);
    let long_name = format!("{} ({part})", quantity.replace('_', " "));
    let value = match value {
        Json::Bool(b) => Value::Scalar(if *b { 1.0 } else { 0.0 }),
        Json::Number(n) => Value::Scalar(n.as_f64()?),
        Json::String(s) => Value::Text(s.clone()),
        Json::Array(items) => Value::Array(items.iter().filter_map(Json::as_f64).collect()),
        _ => return None,
    };
    Some(Parameter {
        name,
        long_name,
        unit: unit.into(),
        value,
    })
}

fn road_parameters(roads: &[Road]) -> Vec<Parameter> {
    let index: Vec<f64> = (0..roads.len()).map(|j| j as f64).collect();
    let column = |f: fn(&Road) -> f64| roads.iter().map(f).collect::<Vec<_>>();
    let parameter = |name: &str, long_name: &str, value| Parameter {
        name: format!("{PREFIX}road_{name}"),
        long_name: long_name.into(),
        unit: "-".into(),
        value,
    };
    let peaks: Vec<_> = roads.iter().map(Road::peak).collect();
    let curve = |values: Vec<f64>| Value::Curve {
        axis: index.clone(),
        values,
    };
    let mut out = vec![
        parameter(
            "c1",
            "Burckhardt c1 per road",
            Value::Array(column(|r| r.c1)),
        ),
        parameter(
            "c2",
            "Burckhardt c2 per road",
            Value::Array(column(|r| r.c2)),
        ),
        parameter(
            "c3",
            "Burckhardt c3 per road",
            Value::Array(column(|r| r.c3)),
        ),
        parameter(
            "mu_max",
            "maximum friction per road (derived from c1-c3)",
            curve(peaks.iter().map(|p| p.mu_max).collect()),
        ),
        parameter(
            "s_op",
            "optimal slip per road (derived from c1-c3)",
            curve(peaks.iter().map(|p| p.optimal_slip).collect()),
        ),
    ];
    out.extend(roads.iter().enumerate().map(|(j, road)| {
        parameter(
            &format!("name_{j}"),
            &format!("name of road {j}"),
            Value::Text(road.name.clone()),
        )
    }));
    out
}

/// The calibration parameters of `config`, in a stable order.
pub fn parameters(config: &Config) -> Vec<Parameter> {
    let json = serde_json::to_value(config).unwrap_or(Json::Null);
    let mut out = Vec::new();
    for (part, path) in SECTIONS {
        if let Some(fields) = section(&json, path) {
            out.extend(fields.iter().filter_map(|(key, v)| leaf(part, key, v)));
        }
    }
    out.extend(road_parameters(&config.roads));
    out
}

fn shape(name: &str, message: impl Into<String>) -> ExchangeError {
    ExchangeError::Shape {
        name: name.into(),
        message: message.into(),
    }
}

/// `value` in the JSON type of the field it replaces.
fn as_json_like(name: &str, value: &Value, like: &Json) -> Result<Json, ExchangeError> {
    let number = |x: f64| {
        serde_json::Number::from_f64(x)
            .map(Json::Number)
            .ok_or_else(|| shape(name, format!("{x} is not a finite number")))
    };
    match (like, value) {
        (Json::Bool(_), Value::Scalar(x)) if *x == 0.0 || *x == 1.0 => Ok(Json::Bool(*x == 1.0)),
        (Json::Bool(_), _) => Err(shape(name, "is a flag: 0 or 1")),
        (Json::Number(_), Value::Scalar(x)) => number(*x),
        (Json::Number(_), _) => Err(shape(name, "is a single value (FESTWERT, VALUE)")),
        (Json::String(_), Value::Text(t)) => Ok(Json::String(t.clone())),
        (Json::String(_), _) => Err(shape(name, "is a text (TEXTSTRING, ASCII)")),
        (Json::Array(_), Value::Array(v)) => v.iter().map(|&x| number(x)).collect(),
        (Json::Array(_), _) => Err(shape(name, "is a list (FESTWERTEBLOCK, VALUE_ARRAY)")),
        _ => Err(shape(name, "cannot be set")),
    }
}

fn array<'a>(found: &'a [&Parameter], name: &str) -> Result<Option<&'a [f64]>, ExchangeError> {
    match found.iter().find(|p| p.name == name) {
        None => Ok(None),
        Some(Parameter {
            value: Value::Array(v),
            ..
        }) => Ok(Some(v)),
        Some(_) => Err(shape(name, "is a list with one value per road")),
    }
}

/// The road table the parameters give, if they give one.
fn roads_from(found: &[&Parameter]) -> Result<Option<Vec<Road>>, ExchangeError> {
    let name_of = |j: usize| format!("{PREFIX}road_name_{j}");
    let names: Vec<&Parameter> = found
        .iter()
        .copied()
        .filter(|p| p.name.starts_with(&format!("{PREFIX}road_name_")))
        .collect();
    let coefficients = ["c1", "c2", "c3"].map(|c| array(found, &format!("{PREFIX}road_{c}")));
    let [c1, c2, c3] = coefficients;
    let (c1, c2, c3) = (c1?, c2?, c3?);
    if names.is_empty() && c1.is_none() && c2.is_none() && c3.is_none() {
        return Ok(None);
    }
    let (Some(c1), Some(c2), Some(c3)) = (c1, c2, c3) else {
        return Err(ExchangeError::Roads(
            "roadid_road_c1, roadid_road_c2 and roadid_road_c3 go together".into(),
        ));
    };
    let n = c1.len();
    if c2.len() != n || c3.len() != n || names.len() != n {
        return Err(ExchangeError::Roads(format!(
            "{} c1, {} c2, {} c3 and {} names: one of each per road",
            n,
            c2.len(),
            c3.len(),
            names.len()
        )));
    }
    (0..n)
        .map(|j| {
            let name = found
                .iter()
                .find(|p| p.name == name_of(j))
                .ok_or_else(|| ExchangeError::Roads(format!("{} is missing", name_of(j))))?;
            match &name.value {
                Value::Text(t) => Ok(Road::new(t.clone(), c1[j], c2[j], c3[j])),
                _ => Err(shape(&name.name, "is a text (TEXTSTRING, ASCII)")),
            }
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

/// `params` applied onto `base`; see the module docs.
pub fn apply(base: &Config, params: &[Parameter]) -> Result<Config, ExchangeError> {
    let mut json = serde_json::to_value(base).map_err(|e| ExchangeError::Invalid(e.to_string()))?;
    let mut road_params = Vec::new();
    for p in params.iter().filter(|p| p.name.starts_with(PREFIX)) {
        let rest = &p.name[PREFIX.len()..];
        if let Some(road) = rest.strip_prefix("road_") {
            let derived = road == "mu_max" || road == "s_op";
            let known = derived || ["c1", "c2", "c3"].contains(&road) || road.starts_with("name_");
            if !known {
                return Err(ExchangeError::Unknown(p.name.clone()));
            }
            if !derived {
                road_params.push(p);
            }
            continue;
        }
        let target = SECTIONS.iter().find_map(|(part, path)| {
            let key = rest.strip_prefix(part)?.strip_prefix('_')?;
            Some((*path, key))
        });
        let Some((path, key)) = target else {
            return Err(ExchangeError::Unknown(p.name.clone()));
        };
        let fields =
            section_mut(&mut json, path).ok_or_else(|| ExchangeError::Unknown(p.name.clone()))?;
        let like = fields
            .get(key)
            .ok_or_else(|| ExchangeError::Unknown(p.name.clone()))?;
        let value = as_json_like(&p.name, &p.value, like)?;
        fields.insert(key.to_string(), value);
    }
    let mut config: Config =
        serde_json::from_value(json).map_err(|e| ExchangeError::Invalid(e.to_string()))?;
    if let Some(roads) = roads_from(&road_params)? {
        config.roads = roads;
    }
    config
        .validate()
        .map_err(|e| ExchangeError::Invalid(e.to_string()))?;
    Ok(config)
}

/// The exchange formats, by the names the CLI takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Json,
    Dcm,
    Cdfx,
}

impl Format {
    /// The format a file's content or name says: JSON (`{`), CDFX (XML), else DCM.
    pub fn sniff(name: &str, text: &str) -> Format {
        let lower = name.to_ascii_lowercase();
        let start = text.trim_start_matches('\u{feff}').trim_start();
        if lower.ends_with(".json") || start.starts_with('{') {
            Format::Json
        } else if lower.ends_with(".cdfx") || lower.ends_with(".xml") || start.starts_with('<') {
            Format::Cdfx
        } else {
            Format::Dcm
        }
    }
}

/// Writes `config` in `format`.
pub fn export(config: &Config, format: Format) -> Result<String, ExchangeError> {
    match format {
        Format::Json => Ok(roadid_io::write_config(config)),
        Format::Dcm => dcm::write(&parameters(config)),
        Format::Cdfx => cdfx::write(&parameters(config)),
    }
}

/// Reads a configuration in any of the formats (sniffed), onto the default one. The
/// message of an error names `name` once, with the line where there is one.
pub fn import(name: &str, text: &str) -> Result<Config, ExchangeError> {
    import_onto(&Config::default(), name, text)
}

/// As [`import`], but DCM and CDFX parameters go onto `base` (what the workbench has),
/// so a file with a few parameters changes only those. JSON is a whole configuration.
pub fn import_onto(base: &Config, name: &str, text: &str) -> Result<Config, ExchangeError> {
    let read = match Format::sniff(name, text) {
        Format::Json => return Ok(roadid_io::read_config(text, name)?),
        Format::Dcm => dcm::read(text, name),
        Format::Cdfx => cdfx::read(text, name),
    };
    let located = |e: ExchangeError| match e {
        ExchangeError::Syntax { .. } => e,
        other => ExchangeError::In {
            name: name.to_string(),
            error: Box::new(other),
        },
    };
    let parameters = read.map_err(located)?;
    apply(base, &parameters).map_err(located)
}
