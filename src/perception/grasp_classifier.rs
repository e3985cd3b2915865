//! The grasp-state classifier: open / closed holding / closed empty from tendon tension,
//! motor voltage and fingertip force, with thresholds from a calibration file and hysteresis
//! so that a signal near a threshold does not make the state flicker.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::grasp::{GloveReading, GraspState};
use super::yaml::{YamlError, from_yaml};

/// Thresholds, in the calibration file's YAML form (SI units).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GraspCalibration {
    /// Tendon tension above which the glove counts as closed, N.
    pub closed_tension_n: f64,
    /// Motor voltage above which the glove counts as closed (driving or holding), V.
    pub closed_voltage_v: f64,
    /// Largest fingertip force above which a closed hand holds something, N.
    pub holding_force_n: f64,
    /// Each threshold is lowered by this fraction to leave a state, raised to enter it.
    pub hysteresis: f64,
}

/// A calibration file that cannot be used.
#[derive(Debug, Error)]
pub enum CalibrationError {
    /// YAML syntax or schema error, with its position.
    #[error(transparent)]
    Yaml(#[from] YamlError),
    /// A threshold that is not positive and finite, or a hysteresis outside `0..0.5`.
    #[error("{file}: {field} = {value} is out of range")]
    Range {
        /// The file name.
        file: String,
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

impl GraspCalibration {
    /// Reads a calibration from YAML text; `name` names it in errors.
    pub fn from_yaml(text: &str, name: &str) -> Result<Self, CalibrationError> {
        let c: GraspCalibration = from_yaml(text, name)?;
        for (field, value) in [
            ("closed_tension_n", c.closed_tension_n),
            ("closed_voltage_v", c.closed_voltage_v),
            ("holding_force_n", c.holding_force_n),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(CalibrationError::Range {
                    file: name.to_string(),
                    field,
                    value,
                });
            }
        }
        if !(0.0..0.5).contains(&c.hysteresis) {
            return Err(CalibrationError::Range {
                file: name.to_string(),
                field: "hysteresis",
                value: c.hysteresis,
            });
        }
        Ok(c)
    }
}

/// The classifier: remembers its state for the hysteresis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspClassifier {
    calibration: GraspCalibration,
    state: GraspState,
}

impl GraspClassifier {
    /// Starts open.
    pub fn new(calibration: GraspCalibration) -> Self {
        GraspClassifier {
            calibration,
            state: GraspState::Open,
        }
    }

    /// The current state.
    pub fn state(&self) -> GraspState {
        self.state
    }

    /// Reads one sample and returns the state. A sample with a non-finite value is ignored.
    pub fn update(&mut self, r: &GloveReading) -> GraspState {
        let finite = r.tendon_tension.is_finite()
            && r.motor_voltage.is_finite()
            && r.fingertip_force.iter().all(|f| f.is_finite());
        if !finite {
            return self.state;
        }
        let c = &self.calibration;
        // Entering a state needs the threshold plus the margin; staying needs it minus.
        let scale = |inside: bool| {
            if inside {
                1.0 - c.hysteresis
            } else {
                1.0 + c.hysteresis
            }
        };
        let was_closed = self.state != GraspState::Open;
        let closed = r.tendon_tension > c.closed_tension_n * scale(was_closed)
            || r.motor_voltage > c.closed_voltage_v * scale(was_closed);
        let force = r.fingertip_force.iter().copied().fold(0.0, f64::max);
        let was_holding = self.state == GraspState::ClosedHolding;
        self.state = if !closed {
            GraspState::Open
        } else if force > c.holding_force_n * scale(was_holding) {
            GraspState::ClosedHolding
        } else {
            GraspState::ClosedEmpty
        };
        self.state
    }
}
