//! The glue every session uses — live, simulated or replayed: gaze samples with the depth
//! around them, head poses and detector frames in; 3D gaze, context, intent, one
//! [`Observation`] per gaze sample, the engine, the executor and the devices out. Time is
//! passed in with every input; nothing here reads a clock.

mod depth_roi;
mod recorder;
pub mod safety_setup;
pub mod setup;

pub use depth_roi::DepthRoi;
pub use recorder::{Devices, NoRecorder, Record, Recorder};
pub use setup::{Setup, SetupError};

use crate::engine::{Arm, Engine, Event, Glove, HeadPose, Input, InputError};
use crate::perception::Observation;
use crate::perception::camera::{CameraModel, Method, Pixel};
use crate::perception::depth::DepthWindow;
use crate::perception::detections::{Classified, DetectionFrame, SkipReason};
use crate::perception::eyetracker::GazeSample;
use crate::perception::frames::{Base, Point3};
use crate::perception::gaze3d::{GazeError, GazeRig};
use crate::perception::grasp_classifier::GraspClassifier;
use crate::perception::head_pose::{HeadTrack, PoseError, PoseSample};
use crate::perception::observer::{NoDepth, Observer};
use crate::perception::tracking::TrackingError;

/// What one gaze sample gave: its observation (handed to the engine) and its 3D gaze point,
/// or why it has none.
#[derive(Clone, Debug, PartialEq)]
pub struct Gazed {
    /// The observation the engine was given.
    pub observation: Observation,
    /// The 3D gaze point in the base frame, or why there is none (no depth at the pixel, no
    /// head pose, ...); without one the gazed object has no target to reach.
    pub point: Result<Point3<Base>, GazeError>,
}

/// What a session could not use, counted since it started, for an embedder that does not
/// look at every value the calls return.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dropped {
    /// Head poses refused (not finite, not a unit quaternion, older than the newest).
    pub head_poses: u64,
    /// Detector frames refused (time not finite, older than the last).
    pub detection_frames: u64,
    /// Detections whose label no class of `objects.yaml` declares.
    pub unknown_labels: u64,
    /// Gaze samples without a 3D gaze point.
    pub gaze_points: u64,
    /// Inputs the engine refused (out of time order, not finite).
    pub inputs: u64,
}

impl std::fmt::Display for Dropped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} head poses, {} detector frames, {} unknown labels, {} gaze samples without a \
             point and {} inputs refused",
            self.head_poses,
            self.detection_frames,
            self.unknown_labels,
            self.gaze_points,
            self.inputs
        )
    }
}

/// One running session: perception in front of the engine.
pub struct Session<A: Arm, G: Glove, R: Recorder = NoRecorder> {
    observer: Observer,
    rig: GazeRig,
    head: HeadTrack,
    window: DepthWindow,
    classifier: GraspClassifier,
    engine: Engine<A, G>,
    recorder: R,
    dropped: Dropped,
    /// The time of the last glove reading classified.
    last_glove_s: Option<f64>,
    /// A running plan stops when a tick finds no head pose within this many seconds.
    plan_head_max_age_s: Option<f64>,
    /// The head pose is missing during the plan that runs (reported once).
    head_missing: bool,
}

impl<A: Arm, G: Glove, R: Recorder> Session<A, G, R> {
    /// A session from its parts. The scene image is aligned to the depth image (the gaze
    /// pixel is looked up in the depth image at the same place).
    pub fn new(
        observer: Observer,
        rig: GazeRig,
        head: HeadTrack,
        window: DepthWindow,
        classifier: GraspClassifier,
        engine: Engine<A, G>,
        recorder: R,
    ) -> Self {
        Session {
            observer,
            rig,
            head,
            window,
            classifier,
            engine,
            recorder,
            dropped: Dropped::default(),
            last_glove_s: None,
            plan_head_max_age_s: None,
            head_missing: false,
        }
    }

    /// From now on, a tick during a plan without a head pose within `max_age_s` of it stops
    /// the plan with a fault (the user's head is a moving keep-out: the arm does not move
    /// around a head whose place is unknown).
    pub fn stop_plans_without_head_pose(mut self, max_age_s: f64) -> Self {
        self.plan_head_max_age_s = Some(max_age_s);
        self
    }

    /// The engine (state, devices).
    pub fn engine(&self) -> &Engine<A, G> {
        &self.engine
    }

    /// The observer (tracked objects).
    pub fn observer(&self) -> &Observer {
        &self.observer
    }

    /// The engine and the recorder, ending the session (to run another machine on the same
    /// devices).
    pub fn into_parts(self) -> (Engine<A, G>, R) {
        (self.engine, self.recorder)
    }

    /// The recorder.
    pub fn recorder(&self) -> &R {
        &self.recorder
    }

    /// What the session could not use so far (each is also in the value its call returned).
    pub fn dropped(&self) -> &Dropped {
        &self.dropped
    }

    /// A head pose from the motion capture (refused, changing nothing, when it is not finite,
    /// not a unit quaternion or older than the newest; see [`HeadTrack::push`]); a tracked one
    /// the head track accepts goes on to the engine's safety layer, in the base frame.
    pub fn on_head_pose(&mut self, pose: PoseSample) -> Result<(), PoseError> {
        self.recorder.record(Record::HeadPose(&pose));
        let time_s = pose.time_s;
        let tracked = pose.tracked;
        if let Err(e) = self.head.push(pose) {
            self.dropped.head_poses += 1;
            return Err(e);
        }
        if tracked && let Ok(head_to_world) = self.head.at(time_s) {
            self.engine.head_pose(HeadPose {
                time_s,
                pose: self.rig.world_to_base * head_to_world,
            });
        }
        Ok(())
    }

    /// A detector frame: its detections by class, and those left out with why (a label no
    /// class declares is [`Classified::unknown_labels`], and counted in [`Session::dropped`]).
    pub fn on_detections(&mut self, frame: &DetectionFrame) -> Result<Classified, TrackingError> {
        self.recorder.record(Record::Detections(frame));
        let classified = self.observer.on_detections(frame);
        match &classified {
            Ok(c) => {
                let unknown = c
                    .skipped
                    .iter()
                    .filter(|s| s.reason == SkipReason::UnknownLabel);
                self.dropped.unknown_labels += unknown.count() as u64;
            }
            Err(_) => self.dropped.detection_frames += 1,
        }
        classified
    }

    /// A whole depth image from `camera` (when a session records them): it is recorded; the
    /// 3D gaze point uses the depth that comes with each gaze sample.
    pub fn on_depth_image(&mut self, time_s: f64, image: &DepthRoi, camera: &CameraModel) {
        self.recorder.record(Record::DepthImage {
            time_s,
            image,
            camera,
        });
    }

    /// The 3D gaze point of a sample, in the base frame, from the depth around it.
    pub fn gaze_point(
        &self,
        sample: &GazeSample,
        depth: &DepthRoi,
    ) -> Result<Point3<Base>, GazeError> {
        self.gaze_point_with(self.rig.method, sample, depth)
    }

    /// [`Session::gaze_point`] with another deprojection method (to compare methods).
    pub fn gaze_point_with(
        &self,
        method: Method,
        sample: &GazeSample,
        depth: &DepthRoi,
    ) -> Result<Point3<Base>, GazeError> {
        let pixel = scene_to_depth(sample);
        let depth_m = depth.depth_at(pixel, &self.window)?;
        let head_to_world = self.head.at(sample.time_s)?;
        GazeRig { method, ..self.rig }.to_base(pixel, depth_m, &head_to_world)
    }

    /// One gaze sample with the depth around it: its 3D gaze point and its observation,
    /// handed to the engine. The engine's events are appended to `events`. A chosen plan only
    /// moves on through [`Session::tick`], which the controller calls every loop; without it
    /// the plan never ends and every later intent is ignored as busy.
    pub fn on_gaze(
        &mut self,
        sample: &GazeSample,
        depth: &DepthRoi,
        events: &mut Vec<Event>,
    ) -> Result<Gazed, InputError> {
        self.recorder.record(Record::Gaze(sample));
        self.recorder.record(Record::Depth {
            time_s: sample.time_s,
            roi: depth,
        });
        let point = self.gaze_point(sample, depth);
        match &point {
            Ok(p) => self.recorder.record(Record::GazePoint {
                time_s: sample.time_s,
                point: p,
            }),
            Err(_) => self.dropped.gaze_points += 1,
        }
        let observation = self.observer.on_gaze(sample, point.clone().ok(), &NoDepth);
        self.recorder.record(Record::Observation(&observation));
        self.feed(&Input::Observation(observation), events)?;
        Ok(Gazed { observation, point })
    }

    /// A control-loop tick: the engine polls the devices and advances its plan; then the
    /// glove's reading, when it is a new one (a glove samples at its own rate, told apart by
    /// the reading's time), is classified and its grasp state given to the engine.
    pub fn tick(&mut self, time_s: f64, events: &mut Vec<Event>) -> Result<(), InputError> {
        self.feed(&Input::Tick { time_s }, events)?;
        self.watch_head_pose(time_s, events)?;
        let reading = self.engine.glove().reading();
        if self.last_glove_s != Some(reading.time_s) {
            self.last_glove_s = Some(reading.time_s);
            let state = self.classifier.update(&reading);
            self.recorder.record(Record::Glove {
                time_s,
                reading: &reading,
                state,
            });
            self.feed(&Input::Grasp { time_s, state }, events)?;
        }
        let engine = &self.engine;
        self.recorder.record(Record::Devices(&Devices {
            time_s,
            tool: engine.arm().pose(),
            arm: engine.arm().status(),
            glove: engine.glove().status(),
            reading: engine.glove().reading(),
            state: engine.state(),
        }));
        Ok(())
    }

    /// During a plan, a tick without a head pose (stale, lost, none yet) is a fault, once per
    /// plan; the fault is derived from recorded inputs, so a replay finds it again.
    fn watch_head_pose(&mut self, time_s: f64, events: &mut Vec<Event>) -> Result<(), InputError> {
        let Some(max_age_s) = self.plan_head_max_age_s else {
            return Ok(());
        };
        if !self.engine.is_busy() {
            self.head_missing = false;
            return Ok(());
        }
        let missing = match self.head.newest_tracked_at(time_s) {
            Some(t) if time_s - t <= max_age_s => return Ok(()),
            Some(t) => format!("the newest is {:.3} s old", time_s - t),
            None => "none has arrived".to_string(),
        };
        if std::mem::replace(&mut self.head_missing, true) {
            return Ok(());
        }
        let reason = format!("no head pose during a plan ({missing}; limit {max_age_s} s)");
        self.feed(&Input::Fault { time_s, reason }, events)
    }

    /// Any other input (faults, emergency stop, reset); they are recorded, an observation, a
    /// grasp or a tick given here is not (they are recorded as the gaze samples, glove readings
    /// and ticks they come from).
    pub fn handle(&mut self, input: &Input, events: &mut Vec<Event>) -> Result<(), InputError> {
        if matches!(
            input,
            Input::Fault { .. } | Input::EmergencyStop { .. } | Input::Reset { .. }
        ) {
            self.recorder.record(Record::Input(input));
        }
        self.feed(input, events)
    }

    /// Hands an input to the engine; its events are recorded.
    fn feed(&mut self, input: &Input, events: &mut Vec<Event>) -> Result<(), InputError> {
        let first = events.len();
        if let Err(e) = self.engine.handle(input, events) {
            self.dropped.inputs += 1;
            return Err(e);
        }
        for event in &events[first..] {
            self.recorder.record(Record::Event(event));
        }
        Ok(())
    }
}

/// The depth-image pixel of a gaze sample: scene coordinates put (0, 0) at the image's
/// corner, depth pixels at the centre of the top-left pixel.
pub fn scene_to_depth(sample: &GazeSample) -> Pixel {
    Pixel::new(sample.pixel.x_px - 0.5, sample.pixel.y_px - 0.5)
}
