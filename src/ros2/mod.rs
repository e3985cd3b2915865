//! gazegrammar as a ROS 2 node (feature `ros2`): DDS through `ros2-client` on RustDDS, no
//! ROS installation needed. It subscribes to gaze samples, the depth image and its camera
//! info, the head pose, detections and the arm's and glove's state, and publishes the 3D gaze
//! point, the observation and intent, the grammar state, every engine event, markers and
//! `/tf`, and the arm's and glove's commands when they are driven through topics; topics
//! reset, pause and reload it. Topic names, QoS, staleness limits and devices come from a
//! YAML file (`config/ros2.yaml`); DDS uses only the configured networks (loopback by
//! default).
//!
//! `bridge` is the whole logic without DDS (messages in, messages out, time from stamps);
//! `node` moves messages between DDS and the bridge.

pub mod arm;
pub mod bridge;
pub mod check;
pub mod config;
pub mod devices;
pub mod error;
pub mod gate;
pub mod glove;
pub mod inputs;
pub mod node;
pub mod pairing;
pub mod participant;
pub mod viz;

pub use bridge::{Bridge, Output};
pub use config::NodeConfig;
pub use error::NodeError;
