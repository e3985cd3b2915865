//! A session's set-up as one versioned document: the gaze rig, the depth window, the head-pose
//! limits, the observer, the grasp calibration, the engine's configuration and the devices.
//! A recording stores it (`setup.yaml`) so that a replay builds the session that ran, whoever
//! ran it (the simulator, the ROS 2 node, another rig, a real UR10). Numbers are kept exactly:
//! YAML writes every `f64` so that it reads back to the same bits, and rotations are used as
//! written (checked to be unit quaternions, not normalised again).

use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::safety_setup::{BodySetup, MarginsSetup, PlaneSetup, RotationSetup};
use super::{Recorder, Session};
use crate::drivers::sim::{SimArm, SimArmConfig};
use crate::engine::{
    Aabb, Arm, Engine, EngineConfig, Glove, GloveStop, KeepOut, Pose, SafetyLimits,
};
use crate::machine::Verified;
use crate::perception::camera::{CameraModel, Distortion, Intrinsics, Method};
use crate::perception::depth::DepthWindow;
use crate::perception::detections::LabelMap;
use crate::perception::frames::{Frame, Isometry, Point3};
use crate::perception::gaze3d::GazeRig;
use crate::perception::grasp_classifier::{GraspCalibration, GraspClassifier};
use crate::perception::head_pose::{HeadTrack, PoseLimits};
use crate::perception::observer::{Observer, ObserverConfig};

/// The document's version; a reader refuses others.
pub const VERSION: u32 = 1;

/// Why a set-up cannot be read or used.
#[derive(Debug, Error)]
pub enum SetupError {
    /// The text is not YAML or does not fit the schema (the message ends with the line and
    /// column, when the YAML parser knows them).
    #[error("{message}")]
    Yaml {
        /// What is wrong, and where.
        message: String,
        /// The line, from 1.
        line: Option<usize>,
        /// The column, from 1.
        column: Option<usize>,
    },
    /// The file cannot be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A set-up file that does not read (its path with what is wrong).
    #[error("{}: {error}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        error: Box<SetupError>,
    },
    /// Another version of the document.
    #[error("version {found} is not supported (this build reads version {VERSION})")]
    Version {
        /// The version found (0 when there is none).
        found: u64,
    },
    /// A value cannot be used.
    #[error("{field}: {reason}")]
    Invalid {
        /// Which.
        field: &'static str,
        /// Why.
        reason: String,
    },
}

/// Everything a session is built from besides the grammar, objects and actions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// [`VERSION`].
    pub version: u32,
    /// What ran the session: `sim` (the simulator) or `ros2` (the node).
    pub source: String,
    /// The scene camera and the fixed transforms.
    pub rig: RigSetup,
    /// The depth window around the gaze pixel.
    pub depth: DepthSetup,
    /// The head track's limits.
    pub head_pose: HeadPoseSetup,
    /// Context and intent.
    pub observer: ObserverConfig,
    /// The glove's grasp-state thresholds.
    pub grasp_calibration: GraspCalibration,
    /// Safety limits, workspace, keep-outs, tolerances, timeouts.
    pub engine: EngineSetup,
    /// The arm that ran and where its tool started.
    pub arm: ArmSetup,
    /// The glove that ran.
    pub glove: GloveKind,
}

/// A rigid transform: a translation and a unit quaternion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transform {
    /// Translation, metres.
    pub translation_m: [f64; 3],
    /// Rotation `[x, y, z, w]`.
    pub rotation_xyzw: [f64; 4],
}

/// The gaze rig.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSetup {
    /// The scene (depth-aligned) camera.
    pub camera: CameraSetup,
    /// The deprojection method.
    pub method: Method,
    /// The camera on the tracked head.
    pub camera_to_head: Transform,
    /// The motion-capture world in the robot base.
    pub world_to_base: Transform,
}

/// A camera's intrinsics and distortion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraSetup {
    /// Image size, focal lengths and principal point, pixels.
    #[serde(flatten)]
    pub intrinsics: Intrinsics,
    /// The distortion model.
    pub distortion: DistortionSetup,
}

/// A distortion model, written with a `model` key.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum DistortionSetup {
    /// No distortion.
    None,
    /// Brown-Conrady `[k1, k2, p1, p2, k3]`.
    BrownConrady {
        /// The coefficients.
        coefficients: [f64; 5],
    },
    /// RealSense's inverse Brown-Conrady `[k1, k2, p1, p2, k3]`.
    InverseBrownConrady {
        /// The coefficients.
        coefficients: [f64; 5],
    },
    /// Kannala-Brandt `[k1, k2, k3, k4]`.
    KannalaBrandt4 {
        /// The coefficients.
        coefficients: [f64; 4],
    },
}

/// The depth window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthSetup {
    /// Window side, pixels (odd).
    pub window_px: usize,
    /// Nearest valid depth, metres.
    pub min_m: f64,
    /// Farthest valid depth, metres.
    pub max_m: f64,
}

/// The head track's limits (see [`PoseLimits`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadPoseSetup {
    /// Largest gaze-after-pose age, seconds.
    pub max_age_s: f64,
    /// Largest gap interpolated across, seconds.
    pub max_gap_s: f64,
    /// Accepted quaternion norm deviation.
    pub unit_tolerance: f64,
    /// Poses kept.
    pub capacity: usize,
    /// A running plan stops when a tick finds no head pose within this many seconds of it
    /// (the arm does not move around a head whose place is unknown); none: plans go on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_plans_after_s: Option<f64>,
}

/// An axis-aligned box in the base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSetup {
    /// Smallest corner, metres.
    pub min_m: [f64; 3],
    /// Largest corner, metres.
    pub max_m: [f64; 3],
}

/// A keep-out zone.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KeepOutSetup {
    /// Its name.
    pub name: String,
    /// Its box.
    #[serde(flatten)]
    pub zone: BoxSetup,
}

/// The engine's configuration (see [`EngineConfig`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSetup {
    /// The tool stays inside.
    pub workspace: BoxSetup,
    /// The tool stays out.
    #[serde(default)]
    pub keep_outs: Vec<KeepOutSetup>,
    /// Safety planes the tool (and the elbow) stay behind.
    #[serde(default)]
    pub planes: Vec<PlaneSetup>,
    /// Tool speed limit, m/s.
    pub max_speed_m_s: f64,
    /// Tool acceleration limit, m/s².
    pub max_acceleration_m_s2: f64,
    /// Tool angular speed limit, rad/s.
    pub max_angular_speed_rad_s: f64,
    /// Tool angular acceleration limit, rad/s².
    pub max_angular_acceleration_rad_s2: f64,
    /// The user's palm relative to the TCP, base frame, metres.
    pub grasp_offset_m: [f64; 3],
    /// Acceleration of planned moves, m/s².
    pub linear_acceleration_m_s2: f64,
    /// Angular acceleration of planned rotations, rad/s².
    pub angular_acceleration_rad_s2: f64,
    /// Extra time before a step times out, seconds.
    pub step_timeout_margin_s: f64,
    /// Position tolerance of a finished move, metres.
    pub position_tolerance_m: f64,
    /// Angle tolerance of a finished rotation, radians.
    pub angle_tolerance_rad: f64,
    /// What the glove does when the engine stops: `hold` (the default) or `open`.
    #[serde(default, skip_serializing_if = "GloveStop::is_hold")]
    pub glove_on_stop: GloveStop,
    /// The margins kept beyond every limit.
    #[serde(default)]
    pub margins: MarginsSetup,
    /// The tool orientation and wrist rotation limits, the tool's extent, the holding
    /// orientation.
    #[serde(default)]
    pub rotation: RotationSetup,
    /// The user's body: head (placed by the head track), neck, torso, face zone, strapped arm.
    #[serde(default)]
    pub body: Option<BodySetup>,
}

/// Which arm ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmKind {
    /// The in-process UR10 twin (`drivers::sim`).
    Sim,
    /// A UR10 over RTDE (`drivers::ur`).
    Ur10,
    /// An arm driver node behind ROS topics.
    Topics,
}

/// Which glove ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GloveKind {
    /// The in-process simulated glove.
    Sim,
    /// A glove behind ROS 2 topics.
    Topics,
    /// The glove driver's wire protocol (`drivers::glove`).
    Wire,
}

/// The arm and where it started.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmSetup {
    /// Which arm.
    pub kind: ArmKind,
    /// The tool pose at the start, base frame.
    pub initial_tool: Transform,
    /// The joint angles at the start, radians, when known.
    #[serde(default)]
    pub initial_joints: Option<[f64; 6]>,
}

impl Setup {
    /// The document as YAML.
    pub fn to_yaml(&self) -> String {
        // Every field is a number, a string, a sequence or a map: this cannot fail.
        serde_yaml::to_string(self).unwrap_or_default()
    }

    /// Reads and checks a set-up file (such as the shipped `config/setup.yaml`); an error
    /// names the file, and the line and column where the YAML is wrong.
    pub fn read(path: &Path) -> Result<Self, SetupError> {
        let text = std::fs::read_to_string(path).map_err(|source| SetupError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Setup::from_yaml(&text).map_err(|error| SetupError::File {
            path: path.to_path_buf(),
            error: Box::new(error),
        })
    }

    /// Reads and checks a document: its version first, then the schema and every value.
    pub fn from_yaml(text: &str) -> Result<Self, SetupError> {
        let value: serde_yaml::Value = serde_yaml::from_str(text).map_err(yaml_error)?;
        let found = value
            .get("version")
            .and_then(serde_yaml::Value::as_u64)
            .unwrap_or(0);
        if found != u64::from(VERSION) {
            return Err(SetupError::Version { found });
        }
        // From the text again, not the value, so that a schema error keeps its line and column.
        let setup: Setup = serde_yaml::from_str(text).map_err(yaml_error)?;
        setup.rig.gaze_rig()?;
        setup.depth.window()?;
        setup.arm.initial_tool()?;
        if let Some(s) = setup.head_pose.stop_plans_after_s
            && !(s.is_finite() && s > 0.0)
        {
            return Err(invalid(
                "head_pose.stop_plans_after_s",
                "must be finite and positive",
            ));
        }
        setup
            .observer
            .validate()
            .map_err(|e| invalid("observer", e))?;
        Ok(setup)
    }

    /// The session this set-up describes, running the verified machine on `arm` and `glove`.
    pub fn session<A: Arm, G: Glove, R: Recorder>(
        &self,
        verified: Verified,
        arm: A,
        glove: G,
        recorder: R,
    ) -> Result<Session<A, G, R>, SetupError> {
        let engine = Engine::new(verified, self.engine.engine_config(), arm, glove)
            .map_err(|e| invalid("engine", e))?;
        let labels =
            LabelMap::from_objects(&engine.catalog().objects).map_err(|e| invalid("objects", e))?;
        let observer = Observer::new(&self.observer, labels).map_err(|e| invalid("observer", e))?;
        let session = Session::new(
            observer,
            self.rig.gaze_rig()?,
            HeadTrack::new(self.head_pose.limits()),
            self.depth.window()?,
            GraspClassifier::new(self.grasp_calibration),
            engine,
            recorder,
        );
        Ok(match self.head_pose.stop_plans_after_s {
            Some(max_age_s) => session.stop_plans_without_head_pose(max_age_s),
            None => session,
        })
    }
}

fn yaml_error(e: serde_yaml::Error) -> SetupError {
    let location = e.location();
    SetupError::Yaml {
        message: e.to_string(),
        line: location.as_ref().map(serde_yaml::Location::line),
        column: location.as_ref().map(serde_yaml::Location::column),
    }
}

fn invalid(field: &'static str, reason: impl std::fmt::Display) -> SetupError {
    SetupError::Invalid {
        field,
        reason: reason.to_string(),
    }
}

impl Transform {
    /// The transform of an isometry.
    pub fn of<From: Frame, To: Frame>(iso: &Isometry<From, To>) -> Self {
        Transform::from_parts(iso.translation(), iso.rotation())
    }

    /// The transform of a tool pose.
    pub fn of_pose(pose: &Pose) -> Self {
        Transform::from_parts(pose.position.coords, pose.rotation)
    }

    fn from_parts(t: Vector3<f64>, q: UnitQuaternion<f64>) -> Self {
        Transform {
            translation_m: [t.x, t.y, t.z],
            rotation_xyzw: [q.i, q.j, q.k, q.w],
        }
    }

    /// The translation and rotation, if finite and unit (within 1e-9; used as written).
    fn parts(
        &self,
        field: &'static str,
    ) -> Result<(Vector3<f64>, UnitQuaternion<f64>), SetupError> {
        let [x, y, z, w] = self.rotation_xyzw;
        let q = Quaternion::new(w, x, y, z);
        let finite = self.translation_m.iter().chain(&self.rotation_xyzw);
        if !finite.clone().all(|v| v.is_finite()) || (q.norm() - 1.0).abs() > 1e-9 {
            return Err(invalid(field, "needs finite numbers and a unit quaternion"));
        }
        Ok((
            Vector3::from(self.translation_m),
            UnitQuaternion::new_unchecked(q),
        ))
    }

    /// The isometry.
    pub fn isometry<From: Frame, To: Frame>(
        &self,
        field: &'static str,
    ) -> Result<Isometry<From, To>, SetupError> {
        let (t, q) = self.parts(field)?;
        Ok(Isometry::from_parts(t, q))
    }

    /// The tool pose.
    pub fn pose(&self, field: &'static str) -> Result<Pose, SetupError> {
        let (t, q) = self.parts(field)?;
        Ok(Pose::new(Point3::from_vector(t), q))
    }
}

impl From<Distortion> for DistortionSetup {
    fn from(d: Distortion) -> Self {
        match d {
            Distortion::None => DistortionSetup::None,
            Distortion::BrownConrady(coefficients) => {
                DistortionSetup::BrownConrady { coefficients }
            }
            Distortion::InverseBrownConrady(coefficients) => {
                DistortionSetup::InverseBrownConrady { coefficients }
            }
            Distortion::KannalaBrandt4(coefficients) => {
                DistortionSetup::KannalaBrandt4 { coefficients }
            }
        }
    }
}

impl From<DistortionSetup> for Distortion {
    fn from(d: DistortionSetup) -> Self {
        match d {
            DistortionSetup::None => Distortion::None,
            DistortionSetup::BrownConrady { coefficients } => {
                Distortion::BrownConrady(coefficients)
            }
            DistortionSetup::InverseBrownConrady { coefficients } => {
                Distortion::InverseBrownConrady(coefficients)
            }
            DistortionSetup::KannalaBrandt4 { coefficients } => {
                Distortion::KannalaBrandt4(coefficients)
            }
        }
    }
}

impl From<&GazeRig> for RigSetup {
    fn from(rig: &GazeRig) -> Self {
        RigSetup {
            camera: CameraSetup {
                intrinsics: *rig.camera.intrinsics(),
                distortion: (*rig.camera.distortion()).into(),
            },
            method: rig.method,
            camera_to_head: Transform::of(&rig.camera_to_head),
            world_to_base: Transform::of(&rig.world_to_base),
        }
    }
}

impl RigSetup {
    /// The gaze rig (the camera model checked).
    pub fn gaze_rig(&self) -> Result<GazeRig, SetupError> {
        let c = &self.camera;
        Ok(GazeRig {
            camera: CameraModel::new(c.intrinsics, c.distortion.into())
                .map_err(|e| invalid("rig.camera", e))?,
            method: self.method,
            camera_to_head: self.camera_to_head.isometry("rig.camera_to_head")?,
            world_to_base: self.world_to_base.isometry("rig.world_to_base")?,
        })
    }
}

impl From<&DepthWindow> for DepthSetup {
    fn from(w: &DepthWindow) -> Self {
        DepthSetup {
            window_px: w.size(),
            min_m: w.min_m(),
            max_m: w.max_m(),
        }
    }
}

impl DepthSetup {
    /// The depth window (checked).
    pub fn window(&self) -> Result<DepthWindow, SetupError> {
        DepthWindow::new(self.window_px, self.min_m, self.max_m).map_err(|e| invalid("depth", e))
    }
}

impl From<&PoseLimits> for HeadPoseSetup {
    fn from(l: &PoseLimits) -> Self {
        HeadPoseSetup {
            max_age_s: l.max_age_s,
            max_gap_s: l.max_gap_s,
            unit_tolerance: l.unit_tolerance,
            capacity: l.capacity,
            stop_plans_after_s: None,
        }
    }
}

impl HeadPoseSetup {
    /// The limits.
    pub fn limits(&self) -> PoseLimits {
        PoseLimits {
            max_age_s: self.max_age_s,
            max_gap_s: self.max_gap_s,
            unit_tolerance: self.unit_tolerance,
            capacity: self.capacity,
        }
    }
}

impl From<&Aabb> for BoxSetup {
    fn from(b: &Aabb) -> Self {
        BoxSetup {
            min_m: b.min.coords.into(),
            max_m: b.max.coords.into(),
        }
    }
}

impl BoxSetup {
    fn aabb(&self) -> Aabb {
        Aabb::new(
            Point3::from_vector(Vector3::from(self.min_m)),
            Point3::from_vector(Vector3::from(self.max_m)),
        )
    }
}

impl From<&EngineConfig> for EngineSetup {
    fn from(c: &EngineConfig) -> Self {
        let s = &c.safety;
        EngineSetup {
            workspace: (&s.workspace).into(),
            keep_outs: s
                .keep_outs
                .iter()
                .map(|k| KeepOutSetup {
                    name: k.name.clone(),
                    zone: (&k.zone).into(),
                })
                .collect(),
            planes: s.planes.iter().map(PlaneSetup::from).collect(),
            max_speed_m_s: s.max_speed_m_s,
            max_acceleration_m_s2: s.max_acceleration_m_s2,
            max_angular_speed_rad_s: s.max_angular_speed_rad_s,
            max_angular_acceleration_rad_s2: s.max_angular_acceleration_rad_s2,
            grasp_offset_m: c.grasp_offset_m.into(),
            linear_acceleration_m_s2: c.linear_acceleration_m_s2,
            angular_acceleration_rad_s2: c.angular_acceleration_rad_s2,
            step_timeout_margin_s: c.step_timeout_margin_s,
            position_tolerance_m: c.position_tolerance_m,
            angle_tolerance_rad: c.angle_tolerance_rad,
            glove_on_stop: c.glove_on_stop,
            margins: (&s.margins).into(),
            rotation: RotationSetup::of(&s.rotation, s.holding.as_ref()),
            body: s.body.as_ref().map(BodySetup::from),
        }
    }
}

impl EngineSetup {
    /// The engine's configuration (checked by the engine when it is built).
    pub fn engine_config(&self) -> EngineConfig {
        EngineConfig {
            safety: SafetyLimits {
                workspace: self.workspace.aabb(),
                keep_outs: self
                    .keep_outs
                    .iter()
                    .map(|k| KeepOut {
                        name: k.name.clone(),
                        zone: k.zone.aabb(),
                    })
                    .collect(),
                planes: self.planes.iter().map(PlaneSetup::plane).collect(),
                max_speed_m_s: self.max_speed_m_s,
                max_acceleration_m_s2: self.max_acceleration_m_s2,
                max_angular_speed_rad_s: self.max_angular_speed_rad_s,
                max_angular_acceleration_rad_s2: self.max_angular_acceleration_rad_s2,
                margins: self.margins.margins(),
                rotation: self.rotation.limits(),
                holding: self.rotation.holding(),
                body: self.body.as_ref().map(BodySetup::body),
            },
            grasp_offset_m: Vector3::from(self.grasp_offset_m),
            linear_acceleration_m_s2: self.linear_acceleration_m_s2,
            angular_acceleration_rad_s2: self.angular_acceleration_rad_s2,
            step_timeout_margin_s: self.step_timeout_margin_s,
            position_tolerance_m: self.position_tolerance_m,
            angle_tolerance_rad: self.angle_tolerance_rad,
            glove_on_stop: self.glove_on_stop,
        }
    }
}

impl ArmSetup {
    /// The UR10 twin built from `config`, at its initial joints.
    pub fn twin(config: SimArmConfig) -> Self {
        ArmSetup {
            kind: ArmKind::Sim,
            initial_tool: Transform::of_pose(&SimArm::new(config).pose()),
            initial_joints: Some(config.initial_joints),
        }
    }

    /// The initial tool pose (checked).
    pub fn initial_tool(&self) -> Result<Pose, SetupError> {
        self.initial_tool.pose("arm.initial_tool")
    }
}

impl std::fmt::Display for Setup {
    /// A few lines for `gazegrammar info`: who ran it, the rig, the devices, the workspace.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let c = &self.rig.camera.intrinsics;
        let [x, y, z] = self.rig.world_to_base.translation_m;
        let [hx, hy, hz] = self.rig.camera_to_head.translation_m;
        let (w, e) = (&self.engine.workspace, &self.engine);
        writeln!(f, "source {}, version {}", self.source, self.version)?;
        writeln!(
            f,
            "camera {}×{} fx {:.1} fy {:.1}, distortion {}, method {}",
            c.width,
            c.height,
            c.fx,
            c.fy,
            Distortion::from(self.rig.camera.distortion).name(),
            self.rig.method
        )?;
        writeln!(
            f,
            "camera→head [{hx:.3}, {hy:.3}, {hz:.3}] m, world→base [{x:.3}, {y:.3}, {z:.3}] m"
        )?;
        writeln!(
            f,
            "arm {}, glove {}; workspace {}..{} m, {} keep-outs, ≤ {} m/s",
            self.arm.kind.name(),
            self.glove.name(),
            Triple(w.min_m),
            Triple(w.max_m),
            e.keep_outs.len(),
            e.max_speed_m_s
        )
    }
}

/// Three numbers as `[x, y, z]`.
struct Triple([f64; 3]);

impl std::fmt::Display for Triple {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [x, y, z] = self.0;
        write!(f, "[{x}, {y}, {z}]")
    }
}

impl ArmKind {
    /// As written in the document: `sim`, `ur10` or `topics`.
    pub fn name(&self) -> &'static str {
        match self {
            ArmKind::Sim => "sim",
            ArmKind::Ur10 => "ur10",
            ArmKind::Topics => "topics",
        }
    }
}

impl GloveKind {
    /// As written in the document: `sim`, `topics` or `wire`.
    pub fn name(&self) -> &'static str {
        match self {
            GloveKind::Sim => "sim",
            GloveKind::Topics => "topics",
            GloveKind::Wire => "wire",
        }
    }
}
