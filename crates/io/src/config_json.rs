//! The configuration as JSON, in and out: the CLI's `--config` files and the workbench's
//! parameter-set export and import read and write it the same way.
//!
//! Contract: [`read_config`] parses and validates; a syntax or key error names
//! `source:line:column`, a validation error names the field (the core's message).
//! [`write_config`] writes what [`read_config`] reads back to the same value.

use roadid_core::Config;

/// Parses and validates a configuration; `source` names it in errors.
pub fn read_config(text: &str, source: &str) -> Result<Config, ConfigFileError> {
    let config: Config = serde_json::from_str(text).map_err(|e| {
        // serde_json's message ends "at line L column C": say that once, as source:line:column.
        let message = e.to_string();
        let message = message
            .rsplit_once(" at line ")
            .map_or(message.as_str(), |m| m.0);
        ConfigFileError::Syntax {
            source_name: source.to_string(),
            line: e.line(),
            column: e.column(),
            message: message.to_string(),
        }
    })?;
    config
        .validate()
        .map_err(|error| ConfigFileError::Invalid {
            source_name: source.to_string(),
            error,
        })?;
    Ok(config)
}

/// Why a configuration file was refused: where, and what the JSON reader or the core's
/// validation said.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigFileError {
    #[error("{source_name}:{line}:{column}: {message}")]
    Syntax {
        source_name: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{source_name}: {error}")]
    Invalid {
        source_name: String,
        error: roadid_core::ConfigError,
    },
}

/// The configuration as pretty JSON, the format `roadid config default` prints.
pub fn write_config(config: &Config) -> String {
    serde_json::to_string_pretty(config).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_located_errors() {
        let mut config = Config::default();
        config.roads[3].c1 = 0.9;
        config.input.channels.insert("vx".into(), "VehSpd".into());
        assert_eq!(read_config(&write_config(&config), "set.json"), Ok(config));
        let err = read_config("{\n  \"vehicle\": {},\n  \"bogus\": 1\n}", "bad.json")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("bad.json:2:"), "{err}");
        let invalid =
            write_config(&Config::default()).replace("\"window_s\": 0.2", "\"window_s\": -1.0");
        let err = read_config(&invalid, "neg.json").unwrap_err().to_string();
        assert!(
            err.contains("window_s") && err.starts_with("neg.json: "),
            "{err}"
        );
    }
}
