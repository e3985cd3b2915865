//! Layer 4: camera models, 3D gaze, frames, calibration, context and intent.
//!
//! Pure functions and small state machines over timestamped samples. Uses only plain value
//! types from `catalog` (class ids, affordance sets); never `grammar` or `machine`.

pub mod frames;
pub mod grasp;
pub mod grasp_classifier;
pub mod observation;

pub use observation::{GazedObject, Observation, Region};
