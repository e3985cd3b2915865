//! A controller that embeds gazegrammar: its own arm and glove drivers, its own gaze source,
//! its own loop and clock. It builds without any cargo feature:
//!
//! ```sh
//! cargo run --no-default-features --example embed
//! ```
//!
//! The user looks at a cup on the table; the session turns the gaze samples, depth, head poses
//! and detector frames into an intent, the verified grammar chooses `reach(gaze), grasp`, and
//! the engine drives the arm and the glove through the safety layer. The example exits 0 once
//! the hand holds the cup, 1 if it does not within its time.
//!
//! Here the drivers are stand-ins (an arm that follows each command exactly, a glove that closes
//! in half a second and then feels the cup) and the gaze source is scripted (it sees the cup
//! through the set-up's camera). A real controller puts its UR driver, its glove, its eye
//! tracker, depth camera, motion capture and detector in their place; the loop stays the same.

use std::path::Path;
use std::process::ExitCode;

use gazegrammar::engine::kinematics::Joints;
use gazegrammar::engine::{
    AngularLimits, Arm, ArmError, ArmFault, ArmModel, ArmStatus, Event, Glove, GloveError,
    GloveStatus, LinearLimits, Pose, ToolRotation,
};
use gazegrammar::machine::{Acceptance, GrammarFiles, load};
use gazegrammar::nalgebra::{UnitQuaternion, Vector3};
use gazegrammar::perception::camera::Pixel;
use gazegrammar::perception::detections::{Detection, DetectionFrame};
use gazegrammar::perception::eyetracker::GazeSample;
use gazegrammar::perception::frames::{Base, Camera, Head, Isometry, Point3, World};
use gazegrammar::perception::gaze3d::GazeRig;
use gazegrammar::perception::grasp::GloveReading;
use gazegrammar::perception::head_pose::PoseSample;
use gazegrammar::perception::scene::{PixelBox, ScenePixel};
use gazegrammar::session::{DepthRoi, NoRecorder, Setup};

/// The control loop's period: one gaze sample (60 Hz), seconds.
const STEP_S: f64 = 1.0 / 60.0;
/// How long the example runs at most, seconds.
const RUN_S: f64 = 20.0;

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!("the hand does not hold the cup after {RUN_S} s");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

// ANCHOR: controller
fn run() -> Result<bool, Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // One call reads the grammar and its catalogue, compiles and verifies them: a `Verified`
    // machine, or a `LoadError` with every diagnostic (its `Display` renders them as
    // `gazegrammar check` does). Only a verified machine runs.
    let files = GrammarFiles {
        grammar: root.join("grammars/assist.grammar"),
        objects: root.join("objects.yaml"),
        actions: root.join("actions"),
    };
    let verified = load(&files, &Acceptance::default())?;
    // The rig (camera, fixed transforms), depth window, head-pose limits, observer, grasp
    // calibration and the engine's safety limits, from one YAML file (errors name its line
    // and column). The shipped one describes the simulated rig of `gazegrammar demo`.
    let setup = Setup::read(&root.join("config/setup.yaml"))?;
    let arm = ExactArm::new(setup.arm.initial_tool()?, setup.arm.initial_joints);
    let mut session = setup.session(verified, arm, StandInGlove::new(), NoRecorder)?;
    let gaze = ScriptedGaze::new(setup.rig.gaze_rig()?);
    let mut events: Vec<Event> = Vec::new();

    for step in 0..(RUN_S / STEP_S) as u64 {
        let now_s = step as f64 * STEP_S; // your clock: the engine never reads one
        // Inputs in time order. Each call says what it could not use (also counted in
        // `session.dropped()`); none of them changes anything when it refuses.
        if let Err(e) = session.on_head_pose(gaze.head_pose(now_s)) {
            eprintln!("head pose refused: {e}");
        }
        if step % 6 == 0 {
            session.on_detections(&gaze.detections(now_s))?; // 10 Hz
        }
        let (sample, depth) = gaze.sample(now_s);
        let gazed = session.on_gaze(&sample, &depth, &mut events)?;
        if let Err(why) = &gazed.point {
            eprintln!("no 3D gaze point: {why}");
        }
        // The tick is what moves plans on: it polls the arm and the glove, ends finished steps,
        // starts the next, classifies the glove's grasp. Without it every intent after the
        // first is ignored as busy.
        session.tick(now_s, &mut events)?;

        let machine = session.engine().machine();
        for event in events.drain(..) {
            // `display` names states, transitions, actions and classes.
            println!("[{:6.2} s] {}", event.time_s, event.display(machine));
        }
        if session.engine().held().is_some() && !session.engine().is_busy() {
            println!("the hand holds the cup; not used: {}", session.dropped());
            return Ok(true);
        }
    }
    Ok(false)
}
// ANCHOR_END: controller

/// An arm driver stand-in: the TCP follows each command at its speed limit, exactly. A real
/// driver sends the command to the controller and reads its state back in `poll`.
///
/// The engine's completion rule: a move is done when `poll` reports `Steady` with the TCP
/// within `position_tolerance_m` (and `angle_tolerance_rad`) of the target, within the
/// step's nominal duration plus `step_timeout_margin_s`.
struct ExactArm {
    model: ArmModel,
    joints: Joints,
    pose: Pose,
    status: ArmStatus,
    motion: Option<Motion>,
}

/// The motion under way.
struct Motion {
    start_s: f64,
    duration_s: f64,
    from: Pose,
    path: Path3,
}

enum Path3 {
    Line(Pose),
    Turn(ToolRotation),
}

impl ExactArm {
    fn new(pose: Pose, joints: Option<Joints>) -> Self {
        let model = ArmModel::ur10(gazegrammar::nalgebra::Isometry3::identity());
        // An arm that cannot read its joints solves them from its pose.
        let joints = joints
            .or_else(|| model.solve_near(&pose, &[0.0; 6]).ok())
            .unwrap_or([0.0; 6]);
        ExactArm {
            model,
            joints,
            pose,
            status: ArmStatus::Steady,
            motion: None,
        }
    }

    fn start(&mut self, now_s: f64, duration_s: f64, path: Path3) -> Result<(), ArmError> {
        match self.status {
            ArmStatus::Fault(fault) => Err(ArmError::Faulted(fault)),
            ArmStatus::Moving => Err(ArmError::Busy),
            ArmStatus::Steady => {
                self.motion = Some(Motion {
                    start_s: now_s,
                    duration_s,
                    from: self.pose,
                    path,
                });
                self.status = ArmStatus::Moving;
                Ok(())
            }
        }
    }
}

impl Arm for ExactArm {
    fn move_linear(
        &mut self,
        now_s: f64,
        target: &Pose,
        limits: &LinearLimits,
    ) -> Result<(), ArmError> {
        if !target.is_finite() || !positive(limits.speed_m_s) {
            return Err(ArmError::InvalidCommand("target or speed"));
        }
        let duration_s = self.pose.distance(target) / limits.speed_m_s;
        self.start(now_s, duration_s, Path3::Line(*target))
    }

    fn rotate_tool(
        &mut self,
        now_s: f64,
        rotation: &ToolRotation,
        limits: &AngularLimits,
    ) -> Result<(), ArmError> {
        if !rotation.is_finite() || !positive(limits.speed_rad_s) {
            return Err(ArmError::InvalidCommand("rotation or speed"));
        }
        let duration_s = rotation.angle_rad.abs() / limits.speed_rad_s;
        self.start(now_s, duration_s, Path3::Turn(*rotation))
    }

    fn stop(&mut self, _now_s: f64) -> Result<(), ArmError> {
        self.motion = None;
        if self.status == ArmStatus::Moving {
            self.status = ArmStatus::Steady;
        }
        Ok(())
    }

    fn poll(&mut self, now_s: f64) -> Result<ArmStatus, ArmError> {
        let Some(motion) = &self.motion else {
            return Ok(self.status);
        };
        let u = if motion.duration_s > 0.0 {
            ((now_s - motion.start_s) / motion.duration_s).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let pose = match &motion.path {
            Path3::Line(target) => motion.from.interpolate(target, u),
            Path3::Turn(rotation) => rotation.pose_at(&motion.from, u),
        };
        match self.model.solve_near(&pose, &self.joints) {
            Ok(joints) => {
                self.joints = joints;
                self.pose = pose;
                if u >= 1.0 {
                    self.motion = None;
                    self.status = ArmStatus::Steady;
                }
            }
            Err(_) => {
                self.motion = None;
                self.status = ArmStatus::Fault(ArmFault::Singularity);
            }
        }
        Ok(self.status)
    }

    fn pose(&self) -> Pose {
        self.pose
    }

    fn status(&self) -> ArmStatus {
        self.status
    }

    fn model(&self) -> ArmModel {
        self.model
    }

    fn joints(&self) -> Joints {
        self.joints
    }

    fn clear_fault(&mut self, _now_s: f64) -> Result<(), ArmError> {
        self.status = ArmStatus::Steady;
        Ok(())
    }
}

/// Finite and above zero.
fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// A glove stand-in: it closes in half a second and then feels an object (the tendon taut,
/// the fingertips pressed); it opens at once. A real driver talks to the glove.
struct StandInGlove {
    closing_since_s: Option<f64>,
    reading: GloveReading,
    status: GloveStatus,
}

impl StandInGlove {
    fn new() -> Self {
        StandInGlove {
            closing_since_s: None,
            reading: GloveReading {
                time_s: 0.0,
                tendon_tension: 0.0,
                motor_voltage: 0.0,
                fingertip_force: [0.0; 3],
            },
            status: GloveStatus::Still,
        }
    }
}

impl Glove for StandInGlove {
    fn close(&mut self, now_s: f64, force: f64) -> Result<(), GloveError> {
        if !(0.0..=1.0).contains(&force) {
            return Err(GloveError::InvalidForce(force));
        }
        self.closing_since_s = Some(now_s);
        self.status = GloveStatus::Moving;
        Ok(())
    }

    fn open(&mut self, _now_s: f64) -> Result<(), GloveError> {
        self.closing_since_s = None;
        self.status = GloveStatus::Still;
        Ok(())
    }

    /// A closed hand stays closed; a hand still closing stops short (and reads open).
    fn hold(&mut self, now_s: f64) -> Result<(), GloveError> {
        if self.closing_since_s.is_some_and(|t| now_s - t < 0.5) {
            self.closing_since_s = None;
        }
        self.status = GloveStatus::Still;
        Ok(())
    }

    fn poll(&mut self, now_s: f64) -> Result<GloveStatus, GloveError> {
        let closed = self.closing_since_s.is_some_and(|t| now_s - t >= 0.5);
        if closed {
            self.status = GloveStatus::Still;
        }
        self.reading = GloveReading {
            time_s: now_s,
            tendon_tension: if closed { 4.0 } else { 0.0 },
            motor_voltage: if closed { 1.5 } else { 0.0 },
            fingertip_force: if closed { [3.0; 3] } else { [0.0; 3] },
        };
        Ok(self.status)
    }

    fn reading(&self) -> GloveReading {
        self.reading
    }

    fn status(&self) -> GloveStatus {
        self.status
    }
}

/// A scripted gaze source: the user sits with their eyes at the engine's default seat and
/// looks at a cup in the middle of the table. It gives what the real devices give: head poses
/// in the motion-capture world, gaze pixels on the scene image, the depth around them and
/// the detector's boxes.
struct ScriptedGaze {
    rig: GazeRig,
    cup: Point3<Base>,
    head_to_world: Isometry<Head, World>,
}

impl ScriptedGaze {
    fn new(rig: GazeRig) -> Self {
        let [x, y, z] = gazegrammar::engine::config::SEATED_EYE_M;
        let eye = Vector3::new(x, y, z);
        let cup = Point3::new(0.58, 0.0, 0.05);
        // The scene camera looks at the cup, its image's "down" toward the table.
        let look = UnitQuaternion::face_towards(&(cup.coords - eye), &-Vector3::z());
        let camera_to_base = Isometry::<Camera, Base>::from_parts(eye, look);
        let head_to_base = camera_to_base * rig.camera_to_head.inverse();
        let head_to_world = rig.world_to_base.inverse() * head_to_base;
        ScriptedGaze {
            rig,
            cup,
            head_to_world,
        }
    }

    fn head_pose(&self, now_s: f64) -> PoseSample {
        PoseSample {
            time_s: now_s,
            position_m: self.head_to_world.translation(),
            orientation: self.head_to_world.rotation().into_inner(),
            tracked: true,
        }
    }

    /// The cup as the scene camera sees it: its pixel and its depth.
    fn cup_in_image(&self) -> (Pixel, f64) {
        let base_to_camera =
            (self.rig.world_to_base * self.head_to_world * self.rig.camera_to_head).inverse();
        let cup = base_to_camera.transform(&self.cup);
        let pixel = self
            .rig
            .camera
            .project(&cup)
            .unwrap_or(Pixel::new(0.0, 0.0));
        (pixel, cup.z())
    }

    /// A gaze sample on the cup, with a 9 x 9 depth region around it (millimetre counts).
    fn sample(&self, now_s: f64) -> (GazeSample, DepthRoi) {
        let (pixel, depth_m) = self.cup_in_image();
        let sample = GazeSample {
            time_s: now_s,
            // Scene-image coordinates put (0, 0) at the image's corner.
            pixel: ScenePixel::new(pixel.u + 0.5, pixel.v + 0.5),
            confidence: 0.95,
        };
        let depth = DepthRoi {
            left: (pixel.u.round() as u32).saturating_sub(4),
            top: (pixel.v.round() as u32).saturating_sub(4),
            width: 9,
            height: 9,
            data: vec![(depth_m * 1000.0).round() as u16; 81],
            unit_m: 0.001,
        };
        (sample, depth)
    }

    /// The detector's frame: the cup's box, with the gaze in its right-hand third (the
    /// intent region).
    fn detections(&self, now_s: f64) -> DetectionFrame {
        let (pixel, _) = self.cup_in_image();
        let (x, y) = (pixel.u + 0.5, pixel.v + 0.5);
        let detections = PixelBox::new(x - 50.0, y - 40.0, x + 10.0, y + 40.0)
            .map(|bbox| Detection {
                bbox,
                label: "cup".to_string(),
                confidence: 0.9,
            })
            .into_iter()
            .collect();
        DetectionFrame {
            time_s: now_s,
            detections,
        }
    }
}
