//! `std_msgs`: the header and colours.

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Time;
use super::message;

/// Time stamp and coordinate frame of a message.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When the data was captured.
    pub stamp: Time,
    /// The frame the data is in.
    pub frame_id: String,
}
message!(Header, "std_msgs" / "Header", "builtin_interfaces" / "Time");

impl Header {
    /// A header at `time_s` seconds on the session clock in `frame`.
    pub fn at(time_s: f64, frame: &str) -> Self {
        Header {
            stamp: Time::from_seconds(time_s),
            frame_id: frame.to_string(),
        }
    }
}

/// A colour, components 0..1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ColorRGBA {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Opacity.
    pub a: f32,
}
message!(ColorRGBA, "std_msgs" / "ColorRGBA");

/// A boolean (`std_msgs/Bool`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Bool {
    /// The value.
    pub data: bool,
}
message!(Bool, "std_msgs" / "Bool");

/// A string (`std_msgs/String`).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StringMsg {
    /// The value.
    pub data: String,
}
message!(StringMsg, "std_msgs" / "String");

/// No data (`std_msgs/Empty`); CDR carries one placeholder byte, as ROS 2's generated types
/// do.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Empty {
    /// ROS 2's placeholder member of an empty message.
    pub structure_needs_at_least_one_field: u8,
}
message!(Empty, "std_msgs" / "Empty");
