//! Layer 4: camera models, 3D gaze, frames, calibration, context and intent.
//!
//! Pure functions and small state machines over timestamped samples. Uses only plain value
//! types from `catalog` (class ids, affordance sets); never `grammar` or `machine`.

pub mod context;
pub mod detections;
pub mod eyetracker;
pub mod fixation;
pub mod frames;
pub mod grasp;
pub mod grasp_classifier;
pub mod intent;
pub mod observation;
pub mod observer;
pub mod regions;
pub mod scene;
pub mod tracking;

pub use observation::{GazedObject, Observation, Region};
