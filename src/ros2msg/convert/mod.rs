//! Conversions between the crate's types and the ROS 2 messages: to messages for everything a
//! session records, and back for the inputs a replay feeds (gaze, depth, head pose,
//! detections, glove). Frame names are the [`frames`] constants.

pub mod engine;
pub mod frames;
pub mod perception;

use thiserror::Error;

/// A message that does not convert back to the crate's type.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ConvertError {
    /// A detection box is empty or not finite.
    #[error("detection {index}: {reason}")]
    BadBox {
        /// Its index in the array.
        index: usize,
        /// Why.
        reason: String,
    },
    /// A detection has no class hypothesis.
    #[error("detection {0} has no class hypothesis")]
    NoHypothesis(usize),
    /// A depth image that is not `16UC1` little-endian of its stated size.
    #[error("depth image: {0}")]
    BadDepthImage(String),
    /// A pose that is not finite or whose quaternion is not a unit one.
    #[error("{0}: not a finite pose with a unit quaternion")]
    BadPose(&'static str),
    /// An enumeration value the message type does not define.
    #[error("{field} = {value} is not defined")]
    UnknownValue {
        /// The field.
        field: &'static str,
        /// Its value.
        value: u8,
    },
}
