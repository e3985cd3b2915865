//! The neutral gaze sample every eye tracker is turned into, and the source trait.

use crate::perception::scene::ScenePixel;
use serde::{Deserialize, Serialize};

/// One gaze sample on the scene image.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GazeSample {
    /// Sample time, seconds on the session clock.
    pub time_s: f64,
    /// Where the gaze falls on the scene image.
    pub pixel: ScenePixel,
    /// The tracker's confidence, 0..=1 (0 during a blink).
    pub confidence: f64,
}

impl GazeSample {
    /// True when every number is finite and the confidence is in 0..=1.
    pub fn is_well_formed(&self) -> bool {
        self.time_s.is_finite() && self.pixel.is_finite() && (0.0..=1.0).contains(&self.confidence)
    }
}

/// A source's error, which says whether the source can go on after it.
pub trait SourceError: std::error::Error {
    /// True when one record was skipped or nothing arrived in time, and the source can be
    /// asked again; false when it failed for good.
    fn is_recoverable(&self) -> bool;
}

/// Anything that yields gaze samples in time order.
pub trait GazeSource {
    /// What can go wrong.
    type Error: SourceError;

    /// The next sample; `Ok(None)` when the source has ended (a recording's end, a closed
    /// stream). After an error that is not recoverable, the source should not be asked again.
    fn next_sample(&mut self) -> Result<Option<GazeSample>, Self::Error>;
}
