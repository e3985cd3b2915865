//! The simulated world in one loop: the scene, the user's head and eyes, the devices, the
//! hand, and the real session (perception + engine + an arm and the simulated glove),
//! stepped at the eye tracker's 60 Hz on a simulated clock. The arm is the simulated UR10,
//! or any other [`Arm`] (the UR driver on a controller, for a hardware-in-the-loop run paced
//! at real time): the hand follows the tool pose the arm reports.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use super::budget::{Participant, world_to_robot_error};
use super::depth::{ImageMode, SimDepthCamera};
use super::detector::SimDetector;
use super::eye::{self, SimEyeTracker};
use super::mocap::SimMocap;
use super::narrate::{Line, Narrator};
use super::noise::{Noise, chance, gaussian};
use super::rig::{self, RigErrors, SimHead};
use super::scene::{Scene, SceneError, Solid};
use crate::catalog::Catalog;
use crate::drivers::sim::{HandContents, SimArm, SimArmConfig, SimGlove, SimGloveConfig};
use crate::engine::{
    Arm, Engine, EngineConfig, Event, EventKind, Glove, GloveCommand, Primitive, ToolRotation,
};
use crate::machine::{Machine, Verified};
use crate::perception::camera::Method;
use crate::perception::eyetracker::GazeSample;
use crate::perception::frames::{Base, Camera, Isometry, Point3};
use crate::perception::gaze3d::GazeRig;
use crate::perception::grasp_classifier::GraspCalibration;
use crate::perception::head_pose::PoseLimits;
use crate::perception::observer::ObserverConfig;
use crate::session::setup::{ArmSetup, DepthSetup, GloveKind, HeadPoseSetup};
use crate::session::{DepthRoi, NoRecorder, Recorder, Session, Setup, SetupError};

/// The simulation's time step: one gaze sample, seconds.
pub const STEP_S: f64 = 1.0 / eye::RATE_HZ;
pub use crate::engine::config::PALM_OFFSET_M;

/// What a simulated session is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Seed of this run's random streams (the scene, the user's timing, the devices' noise).
    pub seed: u64,
    /// The subject.
    pub subject: u64,
    /// Noise levels.
    pub noise: Noise,
    /// Seed of what an experiment keeps across its runs: the lab's world-to-robot
    /// calibration and each participant's own error (their eye-tracker bias, their
    /// three-point calibration), so that the same cohort and subject are the same person in
    /// the same lab in every trial.
    pub cohort: u64,
    /// The participant's calibrated TCP offset (gaze point on the hand − TCP, base frame,
    /// metres; [`super::calibrate`]), applied to every reach through the rig
    /// ([`gaze_rig_for`]); `None`: not calibrated (the nominal palm offset
    /// [`PALM_OFFSET_M`] alone).
    pub tcp_offset_m: Option<[f64; 3]>,
}

impl SimConfig {
    /// A run with `seed` for `subject`: the cohort is the seed, no TCP offset calibration.
    pub fn new(seed: u64, subject: u64, noise: Noise) -> Self {
        SimConfig {
            seed,
            subject,
            noise,
            cohort: seed,
            tcp_offset_m: None,
        }
    }
}

/// Why a world cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// The scene needs classes the catalogue lacks.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The set-up cannot be used (the engine refused its configuration or machine).
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The depth-image mode does not fit the depth camera.
    #[error(transparent)]
    ImageMode(#[from] super::depth::ImageModeError),
    /// The engine refused an input (a bug of the simulator's clock).
    #[error("input refused: {0}")]
    Input(#[from] crate::engine::InputError),
    /// The participant's TCP offset calibration gave no offset.
    #[error("TCP offset calibration: {0}")]
    Calibration(#[from] crate::perception::calibration::TcpOffsetError),
    /// The session refused a head pose of the simulated motion capture (a bug of the
    /// simulator).
    #[error("head pose refused: {0}")]
    HeadPose(#[from] crate::perception::head_pose::PoseError),
    /// The session refused a frame of the simulated detector (a bug of the simulator).
    #[error("detector frame refused: {0}")]
    Detections(#[from] crate::perception::tracking::TrackingError),
    /// The simulated detector gave a label no class of the catalogue declares.
    #[error("detector label `{0}` is in no class of the catalogue")]
    UnknownLabel(String),
}

/// What came of one glove close.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grip {
    /// The hand holds the object.
    Held,
    /// The palm was too far from the object to close on it (the simulation's own geometry).
    TooFar,
    /// The hand was in place, but the hand's failure model made the grasp fail
    /// ([`super::noise::HandFailures::grasp_miss_rate`]).
    Failed,
}

/// One glove close.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Close {
    /// The palm's distance to the nearest graspable surface, metres.
    pub distance_m: f64,
    /// What came of it.
    pub grip: Grip,
}

/// What the hand did, for judging the actions of a task.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HandLog {
    /// Each glove close near a graspable object.
    pub closes: Vec<Close>,
    /// At each pour's first tilt: the palm's position.
    pub pours: Vec<Point3<Base>>,
    /// At each glove open: the palm's position.
    pub opens: Vec<Point3<Base>>,
    /// A held object slipped out.
    pub slipped: bool,
}

/// Called at the start of every step with the step's time on the simulated clock, seconds
/// (a hardware-in-the-loop run waits there for the wall clock).
pub type Pacer = Box<dyn FnMut(f64)>;

/// The simulated world, with the simulated UR10 or another arm.
pub struct World<A: Arm = SimArm> {
    /// The real session on the arm and the simulated glove.
    pub session: Session<A, SimGlove, Box<dyn Recorder>>,
    /// The table and the objects.
    pub scene: Scene,
    /// What the hand did.
    pub hand_log: HandLog,
    /// Every engine event so far.
    pub events: Vec<Event>,
    /// The observation of the latest gaze sample.
    pub last_observation: Option<crate::perception::Observation>,
    /// The latest detector frame (10 Hz).
    pub last_detections: Option<crate::perception::detections::DetectionFrame>,
    /// The latest gaze sample and the depth that came with it.
    pub last_input: Option<(
        crate::perception::eyetracker::GazeSample,
        crate::session::DepthRoi,
    )>,
    head: SimHead,
    eye: SimEyeTracker,
    depth: SimDepthCamera,
    images: Option<DepthImages>,
    detector: SimDetector,
    mocap: SimMocap,
    hand: HandContents,
    held_offset: Vector3<f64>,
    slip_at_s: Option<f64>,
    /// The axis of the last tool rotation that tilted into a pour, until it turns back.
    tilt: Option<nalgebra::Unit<Vector3<f64>>>,
    noise: Noise,
    config: SimConfig,
    rng: Pcg64,
    step: u64,
    glove_seen: usize,
    /// Events already looked at for arm steps the hand acts on.
    events_seen: usize,
    narrator: Narrator,
    pacer: Option<Pacer>,
}

/// The whole depth images a world renders: the decimated camera, every `period` steps.
struct DepthImages {
    camera: SimDepthCamera,
    period: u64,
}

/// The stream of a participant's own error (drawn from the cohort's seed).
const PARTICIPANT_STREAM: u64 = 20;
/// The stream of the lab's calibrations (drawn from the cohort's seed).
const LAB_STREAM: u64 = 21;

fn stream(seed: u64, subject: u64, index: u64) -> Pcg64 {
    Pcg64::seed_from_u64(
        seed ^ subject.wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03),
    )
}

impl World {
    /// A world with `classes` standing in random boxes, running the verified machine.
    pub fn new(
        verified: Verified,
        classes: &[&str],
        config: &SimConfig,
    ) -> Result<Self, WorldError> {
        World::with_recorder(verified, classes, config, Box::new(NoRecorder))
    }

    /// [`World::new`] whose session records to `recorder`; its set-up is
    /// [`setup_for`]`(config)`.
    pub fn with_recorder(
        verified: Verified,
        classes: &[&str],
        config: &SimConfig,
        recorder: Box<dyn Recorder>,
    ) -> Result<Self, WorldError> {
        let arm = SimArm::new(SimArmConfig::default());
        World::with_setup(verified, &setup_for(config), classes, config, recorder, arm)
    }

    /// True when the last events include a chosen transition.
    pub fn chosen(events: &[Event]) -> bool {
        events
            .iter()
            .any(|e| matches!(e.kind, EventKind::TransitionChosen { .. }))
    }
}

impl<A: Arm> World<A> {
    /// A world on `arm`, whose session is built from `setup` (such as the shipped
    /// `config/setup.yaml`, or [`setup_for`] with the arm's own [`ArmSetup`]); `setup.arm`
    /// should describe `arm`, and the simulated camera, head and glove stay those of the
    /// simulated rig, so the rest of the set-up should describe that rig. The user's TCP
    /// offset is the set-up's rig ([`setup_for`] puts `config.tcp_offset_m` there); the rest
    /// as [`World::with_recorder`].
    pub fn with_setup(
        verified: Verified,
        setup: &Setup,
        classes: &[&str],
        config: &SimConfig,
        recorder: Box<dyn Recorder>,
        arm: A,
    ) -> Result<Self, WorldError> {
        let mut layout = stream(config.seed, config.subject, 1);
        let (scene, _) = Scene::random(verified.catalog(), classes, &mut layout)?;
        let camera = rig::camera();
        let glove = SimGlove::new(SimGloveConfig {
            seed: config.seed,
            noise: if config.noise == Noise::off() {
                0.0
            } else {
                0.05
            },
            ..SimGloveConfig::default()
        });
        let hand = glove.contents();
        let session = setup.session(verified, arm, glove, recorder)?;
        let noise = config.noise;
        let mut head_rng = stream(config.seed, config.subject, 2);
        let budget = &noise.gaze;
        let participant = Participant::draw(
            budget,
            &camera,
            &mut stream(config.cohort, config.subject, PARTICIPANT_STREAM),
        );
        let errors = RigErrors {
            rigid_body: budget.rigid_body_error(),
            world_to_robot: world_to_robot_error(
                budget,
                &rig::base_to_world(),
                &mut stream(config.cohort, 0, LAB_STREAM),
            ),
        };
        Ok(World {
            session,
            scene,
            hand_log: HandLog::default(),
            events: Vec::new(),
            last_observation: None,
            last_detections: None,
            last_input: None,
            head: SimHead::new(budget.head_sway_m, errors, &mut head_rng),
            eye: SimEyeTracker::new(
                noise,
                camera,
                participant,
                stream(config.seed, config.subject, 3),
            ),
            depth: SimDepthCamera::new(noise, camera, stream(config.seed, config.subject, 4)),
            images: None,
            detector: SimDetector::new(noise, camera, stream(config.seed, config.subject, 5)),
            mocap: SimMocap::new(noise.gaze, stream(config.seed, config.subject, 6)),
            hand,
            held_offset: Vector3::zeros(),
            slip_at_s: None,
            tilt: None,
            noise,
            config: *config,
            rng: stream(config.seed, config.subject, 7),
            step: 0,
            glove_seen: 0,
            events_seen: 0,
            narrator: Narrator::default(),
            pacer: None,
        })
    }

    /// Calls `pacer` at the start of every step with the step's simulated time.
    pub fn set_pacer(&mut self, pacer: Pacer) {
        self.pacer = Some(pacer);
    }

    /// From the next step on, the depth camera also renders whole images in `mode` and
    /// hands them to the session (to be recorded). Their noise has its own stream, so the rest
    /// of the run is the same with or without them.
    pub fn record_depth_images(&mut self, mode: &ImageMode) -> Result<(), WorldError> {
        let camera = mode.camera(self.depth.model())?;
        let period = mode.period(eye::RATE_HZ)?;
        let rng = stream(self.config.seed, self.config.subject, 8);
        self.images = Some(DepthImages {
            camera: SimDepthCamera::new(self.noise, camera, rng),
            period,
        });
        Ok(())
    }

    /// Seconds on the simulated clock.
    pub fn now_s(&self) -> f64 {
        self.step as f64 * STEP_S
    }

    /// The engine.
    pub fn engine(&self) -> &Engine<A, SimGlove> {
        self.session.engine()
    }

    /// The machine.
    pub fn machine(&self) -> &Machine {
        self.session.engine().machine()
    }

    /// The catalogue the machine runs with.
    pub fn catalog(&self) -> &Catalog {
        self.session.engine().catalog()
    }

    /// The user's palm, base frame.
    pub fn palm(&self) -> Point3<Base> {
        Point3::from_vector(
            self.engine().arm().pose().position.coords + Vector3::from(PALM_OFFSET_M),
        )
    }

    /// The user's random stream (timing, choices).
    pub fn rng(&mut self) -> &mut Pcg64 {
        &mut self.rng
    }

    /// The eye tracker.
    pub fn eye_tracker(&self) -> &SimEyeTracker {
        &self.eye
    }

    /// The noise levels.
    pub fn noise(&self) -> &Noise {
        &self.noise
    }

    /// Where the user's camera is without sway, base frame, metres.
    pub fn eye(&self) -> Vector3<f64> {
        self.head.eye()
    }

    /// Where a held object's centre is relative to the palm, metres.
    pub fn held_offset(&self) -> Vector3<f64> {
        self.held_offset
    }

    /// The user leans, moving the head to `offset` from its nominal place.
    pub fn lean(&mut self, offset: Vector3<f64>) {
        self.head.lean(offset);
    }

    /// Turns the head so `aim` appears at image column `u_px`.
    pub fn aim_head(&mut self, aim: &Point3<Base>, u_px: f64) {
        self.head.aim(aim, u_px);
    }

    /// The true camera pose now.
    pub fn camera_pose(
        &self,
    ) -> crate::perception::frames::Isometry<crate::perception::frames::Camera, Base> {
        self.head.camera_to_base(self.now_s())
    }

    /// One 60 Hz step with the user fixating `gaze`; narration lines go to `out`.
    pub fn step(
        &mut self,
        gaze: &Point3<Base>,
        out: &mut dyn FnMut(Line),
    ) -> Result<(), WorldError> {
        let first_event = self.events.len();
        let (t, camera) = self.advance()?;
        if self
            .step
            .is_multiple_of((eye::RATE_HZ / super::detector::RATE_HZ) as u64)
        {
            let frame = self.detector.frame(t, &self.scene, &camera);
            let classified = self.session.on_detections(&frame)?;
            if let Some(label) = classified.unknown_labels().first() {
                return Err(WorldError::UnknownLabel(label.to_string()));
            }
            self.last_detections = Some(frame);
        }
        if let Some(images) = self.images.as_mut()
            && self.step.is_multiple_of(images.period)
        {
            let image = images.camera.image(&self.scene, &camera);
            self.session
                .on_depth_image(t, &image, images.camera.model());
        }
        let (sample, roi) = self.sense(t, &camera, gaze);
        let gazed = self.session.on_gaze(&sample, &roi, &mut self.events)?;
        self.last_observation = Some(gazed.observation);
        self.last_input = Some((sample, roi));
        self.update_hand(t, out);
        self.session.tick(t, &mut self.events)?;
        let engine = self.session.engine();
        for event in &self.events[first_event..] {
            if let Some(line) = self.narrator.line(event, engine.machine()) {
                out(line);
            }
        }
        Ok(())
    }

    /// One 60 Hz step of the devices alone, for the accuracy experiment: the head poses go to
    /// the session, the user fixates `gaze`, and the gaze sample comes back with the depth
    /// around it when `with_depth` (the detector, the engine and the hand do not run).
    pub fn look_step(
        &mut self,
        gaze: &Point3<Base>,
        with_depth: bool,
    ) -> Result<Option<(GazeSample, DepthRoi)>, WorldError> {
        let (t, camera) = self.advance()?;
        Ok(if with_depth {
            Some(self.sense(t, &camera, gaze))
        } else {
            self.eye.sample(t, gaze, &camera);
            None
        })
    }

    /// Moves the clock one step (waiting for the pacer, if any) and gives the session the
    /// head poses of the step; the time and the true camera pose now.
    fn advance(&mut self) -> Result<(f64, Isometry<Camera, Base>), WorldError> {
        self.step += 1;
        let t = self.now_s();
        if let Some(pacer) = &mut self.pacer {
            pacer(t);
        }
        for dt in [STEP_S / 2.0, 0.0] {
            let pose = self.mocap.sample(t - dt, &self.head);
            self.session.on_head_pose(pose)?;
        }
        Ok((t, self.head.camera_to_base(t)))
    }

    /// The gaze sample at `t` of the user fixating `gaze`, and the depth around its pixel
    /// from the depth image the budget's `depth_age_s` old.
    fn sense(
        &mut self,
        t: f64,
        camera: &Isometry<Camera, Base>,
        gaze: &Point3<Base>,
    ) -> (GazeSample, DepthRoi) {
        let sample = self.eye.sample(t, gaze, camera);
        let imaged = self.head.camera_to_base(t - self.noise.gaze.depth_age_s);
        let roi = self.depth.roi(
            &self.scene,
            &imaged,
            crate::session::scene_to_depth(&sample),
        );
        (sample, roi)
    }

    /// Steps while `until` is false, at most `max_s`; the gaze point is recomputed each step.
    pub fn run_until(
        &mut self,
        max_s: f64,
        mut gaze: impl FnMut(&Self) -> Point3<Base>,
        mut until: impl FnMut(&Self, &[Event]) -> bool,
        out: &mut dyn FnMut(Line),
    ) -> Result<bool, WorldError> {
        let end = self.now_s() + max_s;
        let first = self.events.len();
        while self.now_s() < end {
            let g = gaze(self);
            self.step(&g, out)?;
            if until(self, &self.events[first..]) {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// The glove's new commands and the arm's new steps acted out on the objects; held
    /// objects follow the palm.
    fn update_hand(&mut self, t: f64, out: &mut dyn FnMut(Line)) {
        let palm = self.palm();
        let glove: Vec<GloveCommand> = self.engine().glove().commands()[self.glove_seen..].to_vec();
        self.glove_seen += glove.len();
        for command in glove {
            match command {
                GloveCommand::Close { .. } => self.close_hand(t, &palm, out),
                GloveCommand::Open { .. } => self.open_hand(t, &palm, out),
                GloveCommand::Hold { .. } => {}
            }
        }
        let rotations: Vec<ToolRotation> = self.events[self.events_seen..]
            .iter()
            .filter_map(|e| match &e.kind {
                EventKind::StepStarted {
                    primitive: Primitive::RotateTool { rotation, .. },
                    ..
                } => Some(*rotation),
                _ => None,
            })
            .collect();
        self.events_seen = self.events.len();
        for rotation in rotations {
            if rotation.angle_rad <= 0.0 {
                continue;
            }
            // A pour tilts about an axis and turns back about the opposite one; the hand's
            // failure model acts once per pour, on the tilt.
            let back = self
                .tilt
                .is_some_and(|axis| axis.dot(&rotation.axis) < -0.999);
            self.tilt = (!back).then_some(rotation.axis);
            if !back && self.scene.things.iter().any(|th| th.held) {
                self.hand_log.pours.push(palm);
                if chance(&mut self.rng, self.noise.hand.pour_slip_rate) {
                    self.slip_at_s = Some(t + 0.6);
                } else if chance(&mut self.rng, self.noise.hand.pour_turn_rate) {
                    for thing in self.scene.things.iter_mut().filter(|th| th.held) {
                        thing.upright = false;
                    }
                    out(Line {
                        time_s: t,
                        text: "world: the cup turns in the grasp".to_string(),
                    });
                }
            }
        }
        if self.slip_at_s.is_some_and(|s| t >= s) {
            self.slip_at_s = None;
            self.hand_log.slipped = true;
            self.put_down(&palm, false);
            self.hand.set(None);
            out(Line {
                time_s: t,
                text: "world: the cup slips out of the hand".to_string(),
            });
        }
        let offset = self.held_offset;
        for thing in self.scene.things.iter_mut().filter(|th| th.held) {
            let shift = palm.coords + offset - thing.solid.centre();
            thing.solid.translate(shift);
        }
    }

    fn close_hand(&mut self, t: f64, palm: &Point3<Base>, out: &mut dyn FnMut(Line)) {
        let catalog = self.session.engine().catalog();
        let graspable = catalog.objects.bit_index("G");
        let nearest = self
            .scene
            .things
            .iter()
            .enumerate()
            .filter(|(_, th)| {
                let bits = catalog
                    .objects
                    .class(th.class)
                    .map_or(0, |c| c.affordances.0);
                graspable.is_some_and(|g| bits & (1 << g) != 0)
            })
            .map(|(i, th)| (i, surface_distance(&th.solid, palm)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((index, distance)) = nearest else {
            return;
        };
        // Certain within 2 cm of the surface, impossible beyond 5 cm; then the hand's failure
        // model.
        let reach = ((0.05 - distance) / 0.03).clamp(0.0, 1.0);
        let in_place = reach >= 1.0 || (reach > 0.0 && self.rng.random_range(0.0..1.0) < reach);
        let grip = if !in_place {
            Grip::TooFar
        } else if chance(&mut self.rng, self.noise.hand.grasp_miss_rate) {
            Grip::Failed
        } else {
            Grip::Held
        };
        self.hand_log.closes.push(Close {
            distance_m: distance,
            grip,
        });
        let text = if grip == Grip::Held {
            let thing = &mut self.scene.things[index];
            thing.held = true;
            self.held_offset = thing.solid.centre() - palm.coords;
            self.hand.set(Some(0.5));
            format!(
                "world: the hand closes on the {} ({:.1} cm from it)",
                thing.label,
                distance * 100.0
            )
        } else {
            format!(
                "world: the hand closes on nothing ({:.1} cm from the nearest object)",
                distance * 100.0
            )
        };
        out(Line { time_s: t, text });
    }

    fn open_hand(&mut self, t: f64, palm: &Point3<Base>, out: &mut dyn FnMut(Line)) {
        self.hand_log.opens.push(*palm);
        if self.scene.things.iter().any(|th| th.held) {
            self.put_down(palm, true);
            out(Line {
                time_s: t,
                text: "world: the hand opens and lets go".to_string(),
            });
        }
        self.hand.set(None);
    }

    /// The held object comes to rest on the table under it.
    fn put_down(&mut self, palm: &Point3<Base>, keep_upright: bool) {
        let offset = self.held_offset;
        for thing in self.scene.things.iter_mut().filter(|th| th.held) {
            thing.held = false;
            if !keep_upright {
                thing.upright = false;
            }
            let c = palm.coords + offset;
            let lowest = thing
                .solid
                .bounding_corners()
                .iter()
                .map(|p| p.z)
                .fold(f64::INFINITY, f64::min);
            let centre = thing.solid.centre();
            thing
                .solid
                .translate(Vector3::new(c.x - centre.x, c.y - centre.y, -lowest));
        }
    }

    /// Extra human delay before an act: 0.4 s plus the noise, never below 0.15 s.
    pub fn reaction_s(&mut self) -> f64 {
        let sd = self.noise.timing_sd_s;
        (0.4 + gaussian(&mut self.rng, sd)).max(0.15)
    }
}

/// The session of the simulated set-up of a user not calibrated (the simulated UR10, the
/// rig, the observer and the classifier of [`World`]) on a glove and a recorder; a replay
/// builds the same one.
pub fn session<G: Glove, R: Recorder>(
    verified: Verified,
    glove: G,
    recorder: R,
) -> Result<Session<SimArm, G, R>, WorldError> {
    let arm = SimArm::new(SimArmConfig::default());
    Ok(setup().session(verified, arm, glove, recorder)?)
}

/// The simulated set-up of a user not calibrated ([`setup_for`] without a TCP offset).
pub fn setup() -> Setup {
    setup_with(None)
}

/// The set-up of a world made with `config`, as its recording must store it.
pub fn setup_for(config: &SimConfig) -> Setup {
    setup_with(config.tcp_offset_m)
}

/// The simulated set-up as a recording stores it: the rig (corrected by the user's TCP offset
/// calibration, if any), the observer, the classifier and the engine's configuration of
/// [`World`], the UR10 twin at its initial joints, the simulated glove.
fn setup_with(tcp_offset_m: Option<[f64; 3]>) -> Setup {
    Setup {
        version: crate::session::setup::VERSION,
        source: "sim".to_string(),
        rig: (&gaze_rig_for(tcp_offset_m)).into(),
        depth: DepthSetup {
            window_px: 5,
            min_m: 0.1,
            max_m: 5.0,
        },
        head_pose: HeadPoseSetup {
            stop_plans_after_s: Some(PoseLimits::default().max_age_s),
            ..(&PoseLimits::default()).into()
        },
        observer: ObserverConfig::default(),
        grasp_calibration: grasp_calibration(),
        engine: (&EngineConfig::default()).into(),
        arm: ArmSetup::twin(SimArmConfig::default()),
        glove: GloveKind::Sim,
    }
}

/// The simulated rig: the scene camera on the head, the world and the robot base.
pub fn gaze_rig() -> GazeRig {
    gaze_rig_for(None)
}

/// The simulated rig for a user with the calibrated TCP offset `tcp_offset_m` (gaze point on
/// the hand − TCP). Its difference from the attachment's palm offset [`PALM_OFFSET_M`] is the
/// user's constant 3D gaze error where they calibrated; it is taken off every gaze point (a
/// translation of world → base). A reach then lands where it would with the offset applied
/// to the TCP (the paper's way), and the pour still turns about the cup's real tip, which
/// the engine finds from the palm offset.
pub fn gaze_rig_for(tcp_offset_m: Option<[f64; 3]>) -> GazeRig {
    let correction = tcp_offset_m.map_or(Vector3::zeros(), |o| {
        Vector3::from(PALM_OFFSET_M) - Vector3::from(o)
    });
    GazeRig {
        camera: rig::camera(),
        method: Method::Pinhole,
        camera_to_head: rig::camera_to_head(),
        world_to_base: crate::perception::frames::Isometry::from_parts(
            correction,
            nalgebra::UnitQuaternion::identity(),
        ) * rig::base_to_world().inverse(),
    }
}

/// The simulated glove's grasp-state thresholds.
pub fn grasp_calibration() -> GraspCalibration {
    GraspCalibration {
        closed_tension_n: 2.0,
        closed_voltage_v: 0.8,
        holding_force_n: 1.0,
        hysteresis: 0.2,
    }
}

/// How far the palm is from the solid's surface (0 inside), metres.
pub fn surface_distance(solid: &Solid, palm: &Point3<Base>) -> f64 {
    let p = palm.coords;
    match *solid {
        Solid::Cylinder {
            base,
            radius_m,
            height_m,
        } => {
            let radial = ((p.x - base.x).hypot(p.y - base.y) - radius_m).max(0.0);
            let vertical = (base.z - p.z).max(p.z - base.z - height_m).max(0.0);
            radial.hypot(vertical)
        }
        Solid::Sphere { centre, radius_m } => ((p - centre).norm() - radius_m).max(0.0),
        Solid::Cuboid { min, max } => {
            let d = Vector3::new(
                (min.x - p.x).max(p.x - max.x).max(0.0),
                (min.y - p.y).max(p.y - max.y).max(0.0),
                (min.z - p.z).max(p.z - max.z).max(0.0),
            );
            d.norm()
        }
    }
}
