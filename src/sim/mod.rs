//! The simulated world: the paper's table with a 3×3 grid of 13 cm boxes, objects from the
//! catalogue in random boxes, the UR10 with the user's wrist on its tool, and simulated
//! devices (eye tracker, depth camera, detector, motion capture, glove) that feed the real
//! session with its real data types; a simulated user who inspects and commands by gaze.
//! Every random stream is seeded: the same seed gives the same run, byte for byte.

pub mod budget;
pub mod calibrate;
pub mod depth;
pub mod detector;
pub mod eye;
pub mod mocap;
pub mod narrate;
pub mod noise;
pub mod rig;
pub mod scene;
pub mod setup;
pub mod sight;
pub mod task;
pub mod world;

pub use narrate::Line;
pub use noise::Noise;
pub use task::{Action, Failure, Origin, Task, TaskOutcome};
pub use world::{SimConfig, World, WorldError};
