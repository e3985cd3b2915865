//! The per-user profile file: the TCP offset calibration of one user, saved and loaded as
//! YAML.
//!
//! ```yaml
//! user: alice
//! tcp_offset_m: [0.012, -0.034, 0.051]
//! samples_used: 38
//! samples_rejected: 2
//! spread_m: 0.004
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::TcpOffset;
use crate::perception::frames::Vector3;
use crate::perception::yaml::{YamlError, from_yaml};

/// A user's calibration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UserProfile {
    /// Who this is (any non-empty label).
    pub user: String,
    /// Gaze point minus TCP in the robot base frame, metres.
    pub tcp_offset_m: [f64; 3],
    /// Samples averaged at calibration.
    pub samples_used: usize,
    /// Samples rejected as outliers at calibration.
    pub samples_rejected: usize,
    /// RMS spread of the used samples, metres.
    pub spread_m: f64,
}

/// Why a profile cannot be read or written.
#[derive(Debug, Error)]
pub enum ProfileError {
    /// The file cannot be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Malformed YAML or a wrong field.
    #[error(transparent)]
    Yaml(#[from] YamlError),
    /// Well-formed but unusable values.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

impl UserProfile {
    /// A profile from a calibration.
    pub fn new(user: &str, offset: &TcpOffset) -> Self {
        let o = offset.offset.coords;
        UserProfile {
            user: user.to_string(),
            tcp_offset_m: [o.x, o.y, o.z],
            samples_used: offset.used,
            samples_rejected: offset.rejected,
            spread_m: offset.spread_m,
        }
    }

    /// The calibration stored in the profile.
    pub fn tcp_offset(&self) -> TcpOffset {
        let [x, y, z] = self.tcp_offset_m;
        TcpOffset {
            offset: Vector3::new(x, y, z),
            used: self.samples_used,
            rejected: self.samples_rejected,
            spread_m: self.spread_m,
        }
    }

    /// Parses and checks profile YAML; `name` labels errors.
    pub fn parse(text: &str, name: &str) -> Result<Self, ProfileError> {
        let profile: UserProfile = from_yaml(text, name)?;
        let invalid = |message: &str| ProfileError::Invalid {
            path: name.to_string(),
            message: message.to_string(),
        };
        if profile.user.trim().is_empty() {
            return Err(invalid("`user` must not be empty"));
        }
        if !profile.tcp_offset_m.iter().all(|c| c.is_finite()) {
            return Err(invalid(
                "`tcp_offset_m` must be three finite numbers (metres)",
            ));
        }
        if !(profile.spread_m.is_finite() && profile.spread_m >= 0.0) {
            return Err(invalid(
                "`spread_m` must be a finite non-negative number (metres)",
            ));
        }
        Ok(profile)
    }

    /// The profile as YAML.
    pub fn to_yaml(&self) -> String {
        // Serialising plain numbers, strings and integers cannot fail.
        serde_yaml::to_string(self).unwrap_or_default()
    }

    /// Reads a profile file.
    pub fn load(path: &Path) -> Result<Self, ProfileError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ProfileError::Io {
            path: name.clone(),
            source,
        })?;
        UserProfile::parse(&text, &name)
    }

    /// Writes the profile file.
    pub fn save(&self, path: &Path) -> Result<(), ProfileError> {
        std::fs::write(path, self.to_yaml()).map_err(|source| ProfileError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}
