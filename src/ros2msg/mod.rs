//! ROS 2 message types as plain serde structs, shared by the MCAP recorder and the ROS 2 node:
//! each struct's fields are in the order of its `.msg` definition (the files under `msg/`),
//! so CDR (`cdr.rs`) encodes them as ROS 2 does. Every type carries its ROS type name and its
//! full `ros2msg` schema (its definition, then each dependency after a line of 80 `=` and
//! `MSG: package/Type`), built at compile time from the `.msg` files.
//! Conversions from and to the crate's own types live in `convert/`.

pub mod builtin_interfaces;
pub mod cdr;
pub mod convert;
pub mod gazegrammar_msgs;
pub mod geometry_msgs;
pub mod sensor_msgs;
pub mod std_msgs;
pub mod tf2_msgs;
pub mod vision_msgs;
pub mod visualization_msgs;

pub use cdr::{CdrError, decode, encode};

use serde::Serialize;
use serde::de::DeserializeOwned;

/// A ROS 2 message type.
pub trait Message: Serialize + DeserializeOwned {
    /// Its ROS 2 name, e.g. `geometry_msgs/msg/PointStamped` (the MCAP schema name).
    const TYPE_NAME: &'static str;
    /// Its `ros2msg` schema: the definition followed by every dependency's.
    const SCHEMA: &'static str;
}

/// The line that separates a schema's dependencies (80 `=`).
pub const SEPARATOR: &str =
    "================================================================================";

/// `Message` for a struct: its package, name and the (transitive) dependencies whose
/// definitions its schema embeds.
macro_rules! message {
    ($ty:ty, $pkg:literal / $name:literal $(, $dpkg:literal / $dname:literal)* $(,)?) => {
        impl $crate::ros2msg::Message for $ty {
            const TYPE_NAME: &'static str = concat!($pkg, "/msg/", $name);
            const SCHEMA: &'static str = concat!(
                include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/msg/", $pkg, "/", $name, ".msg")),
                $(
                    "================================================================================\nMSG: ",
                    $dpkg, "/", $dname, "\n",
                    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/msg/", $dpkg, "/", $dname, ".msg")),
                )*
            );
        }
    };
}
pub(crate) use message;
