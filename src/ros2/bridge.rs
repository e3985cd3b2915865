//! The node without DDS: ROS messages in, ROS messages out, around one [`Session`]. Every
//! time it uses is a message stamp (a gaze sample's stamp is the session clock; control
//! messages act at the newest stamp seen), so the same messages give the same outputs.
//!
//! The session is built when the first camera info arrives (its intrinsics make the gaze
//! rig). Each gaze sample is paired with the depth image of its stamp ([`Pairing`]; it may
//! wait for a late one), then gives its 3D gaze point, then — while the [`Gate`] is open —
//! its observation goes to the engine, then a control tick polls the devices.

use std::collections::BTreeSet;

use crate::catalog::Catalog;
use crate::drivers::sim::{SimArm, SimArmConfig, SimGlove, SimGloveConfig};
use crate::engine::{Arm, Engine, Event, EventKind, Glove, GloveStatus, Input};
use crate::machine::{Machine, StateId, Verified};
use crate::perception::camera::Method;
use crate::perception::depth::DepthWindow;
use crate::perception::detections::{DetectionFrame, LabelMap};
use crate::perception::eyetracker::GazeSample;
use crate::perception::frames::{Base, Point3};
use crate::perception::gaze3d::GazeRig;
use crate::perception::grasp_classifier::GraspClassifier;
use crate::perception::head_pose::{HeadTrack, PoseLimits, PoseSample};
use crate::perception::observer::Observer;
use crate::ros2msg::convert::engine::{Devices, engine_event, robot_state};
use crate::ros2msg::convert::perception::{gaze_point, observation};
use crate::ros2msg::gazegrammar_msgs as gg;
use crate::ros2msg::geometry_msgs::{PointStamped, PoseStamped};
use crate::ros2msg::sensor_msgs::{CameraInfo, Image};
use crate::ros2msg::std_msgs::Header;
use crate::ros2msg::tf2_msgs::TFMessage;
use crate::ros2msg::vision_msgs::Detection2DArray;
use crate::ros2msg::visualization_msgs::MarkerArray;
use crate::session::setup::{self, ArmKind, ArmSetup, GloveKind, Transform};
use crate::session::{NoRecorder, Record, Recorder, Session, Setup};

use super::arm::TopicArmHandle;
use super::check::check;
use super::config::{GloveDriver, NodeConfig};
use super::devices::{NodeArm, NodeDevices, NodeGlove};
use super::error::NodeError;
use super::gate::{Gate, Watched};
use super::glove::{self, TopicGloveHandle};
use super::inputs::{camera_model, depth_roi};
use super::pairing::{Paired, Pairing};
use super::viz;

/// One message the node publishes, by topic.
#[derive(Clone, Debug, PartialEq)]
pub enum Output {
    /// On `gaze_point`.
    GazePoint(PointStamped),
    /// On `observation`.
    Observation(gg::Observation),
    /// On `intent`.
    Intent(gg::Observation),
    /// On `state`.
    State(gg::RobotState),
    /// On `events`.
    Event(gg::EngineEvent),
    /// On `markers`.
    Markers(MarkerArray),
    /// On `tf`.
    Tf(TFMessage),
    /// On `glove_command`.
    GloveCommand(gg::ActionCommand),
    /// On `arm_command`.
    ArmCommand(gg::ActionCommand),
}

type NodeSession<R> = Session<NodeArm, NodeGlove, R>;

/// Makes the session's recorder once the machine, catalogue and set-up (with the camera's
/// gaze rig) are known.
pub type RecorderFactory<R> = Box<dyn FnOnce(&Machine, &Catalog, &Setup) -> Result<R, String>>;

/// The parts a session is built from once the camera is known.
struct Parts<R> {
    arm: NodeArm,
    glove: NodeGlove,
    recorder: R,
}

/// The node's logic.
pub struct Bridge<R: Recorder = NoRecorder> {
    config: NodeConfig,
    /// The machine to run, until the session starts.
    verified: Option<Verified>,
    parts: Option<Parts<RecorderFactory<R>>>,
    session: Option<NodeSession<R>>,
    glove: Option<TopicGloveHandle>,
    arm: Option<TopicArmHandle>,
    rig: Option<GazeRig>,
    pairing: Pairing,
    head: Option<PoseSample>,
    gate: Gate,
    now_s: f64,
    published: Option<(StateId, crate::engine::ArmStatus, GloveStatus)>,
    record_depth_images: bool,
    /// Detector labels already reported as in no class (each is reported once).
    unknown_labels: BTreeSet<String>,
}

impl<R: Recorder> Bridge<R> {
    /// A bridge running the checked grammar of `config` (refused if it fails the check) on
    /// the configured devices (the UR controller is connected here), recording to what
    /// `recorder` makes when the session starts.
    pub fn new(config: NodeConfig, recorder: RecorderFactory<R>) -> Result<Self, NodeError> {
        let verified = check(&config.grammar, config.deny_warnings).map_err(NodeError::Grammar)?;
        let devices = NodeDevices::build(&config)?;
        let watched = Watched {
            glove: devices.glove_topics.is_some(),
            arm: devices.arm_topics.is_some(),
        };
        let gate = Gate::new(&config.staleness_ms, watched);
        let pairing = Pairing::new(config.depth.tolerance_ms, config.depth.wait_ms);
        Ok(Bridge {
            parts: Some(Parts {
                arm: devices.arm,
                glove: devices.glove,
                recorder,
            }),
            config,
            verified: Some(verified),
            session: None,
            glove: devices.glove_topics,
            arm: devices.arm_topics,
            rig: None,
            pairing,
            head: None,
            gate,
            now_s: f64::NEG_INFINITY,
            published: None,
            record_depth_images: false,
            unknown_labels: BTreeSet::new(),
        })
    }

    /// The session, once the camera is known.
    pub fn session(&self) -> Option<&NodeSession<R>> {
        self.session.as_ref()
    }

    /// The machine that runs.
    pub fn machine(&self) -> Option<&Machine> {
        self.session
            .as_ref()
            .map(|s| s.engine().machine())
            .or(self.verified.as_ref().map(Verified::machine))
    }

    fn advance(&mut self, time_s: f64) {
        if time_s.is_finite() && time_s > self.now_s {
            self.now_s = time_s;
        }
    }

    /// A node notice on the event topic (`kind` like the engine's event kinds).
    fn notice(&self, kind: &str, text: String, out: &mut Vec<Output>) {
        let state = match (&self.session, self.machine()) {
            (Some(s), _) => crate::ros2msg::convert::engine::state_name(
                s.engine().machine(),
                s.engine().state(),
            ),
            (None, Some(m)) => crate::ros2msg::convert::engine::state_name(m, m.initial),
            (None, None) => String::new(),
        };
        let time_s = if self.now_s.is_finite() {
            self.now_s
        } else {
            0.0
        };
        out.push(Output::Event(gg::EngineEvent {
            header: Header::at(time_s, &self.config.frames.base),
            kind: kind.to_string(),
            state,
            detail: text.clone(),
            text,
        }));
    }

    /// A camera info: the first one builds the session; each places the depth images of its
    /// stamp (and later ones until the next).
    pub fn on_camera_info(&mut self, info: CameraInfo, out: &mut Vec<Output>) {
        if self.session.is_none() {
            match self.build_session(&info) {
                Ok(()) => self.notice(
                    "Started",
                    format!("camera {}×{} known; running", info.width, info.height),
                    out,
                ),
                Err(e) => {
                    self.notice("InputRefused", e, out);
                    return;
                }
            }
        }
        self.pairing.camera_info(info);
        self.pair(out);
    }

    fn build_session(&mut self, info: &CameraInfo) -> Result<(), String> {
        let rig = GazeRig {
            camera: camera_model(info).map_err(|e| e.to_string())?,
            method: Method::Pinhole,
            camera_to_head: self
                .config
                .rig
                .camera_to_head()
                .map_err(|e| e.to_string())?,
            world_to_base: self.config.rig.world_to_base().map_err(|e| e.to_string())?,
        };
        let (Some(verified), Some(parts)) = (self.verified.take(), self.parts.take()) else {
            return Err("the recorder could not be made; the node cannot run".to_string());
        };
        let setup = self.setup(&rig, &parts.arm)?;
        let recorder = (parts.recorder)(verified.machine(), verified.catalog(), &setup)
            .map_err(|e| format!("recorder: {e}"))?;
        let parts = Parts {
            arm: parts.arm,
            glove: parts.glove,
            recorder,
        };
        let session = self.session_from(verified, rig, parts)?;
        self.session = Some(session);
        self.rig = Some(rig);
        Ok(())
    }

    /// The set-up the session is built from, as a recording stores it.
    fn setup(&self, rig: &GazeRig, arm: &NodeArm) -> Result<Setup, String> {
        let config = &self.config;
        let (kind, initial_joints) = match arm {
            NodeArm::Sim(twin) => (ArmKind::Sim, Some(twin.joints())),
            NodeArm::Ur(_) => (ArmKind::Ur10, None),
            NodeArm::Topic(_) => (ArmKind::Topics, None),
        };
        Ok(Setup {
            version: setup::VERSION,
            source: "ros2".to_string(),
            rig: rig.into(),
            depth: (&config.depth.window().map_err(|e| e.to_string())?).into(),
            head_pose: (&PoseLimits::default()).into(),
            observer: config.gaze,
            grasp_calibration: config.grasp_calibration,
            engine: config.engine.clone(),
            arm: ArmSetup {
                kind,
                initial_tool: Transform::of_pose(&arm.pose()),
                initial_joints,
            },
            glove: match config.devices.glove {
                GloveDriver::Sim => GloveKind::Sim,
                GloveDriver::Topics => GloveKind::Topics,
            },
        })
    }

    fn session_from(
        &self,
        verified: Verified,
        rig: GazeRig,
        parts: Parts<R>,
    ) -> Result<NodeSession<R>, String> {
        let engine = Engine::new(
            verified,
            self.config.engine.engine_config(),
            parts.arm,
            parts.glove,
        )
        .map_err(|e| format!("engine: {e}"))?;
        let labels =
            LabelMap::from_objects(&engine.catalog().objects).map_err(|e| e.to_string())?;
        let observer = Observer::new(&self.config.gaze, labels).map_err(|e| e.to_string())?;
        let window: DepthWindow = self.config.depth.window().map_err(|e| e.to_string())?;
        Ok(Session::new(
            observer,
            rig,
            HeadTrack::new(PoseLimits::default()),
            window,
            GraspClassifier::new(self.config.grasp_calibration),
            engine,
            parts.recorder,
        ))
    }

    /// A depth image, kept by its stamp for the gaze samples.
    pub fn on_depth(&mut self, image: Image, out: &mut Vec<Output>) {
        if self.session.is_none() {
            return self.notice(
                "InputRefused",
                "depth image before any camera_info".into(),
                out,
            );
        }
        if self.record_depth_images {
            self.record_depth_image(&image, out);
        }
        self.pairing.depth(image);
        self.pair(out);
    }

    /// Also records every depth image received, whole (`sensor_msgs/Image` with the camera
    /// info that places it), to the session's recorder.
    pub fn record_depth_images(&mut self, on: bool) {
        self.record_depth_images = on;
    }

    fn record_depth_image(&mut self, image: &Image, out: &mut Vec<Output>) {
        let Some(session) = &mut self.session else {
            return;
        };
        let refused = match self.pairing.info_at(image.header.stamp.nanos()) {
            None => Some("no camera_info at or before it".to_string()),
            Some(info) => match (depth_roi(image, info), camera_model(info)) {
                (Ok(roi), Ok(camera)) => {
                    session.on_depth_image(image.header.stamp.seconds(), &roi, &camera);
                    None
                }
                (Err(e), _) | (_, Err(e)) => Some(e.to_string()),
            },
        };
        if let Some(why) = refused {
            self.notice(
                "InputRefused",
                format!("depth image not recorded: {why}"),
                out,
            );
        }
    }

    /// A head pose (world frame).
    pub fn on_head_pose(&mut self, pose: &PoseStamped, out: &mut Vec<Output>) {
        let sample = PoseSample::from(pose);
        let Some(session) = &mut self.session else {
            return;
        };
        match session.on_head_pose(sample) {
            Ok(()) => {
                self.gate.head_pose(sample.time_s);
                self.head = Some(sample);
            }
            Err(e) => self.notice("InputRefused", format!("head pose: {e}"), out),
        }
    }

    /// A detector frame.
    pub fn on_detections(&mut self, array: &Detection2DArray, out: &mut Vec<Output>) {
        let frame = match DetectionFrame::try_from(array) {
            Ok(f) => f,
            Err(e) => return self.notice("InputRefused", format!("detections: {e}"), out),
        };
        let Some(session) = &mut self.session else {
            return;
        };
        match session.on_detections(&frame) {
            Ok(classified) => {
                self.gate.detections(frame.time_s);
                for label in classified.unknown_labels() {
                    if self.unknown_labels.insert(label.to_string()) {
                        let text = format!(
                            "detector label `{label}` is in no class of objects.yaml: its \
                             detections are not used"
                        );
                        self.notice("UnknownLabel", text, out);
                    }
                }
            }
            Err(e) => self.notice("InputRefused", format!("detections: {e}"), out),
        }
    }

    /// A glove node's state (used when the glove is driven through topics).
    pub fn on_glove_state(&mut self, state: &gg::GloveState, out: &mut Vec<Output>) {
        let Some(handle) = &self.glove else {
            return;
        };
        match handle.receive(state) {
            Ok(time_s) => self.gate.glove(time_s),
            Err(e) => self.notice("InputRefused", e.to_string(), out),
        }
    }

    /// An arm driver node's state (used when the arm is driven through topics).
    pub fn on_arm_state(&mut self, state: &gg::ArmState, out: &mut Vec<Output>) {
        let Some(handle) = &self.arm else {
            return;
        };
        match handle.receive(state) {
            Ok(time_s) => self.gate.arm(time_s),
            Err(e) => self.notice("InputRefused", e.to_string(), out),
        }
    }

    /// A gaze sample: once paired with its depth, its 3D gaze point, then (gate open) its
    /// observation and the engine's events, then a control tick.
    pub fn on_gaze(&mut self, message: &gg::GazeSample, out: &mut Vec<Output>) {
        let sample = GazeSample::from(message);
        if !sample.is_well_formed() {
            return self.notice(
                "InputRefused",
                format!(
                    "gaze sample at {} s, pixel ({}, {}), confidence {}: not finite or out of range",
                    sample.time_s, sample.pixel.x_px, sample.pixel.y_px, sample.confidence
                ),
                out,
            );
        }
        if self.session.is_none() {
            return;
        }
        self.pairing.gaze(message.clone());
        self.pair(out);
    }

    /// Runs the gaze samples that have their depth now.
    fn pair(&mut self, out: &mut Vec<Output>) {
        for paired in self.pairing.ready() {
            self.gaze(paired, out);
        }
    }

    fn gaze(&mut self, Paired { gaze, depth }: Paired, out: &mut Vec<Output>) {
        let sample = GazeSample::from(&gaze);
        let depth = match depth {
            Ok(d) => d,
            Err(e) => {
                let text = format!("gaze sample at {:.3} s: {e}", sample.time_s);
                return self.notice("InputRefused", text, out);
            }
        };
        self.advance(sample.time_s);
        let (shut, news) = self.gate.update(sample.time_s);
        if let Some(news) = news {
            if news.is_open() {
                self.notice("InputsFresh", "new plans may start".into(), out);
            } else {
                self.notice(
                    "PlansHeld",
                    format!("no new plans: {}", news.describe()),
                    out,
                );
            }
        }
        let Some(session) = &mut self.session else {
            return;
        };
        let mut events = Vec::new();
        let (point, observed) = if shut.is_open() {
            match session.on_gaze(&sample, &depth, &mut events) {
                Ok(gazed) => (gazed.point.ok(), Some(Ok(gazed.observation))),
                Err(e) => (session.gaze_point(&sample, &depth).ok(), Some(Err(e))),
            }
        } else {
            (session.gaze_point(&sample, &depth).ok(), None)
        };
        if let Some(p) = &point {
            out.push(Output::GazePoint(with_frame(
                gaze_point(sample.time_s, p),
                &self.config.frames.base,
            )));
        }
        let ticked = session.tick(sample.time_s, &mut events);
        match observed {
            Some(Ok(o)) => {
                let m = observation(&o, &session.engine().catalog().objects);
                if o.intent {
                    out.push(Output::Intent(m.clone()));
                }
                out.push(Output::Observation(m));
            }
            Some(Err(e)) => self.notice_input(e, out),
            None => {}
        }
        if let Err(e) = ticked {
            self.notice_input(e, out);
        }
        self.after(sample.time_s, &events, point.as_ref(), out);
    }

    fn notice_input(&self, e: crate::engine::InputError, out: &mut Vec<Output>) {
        self.notice("InputRefused", format!("engine: {e}"), out);
    }

    /// Events, state, arm and glove commands, markers and tf after the engine ran at `time_s`.
    fn after(
        &mut self,
        time_s: f64,
        events: &[Event],
        point: Option<&Point3<Base>>,
        out: &mut Vec<Output>,
    ) {
        let Some(session) = &self.session else {
            return;
        };
        let engine = session.engine();
        let machine = engine.machine();
        for event in events {
            let state = match &event.kind {
                EventKind::PlanFinished { state, .. } | EventKind::Entered { state } => *state,
                _ => engine.state(),
            };
            out.push(Output::Event(engine_event(event, machine, state)));
        }
        let frame = &self.config.frames.base;
        if let Some(handle) = &self.arm {
            for command in handle.take_commands() {
                out.push(Output::ArmCommand(command.message(frame)));
            }
        }
        if let Some(handle) = &self.glove {
            for command in handle.take_commands() {
                out.push(Output::GloveCommand(glove::message(&command, frame)));
            }
        }
        let arm = engine.arm();
        let glove = engine.glove();
        let now = (engine.state(), arm.status(), glove.status());
        if self.published != Some(now) {
            self.published = Some(now);
            let devices = Devices {
                tool: arm.pose(),
                arm: arm.status(),
                glove: glove.status(),
                reading: glove.reading(),
            };
            let mut state = robot_state(time_s, &devices, machine, engine.state());
            state.header.frame_id = self.config.frames.base.clone();
            out.push(Output::State(state));
        }
        let frames = &self.config.frames;
        out.push(Output::Markers(viz::markers(
            time_s,
            frames,
            point,
            &arm.pose(),
            &crate::ros2msg::convert::engine::state_name(machine, engine.state()),
        )));
        if let Ok(world_to_base) = self.config.rig.world_to_base() {
            out.push(Output::Tf(viz::tf(
                time_s,
                frames,
                &world_to_base,
                self.head.as_ref(),
                &arm.pose(),
            )));
        }
    }

    /// Reset after an emergency stop or a fault, at the newest stamp.
    pub fn on_reset(&mut self, out: &mut Vec<Output>) {
        self.control(Input::Reset { time_s: self.now_s }, out);
    }

    /// The emergency stop, at the newest stamp.
    pub fn on_emergency_stop(&mut self, out: &mut Vec<Output>) {
        self.control(Input::EmergencyStop { time_s: self.now_s }, out);
    }

    fn control(&mut self, input: Input, out: &mut Vec<Output>) {
        let Some(session) = &mut self.session else {
            return self.notice("InputRefused", "not running yet".into(), out);
        };
        if !self.now_s.is_finite() {
            return self.notice("InputRefused", "no stamped input yet".into(), out);
        }
        let mut events = Vec::new();
        match session.handle(&input, &mut events) {
            Ok(()) => self.after(self.now_s, &events, None, out),
            Err(e) => self.notice_input(e, out),
        }
    }

    /// Pauses (`true`) or resumes new plans.
    pub fn on_pause(&mut self, paused: bool, out: &mut Vec<Output>) {
        self.gate.set_paused(paused);
        let (kind, text) = if paused {
            ("Paused", "paused by the operator: no new plans")
        } else {
            ("Resumed", "resumed by the operator")
        };
        self.notice(kind, text.to_string(), out);
    }

    /// Reloads the grammar (at `path`, or the configured one when empty): checked first; a
    /// grammar that fails the check, or a reload while a plan runs, is refused and the
    /// running grammar stays.
    pub fn on_reload(&mut self, path: &str, out: &mut Vec<Output>) {
        let mut files = self.config.grammar.clone();
        if !path.is_empty() {
            files.grammar = path.into();
        }
        let verified = match check(&files, self.config.deny_warnings) {
            Ok(v) => v,
            Err(diagnostics) => {
                return self.notice(
                    "ReloadRefused",
                    format!(
                        "{} fails the check; the running grammar stays\n{diagnostics}",
                        files.grammar.display()
                    ),
                    out,
                );
            }
        };
        if self.session.as_ref().is_some_and(|s| s.engine().is_busy()) {
            return self.notice(
                "ReloadRefused",
                "a plan is running; the running grammar stays".into(),
                out,
            );
        }
        let result = match self.session.take() {
            None => {
                self.verified = Some(verified);
                Ok(())
            }
            Some(session) => self.swap(session, verified),
        };
        match result {
            Ok(()) => {
                self.config.grammar = files;
                self.published = None;
                self.notice(
                    "Reloaded",
                    format!("running {}", self.config.grammar.grammar.display()),
                    out,
                );
            }
            Err(e) => self.notice("ReloadRefused", e, out),
        }
    }

    /// Runs `verified` on the devices of `session`, or keeps `session` if the engine would
    /// refuse the new machine (tried first on throwaway twins).
    fn swap(&mut self, session: NodeSession<R>, verified: Verified) -> Result<(), String> {
        let trial = Engine::new(
            verified.clone(),
            self.config.engine.engine_config(),
            SimArm::new(SimArmConfig::default()),
            SimGlove::new(SimGloveConfig::default()),
        )
        .map_err(|e| format!("engine: {e}"))
        .and_then(|_| {
            LabelMap::from_objects(&verified.catalog().objects).map_err(|e| e.to_string())
        });
        let Some(rig) = self.rig else {
            return Err("no gaze rig".to_string());
        };
        if let Err(e) = trial {
            self.session = Some(session);
            return Err(format!("{e}; the running grammar stays"));
        }
        let (engine, mut recorder) = session.into_parts();
        if self.now_s.is_finite() {
            recorder.record(Record::GrammarReloaded {
                time_s: self.now_s,
                machine: verified.machine(),
                grammar: &verified.machine().source,
            });
        }
        let (arm, glove) = engine.into_devices();
        let session = self.session_from(
            verified,
            rig,
            Parts {
                arm,
                glove,
                recorder,
            },
        )?;
        self.session = Some(session);
        Ok(())
    }
}

fn with_frame(mut point: PointStamped, frame: &str) -> PointStamped {
    point.header.frame_id = frame.to_string();
    point
}
