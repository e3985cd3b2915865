//! The engine's configuration: the safety limits, the user's TCP offset, accelerations,
//! tolerances, timeouts, and what the glove does when the engine stops.

use nalgebra::Vector3;
use thiserror::Error;

use super::body::{BodyModel, FaceZone, HeadShape, UserArm};
use super::capsule::Capsule;
use super::glove::GloveStop;
use super::safety::{KeepOut, Margins, PlaneRestricts, SafetyLimits, SafetyPlane, SafetyViolation};
use super::zone::Aabb;
use crate::machine::verify::rotation::RotationLimits;
use crate::perception::frames::Point3;

/// Where [`EngineConfig::default`] seats its user's eyes, base frame, metres (the simulated
/// user of `gazegrammar demo`).
pub const SEATED_EYE_M: [f64; 3] = [0.58, 0.62, 0.42];

/// Where [`EngineConfig::default`] puts the user's palm relative to the TCP, base frame,
/// metres (12 cm below the tool flange).
pub const PALM_OFFSET_M: [f64; 3] = [0.0, 0.0, -0.12];

/// How the engine runs plans for one user on one robot.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineConfig {
    /// Workspace, keep-out zones and speed limits; enforced on every arm command.
    pub safety: SafetyLimits,
    /// The user's grasp point minus the robot TCP, base frame, metres (the paper's per-user
    /// calibration): the TCP goes to `target - grasp_offset_m` to put the hand at `target`.
    pub grasp_offset_m: Vector3<f64>,
    /// Acceleration of straight-line moves, m/s².
    pub linear_acceleration_m_s2: f64,
    /// Angular acceleration of tool rotations, rad/s².
    pub angular_acceleration_rad_s2: f64,
    /// How much longer than its nominal duration a step may run before it fails, seconds.
    pub step_timeout_margin_s: f64,
    /// How close to its target the TCP must come for a move to count as done, metres.
    pub position_tolerance_m: f64,
    /// How close to its target orientation the tool must come, radians.
    pub angle_tolerance_rad: f64,
    /// What the glove does when the engine stops (emergency stop, fault, lost glove link).
    pub glove_on_stop: GloveStop,
}

/// A configuration value that cannot be used.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ConfigError {
    /// The safety limits are invalid.
    #[error(transparent)]
    Safety(#[from] SafetyViolation),
    /// A value is not finite or not positive.
    #[error("`{0}` must be finite and positive")]
    NotPositive(&'static str),
}

impl EngineConfig {
    /// Checks every value.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.safety.validate()?;
        if !self.grasp_offset_m.iter().all(|c| c.is_finite()) {
            return Err(ConfigError::NotPositive("grasp_offset_m"));
        }
        let positive = [
            ("linear_acceleration_m_s2", self.linear_acceleration_m_s2),
            (
                "angular_acceleration_rad_s2",
                self.angular_acceleration_rad_s2,
            ),
            ("step_timeout_margin_s", self.step_timeout_margin_s),
            ("position_tolerance_m", self.position_tolerance_m),
            ("angle_tolerance_rad", self.angle_tolerance_rad),
        ];
        match positive.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
            Some((name, _)) => Err(ConfigError::NotPositive(name)),
            None => Ok(()),
        }
    }
}

impl Default for EngineConfig {
    /// The configuration `gazegrammar demo` runs, the `engine` section of the shipped
    /// `config/setup.yaml`: a workspace over the simulated table, the user's body as a
    /// keep-out box and as a body model seated at [`SEATED_EYE_M`], the table as a safety
    /// plane, the paper's speeds. A real rig measures its own workspace, body and offset.
    fn default() -> Self {
        EngineConfig {
            safety: SafetyLimits {
                workspace: Aabb::new(Point3::new(0.2, -0.6, 0.05), Point3::new(1.0, 0.6, 0.8)),
                keep_outs: vec![KeepOut {
                    name: "user's body".to_string(),
                    zone: Aabb::new(Point3::new(0.3, 0.45, -0.5), Point3::new(0.9, 1.2, 1.5)),
                }],
                // The elbow and the wrist cuff stay above the table; the plane is 5 cm below
                // its top so that the wrist (12 cm above the palm) can tilt a cup over a
                // bowl's rim.
                planes: vec![SafetyPlane {
                    name: "table".to_string(),
                    point: Point3::new(0.0, 0.0, -0.05),
                    normal: Vector3::z_axis(),
                    restricts: PlaneRestricts::ToolAndElbow,
                }],
                max_speed_m_s: 0.5,
                max_acceleration_m_s2: 2.0,
                max_angular_speed_rad_s: 1.5,
                max_angular_acceleration_rad_s2: 4.0,
                margins: Margins::DEFAULT,
                rotation: RotationLimits::DEFAULT,
                holding: None,
                body: Some(seated_body()),
            },
            grasp_offset_m: Vector3::from(PALM_OFFSET_M),
            linear_acceleration_m_s2: 1.0,
            angular_acceleration_rad_s2: 2.0,
            step_timeout_margin_s: 2.0,
            position_tolerance_m: 1e-3,
            angle_tolerance_rad: 1e-3,
            glove_on_stop: GloveStop::default(),
        }
    }
}

/// The seated user's body: the head on the tracked rigid body (the glasses' camera frame:
/// x right, y down, z forward), the torso behind the eyes at [`SEATED_EYE_M`], the right arm
/// strapped at the wrist.
fn seated_body() -> BodyModel {
    let [x, y, _] = SEATED_EYE_M;
    BodyModel {
        head: HeadShape {
            centre_m: Vector3::new(0.0, -0.005, -0.075),
            radius_m: 0.12,
            face_m: Vector3::new(0.0, 0.045, 0.0),
        },
        neck_radius_m: 0.06,
        torso: Capsule::new(
            Vector3::new(x, y + 0.12, -0.30),
            Vector3::new(x, y + 0.12, 0.22),
            0.16,
        ),
        face_zone: FaceZone {
            radius_m: 0.25,
            max_speed_m_s: 0.1,
        },
        arm: UserArm {
            shoulder: Point3::new(x - 0.18, y + 0.08, 0.20),
            upper_arm_m: 0.30,
            forearm_m: 0.27,
            elbow_flexion_rad: [0.0, 2.5],
            lean_m: 0.5,
            forearm_axis: Vector3::x_axis(),
            forearm_rotation_rad: [-1.0, 2.45],
        },
        head_pose_max_age_s: 0.1,
    }
}
