//! Layer 4: camera models, 3D gaze, frames, calibration, context and intent.
//!
//! Pure functions and small state machines over timestamped samples. Uses only plain value
//! types from `catalog` (class ids, affordance sets); never `grammar` or `machine`.

pub mod accuracy;
pub mod box_depth;
pub mod calibration;
pub mod camera;
pub mod context;
pub mod depth;
pub mod detections;
pub mod eyetracker;
pub mod fixation;
pub mod frames;
pub mod gaze3d;
pub mod grasp;
pub mod grasp_classifier;
pub mod head_pose;
pub mod intent;
pub mod mapping;
pub mod observation;
pub mod observer;
pub mod regions;
pub mod scene;
pub mod stats;
pub mod tracking;
pub mod yaml;

pub use observation::{GazedObject, Observation, Region};
