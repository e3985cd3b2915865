//! The engine's input: one [`Observation`] per gaze sample, produced by context + intent.

use crate::catalog::{AffordanceSet, ClassId};

use super::frames::{Base, Point3};

/// Which part of an object's box the gaze is on (left / middle / right third by default).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Region {
    /// Left part: inspecting.
    Left,
    /// Middle part: inspecting.
    Middle,
    /// Right part: the intent region.
    Right,
}

/// The object under the user's gaze.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GazedObject {
    /// Stable identity across detector frames.
    pub track_id: u64,
    /// Its class in the catalogue.
    pub class: ClassId,
    /// Its affordances (from the class).
    pub affordances: AffordanceSet,
    /// Which part of it is gazed at.
    pub region: Region,
    /// Where to reach, in the robot base frame (`None` when no depth was available).
    pub target: Option<Point3<Base>>,
}

/// What the engine sees for one gaze sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// Sample time, seconds on the session clock.
    pub time_s: f64,
    /// The gazed object, if any.
    pub gazed: Option<GazedObject>,
    /// True on the one sample where a dwell on the intent region completes.
    pub intent: bool,
    /// Progress of the current dwell toward an intent, 0..=1.
    pub dwell: f64,
}
