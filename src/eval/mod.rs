//! The paper's two experiments on the simulated scene: 3D gaze accuracy (`gaze`) and the
//! integrated system's task success (`tasks`), with their tables and SVG charts.

pub mod budget;
pub mod fit;
pub mod gaze;
pub mod svg;
pub mod tasks;
