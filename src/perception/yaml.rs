//! Reading a configuration file of this layer from YAML, with the error located at its line
//! and column.

use serde::de::DeserializeOwned;
use thiserror::Error;

/// Malformed YAML or a field of the wrong name or type, at a 1-based line and column.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("{path}:{line}:{column}: {message}")]
pub struct YamlError {
    /// The file (as given; only used in messages).
    pub path: String,
    /// 1-based line (1 when serde_yaml gives no position).
    pub line: usize,
    /// 1-based column (1 when serde_yaml gives no position).
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// Deserializes `text`; `path` names the file in the error.
pub fn from_yaml<T: DeserializeOwned>(text: &str, path: &str) -> Result<T, YamlError> {
    serde_yaml::from_str(text).map_err(|e| {
        let (line, column) = e.location().map_or((1, 1), |l| (l.line(), l.column()));
        YamlError {
            path: path.to_string(),
            line,
            column,
            message: e.to_string(),
        }
    })
}
