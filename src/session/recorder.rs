//! The seam for recording a session: every input and every output goes past a [`Recorder`].

use crate::engine::Event;
use crate::perception::Observation;
use crate::perception::detections::DetectionFrame;
use crate::perception::eyetracker::GazeSample;
use crate::perception::head_pose::PoseSample;

/// One item passing through a session, in the order it happened.
#[derive(Clone, Copy, Debug)]
pub enum Record<'a> {
    /// A gaze sample in.
    Gaze(&'a GazeSample),
    /// A head pose in.
    HeadPose(&'a PoseSample),
    /// A detector frame in.
    Detections(&'a DetectionFrame),
    /// The observation made of a gaze sample.
    Observation(&'a Observation),
    /// An engine event out.
    Event(&'a crate::engine::Event),
}

/// Takes every item of a session (an MCAP writer, a test's log).
pub trait Recorder {
    /// One item.
    fn record(&mut self, item: Record<'_>);
}

/// Records nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoRecorder;

impl Recorder for NoRecorder {
    fn record(&mut self, _item: Record<'_>) {}
}

/// Counts what passed (for benchmarks and tests).
impl Recorder for Vec<Event> {
    fn record(&mut self, item: Record<'_>) {
        if let Record::Event(e) = item {
            self.push(e.clone());
        }
    }
}
