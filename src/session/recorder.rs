//! The seam for recording a session: every input and every output goes past a [`Recorder`].

use std::cell::RefCell;
use std::rc::Rc;

use super::DepthRoi;
use crate::engine::{ArmStatus, Event, GloveStatus, Pose};
use crate::grammar::SourceFile;
use crate::machine::{Flags, Machine, StateId};
use crate::perception::Observation;
use crate::perception::camera::CameraModel;
use crate::perception::detections::DetectionFrame;
use crate::perception::eyetracker::GazeSample;
use crate::perception::frames::{Base, Point3};
use crate::perception::grasp::{GloveReading, GraspState};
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
    /// The depth that came with the gaze sample at `time_s`.
    Depth {
        /// The gaze sample's time, seconds.
        time_s: f64,
        /// The depth around its pixel.
        roi: &'a DepthRoi,
    },
    /// A whole depth image (left and top 0), when the session records them.
    DepthImage {
        /// When it was taken, seconds.
        time_s: f64,
        /// The image.
        image: &'a DepthRoi,
        /// The camera that took it.
        camera: &'a CameraModel,
    },
    /// The 3D gaze point of the sample at `time_s`, when it has one.
    GazePoint {
        /// The gaze sample's time, seconds.
        time_s: f64,
        /// The point, base frame.
        point: &'a Point3<Base>,
    },
    /// At a tick that brought a new glove reading: the reading, and the classifier's verdict.
    Glove {
        /// The tick's time, seconds.
        time_s: f64,
        /// The reading.
        reading: &'a GloveReading,
        /// The classified grasp.
        state: GraspState,
    },
    /// After a tick: the devices and the machine's state.
    Devices(&'a Devices),
    /// A fault, emergency stop or reset given to [`Session::handle`](super::Session::handle).
    Input(&'a crate::engine::Input),
    /// The grammar was reloaded: from `time_s` on a new session runs `machine` (from its
    /// initial state, on the same devices), compiled from `grammar`.
    GrammarReloaded {
        /// When, seconds.
        time_s: f64,
        /// The new machine.
        machine: &'a Machine,
        /// Its grammar text.
        grammar: &'a SourceFile,
    },
}

/// The devices after a control-loop tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Devices {
    /// The tick's time, seconds.
    pub time_s: f64,
    /// The tool pose, base frame.
    pub tool: Pose,
    /// The arm's status.
    pub arm: ArmStatus,
    /// The glove's status.
    pub glove: GloveStatus,
    /// The glove's reading at the tick's poll.
    pub reading: GloveReading,
    /// The machine's state.
    pub state: StateId,
    /// The flags set.
    pub flags: Flags,
}

/// Takes every item of a session (an MCAP writer, a test's log).
pub trait Recorder {
    /// One item.
    fn record(&mut self, item: Record<'_>);
}

/// A boxed recorder (a session whose recorder is chosen at run time).
impl Recorder for Box<dyn Recorder> {
    fn record(&mut self, item: Record<'_>) {
        (**self).record(item);
    }
}

/// A shared recorder (kept by the caller to finish it after the session).
impl<R: Recorder> Recorder for Rc<RefCell<R>> {
    fn record(&mut self, item: Record<'_>) {
        self.borrow_mut().record(item);
    }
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
