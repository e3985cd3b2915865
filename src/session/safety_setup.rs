//! The set-up's safety sections besides the workspace and keep-outs: safety planes, margins,
//! rotation limits and the user's body. Every section has defaults, so set-ups written before
//! them (recordings, node files) read as they ran: no planes, the default margins and
//! rotation limits, the holding orientation taken from the tool at start, no body model.

use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::engine::capsule::Capsule;
use crate::engine::{
    BodyModel, FaceZone, HeadShape, Margins, PlaneRestricts, SafetyPlane, UserArm,
};
use crate::machine::verify::rotation::RotationLimits;
use crate::perception::frames::Point3;

/// A safety plane: the restricted parts stay on the side the normal points to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSetup {
    /// Its name.
    pub name: String,
    /// A point of the plane, base frame, metres.
    pub point_m: [f64; 3],
    /// The normal toward the allowed side (normalised when read).
    pub normal: [f64; 3],
    /// `tool` or `tool_and_elbow`.
    pub restricts: RestrictsSetup,
}

/// What a plane restricts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RestrictsSetup {
    /// The tool.
    Tool,
    /// The tool and the elbow.
    ToolAndElbow,
}

/// The margins (see [`Margins`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarginsSetup {
    /// Position margin, metres (more than UR's 0.04).
    pub position_m: f64,
    /// Speed margin, m/s (more than UR's 0.05).
    pub speed_m_s: f64,
}

impl Default for MarginsSetup {
    fn default() -> Self {
        MarginsSetup {
            position_m: Margins::DEFAULT.position_m,
            speed_m_s: Margins::DEFAULT.speed_m_s,
        }
    }
}

/// The rotation limits (see [`RotationLimits`]) and the holding orientation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotationSetup {
    /// Tool orientation limit, radians.
    pub max_tilt_rad: f64,
    /// Total wrist rotation limit, radians.
    pub max_wrist_rotation_rad: f64,
    /// The hand and a held object lie within this distance of the TCP, metres.
    pub tool_reach_m: f64,
    /// The holding orientation `[x, y, z, w]`; absent: the tool's orientation at start.
    #[serde(default)]
    pub holding_xyzw: Option<[f64; 4]>,
}

impl Default for RotationSetup {
    fn default() -> Self {
        let d = RotationLimits::DEFAULT;
        RotationSetup {
            max_tilt_rad: d.max_tilt_rad,
            max_wrist_rotation_rad: d.max_wrist_rotation_rad,
            tool_reach_m: d.tool_reach_m,
            holding_xyzw: None,
        }
    }
}

/// The user's body (see [`BodyModel`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySetup {
    /// The head ball's centre in the tracked head's frame, metres.
    pub head_centre_m: [f64; 3],
    /// The head ball's radius, metres.
    pub head_radius_m: f64,
    /// The face (mouth) in the head's frame, metres.
    pub face_m: [f64; 3],
    /// The neck's radius, metres.
    pub neck_radius_m: f64,
    /// The torso's axis from its bottom to its top, base frame, metres.
    pub torso_m: [[f64; 3]; 2],
    /// The torso's radius, metres.
    pub torso_radius_m: f64,
    /// The slow zone's radius around the face, metres.
    #[serde(default = "face_zone_radius")]
    pub face_zone_radius_m: f64,
    /// The slow zone's speed, m/s.
    #[serde(default = "face_zone_speed")]
    pub face_zone_speed_m_s: f64,
    /// The strapped arm's shoulder, base frame, metres.
    pub shoulder_m: [f64; 3],
    /// Shoulder to elbow, metres.
    pub upper_arm_m: f64,
    /// Elbow to the strapped wrist, metres.
    pub forearm_m: f64,
    /// The elbow's flexion range, radians.
    pub elbow_flexion_rad: [f64; 2],
    /// How far the trunk may lean after the hand, metres.
    pub lean_m: f64,
    /// The forearm's axis in the tool frame.
    pub forearm_axis: [f64; 3],
    /// The forearm's rotation range from the holding orientation, radians.
    pub forearm_rotation_rad: [f64; 2],
    /// The oldest head pose the arm moves with, seconds.
    pub head_pose_max_age_s: f64,
}

fn face_zone_radius() -> f64 {
    0.25
}

fn face_zone_speed() -> f64 {
    0.1
}

impl From<&SafetyPlane> for PlaneSetup {
    fn from(p: &SafetyPlane) -> Self {
        PlaneSetup {
            name: p.name.clone(),
            point_m: p.point.coords.into(),
            normal: p.normal.into_inner().into(),
            restricts: match p.restricts {
                PlaneRestricts::Tool => RestrictsSetup::Tool,
                PlaneRestricts::ToolAndElbow => RestrictsSetup::ToolAndElbow,
            },
        }
    }
}

impl PlaneSetup {
    /// The plane (a zero normal becomes one that is not finite, which the limits refuse).
    pub fn plane(&self) -> SafetyPlane {
        SafetyPlane {
            name: self.name.clone(),
            point: Point3::from_vector(Vector3::from(self.point_m)),
            normal: unit(self.normal),
            restricts: match self.restricts {
                RestrictsSetup::Tool => PlaneRestricts::Tool,
                RestrictsSetup::ToolAndElbow => PlaneRestricts::ToolAndElbow,
            },
        }
    }
}

/// `v` normalised; a zero or non-finite `v` gives a direction that is not finite (refused by
/// the limits' validation, so the set-up's error names the value).
fn unit(v: [f64; 3]) -> Unit<Vector3<f64>> {
    let v = Vector3::from(v);
    match Unit::try_new(v, 1e-9) {
        Some(u) if v.iter().all(|c| c.is_finite()) => u,
        _ => Unit::new_unchecked(Vector3::repeat(f64::NAN)),
    }
}

impl From<&Margins> for MarginsSetup {
    fn from(m: &Margins) -> Self {
        MarginsSetup {
            position_m: m.position_m,
            speed_m_s: m.speed_m_s,
        }
    }
}

impl MarginsSetup {
    /// The margins.
    pub fn margins(&self) -> Margins {
        Margins {
            position_m: self.position_m,
            speed_m_s: self.speed_m_s,
        }
    }
}

impl RotationSetup {
    /// The section of `limits` and `holding`.
    pub fn of(limits: &RotationLimits, holding: Option<&UnitQuaternion<f64>>) -> Self {
        RotationSetup {
            max_tilt_rad: limits.max_tilt_rad,
            max_wrist_rotation_rad: limits.max_wrist_rotation_rad,
            tool_reach_m: limits.tool_reach_m,
            holding_xyzw: holding.map(|q| [q.i, q.j, q.k, q.w]),
        }
    }

    /// The limits.
    pub fn limits(&self) -> RotationLimits {
        RotationLimits {
            max_tilt_rad: self.max_tilt_rad,
            max_wrist_rotation_rad: self.max_wrist_rotation_rad,
            tool_reach_m: self.tool_reach_m,
        }
    }

    /// The holding orientation (normalised; a zero quaternion is refused by the limits'
    /// validation as not finite).
    pub fn holding(&self) -> Option<UnitQuaternion<f64>> {
        self.holding_xyzw.map(|[x, y, z, w]| {
            let q = Quaternion::new(w, x, y, z);
            if q.norm() > 1e-9 {
                UnitQuaternion::from_quaternion(q)
            } else {
                UnitQuaternion::new_unchecked(Quaternion::new(f64::NAN, 0.0, 0.0, 0.0))
            }
        })
    }
}

impl From<&BodyModel> for BodySetup {
    fn from(b: &BodyModel) -> Self {
        let a = &b.arm;
        BodySetup {
            head_centre_m: b.head.centre_m.into(),
            head_radius_m: b.head.radius_m,
            face_m: b.head.face_m.into(),
            neck_radius_m: b.neck_radius_m,
            torso_m: [b.torso.a.into(), b.torso.b.into()],
            torso_radius_m: b.torso.radius_m,
            face_zone_radius_m: b.face_zone.radius_m,
            face_zone_speed_m_s: b.face_zone.max_speed_m_s,
            shoulder_m: a.shoulder.coords.into(),
            upper_arm_m: a.upper_arm_m,
            forearm_m: a.forearm_m,
            elbow_flexion_rad: a.elbow_flexion_rad,
            lean_m: a.lean_m,
            forearm_axis: a.forearm_axis.into_inner().into(),
            forearm_rotation_rad: a.forearm_rotation_rad,
            head_pose_max_age_s: b.head_pose_max_age_s,
        }
    }
}

impl BodySetup {
    /// The body model (a zero forearm axis is refused by the limits' validation).
    pub fn body(&self) -> BodyModel {
        BodyModel {
            head: HeadShape {
                centre_m: Vector3::from(self.head_centre_m),
                radius_m: self.head_radius_m,
                face_m: Vector3::from(self.face_m),
            },
            neck_radius_m: self.neck_radius_m,
            torso: Capsule::new(
                Vector3::from(self.torso_m[0]),
                Vector3::from(self.torso_m[1]),
                self.torso_radius_m,
            ),
            face_zone: FaceZone {
                radius_m: self.face_zone_radius_m,
                max_speed_m_s: self.face_zone_speed_m_s,
            },
            arm: UserArm {
                shoulder: Point3::from_vector(Vector3::from(self.shoulder_m)),
                upper_arm_m: self.upper_arm_m,
                forearm_m: self.forearm_m,
                elbow_flexion_rad: self.elbow_flexion_rad,
                lean_m: self.lean_m,
                forearm_axis: unit(self.forearm_axis),
                forearm_rotation_rad: self.forearm_rotation_rad,
            },
            head_pose_max_age_s: self.head_pose_max_age_s,
        }
    }
}

#[cfg(all(test, feature = "sim"))]
mod tests {
    use crate::session::Setup;

    #[test]
    fn the_sim_set_up_round_trips_with_its_safety_sections() {
        let setup = crate::sim::world::setup();
        assert!(setup.engine.body.is_some() && !setup.engine.planes.is_empty());
        let back = Setup::from_yaml(&setup.to_yaml()).unwrap();
        assert_eq!(back, setup);
        assert_eq!(back.engine.engine_config(), setup.engine.engine_config());
    }

    #[test]
    fn a_set_up_written_before_the_safety_sections_reads_with_their_defaults() {
        let mut old = crate::sim::world::setup();
        old.engine.planes.clear();
        old.engine.body = None;
        let text = old.to_yaml();
        let text: String = text
            .lines()
            .scan(false, |skipping, line| {
                // Drop the `margins:` and `rotation:` blocks (the older layout lacks them).
                if line.starts_with("  margins:") || line.starts_with("  rotation:") {
                    *skipping = true;
                    return Some(None);
                }
                if *skipping && line.starts_with("    ") {
                    return Some(None);
                }
                *skipping = false;
                Some(Some(line))
            })
            .flatten()
            .filter(|l| !l.starts_with("  planes:") && !l.starts_with("  body:"))
            .map(|l| format!("{l}\n"))
            .collect();
        assert!(
            !text.contains("margins") && !text.contains("max_tilt_rad"),
            "{text}"
        );
        let read = Setup::from_yaml(&text).unwrap();
        let safety = read.engine.engine_config().safety;
        assert_eq!(safety.margins, crate::engine::Margins::DEFAULT);
        assert_eq!(
            safety.rotation,
            crate::machine::verify::rotation::RotationLimits::DEFAULT
        );
        assert_eq!(safety.holding, None);
        assert_eq!(safety.body, None);
        assert!(safety.planes.is_empty());
    }
}
