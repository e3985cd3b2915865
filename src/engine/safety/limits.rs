//! What the safety layer enforces, why it refuses, and the checks of the tool point alone
//! (workspace, keep-outs, commanded speeds).

use nalgebra::{Unit, UnitQuaternion, Vector3};

use crate::engine::arm::{AngularLimits, LinearLimits, ToolRotation};
use crate::engine::body::BodyModel;
use crate::engine::motion::Motion;
use crate::engine::pose::Pose;
use crate::engine::violation::SafetyViolation;
use crate::engine::zone::Aabb;
use crate::machine::verify::rotation::RotationLimits;
use crate::perception::frames::{Base, Point3};

/// A named box no part of the arm may come near (the user's body, the table edge).
#[derive(Clone, Debug, PartialEq)]
pub struct KeepOut {
    /// A name for messages.
    pub name: String,
    /// The zone.
    pub zone: Aabb,
}

/// Which parts of the arm a safety plane restricts (as UR's own safety planes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneRestricts {
    /// The tool (the cuff and the TCP).
    Tool,
    /// The tool and the elbow.
    ToolAndElbow,
}

/// A plane the restricted parts stay on the positive side of, by the position margin.
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyPlane {
    /// A name for messages.
    pub name: String,
    /// A point of the plane, base frame.
    pub point: Point3<Base>,
    /// The normal, pointing to the allowed side.
    pub normal: Unit<Vector3<f64>>,
    /// What it restricts.
    pub restricts: PlaneRestricts,
}

/// The margins kept beyond every limit; each wider than the UR controller's own tolerance
/// (40 mm for positions, 50 mm/s for speeds), so what our layer allows is inside what the
/// controller's safety system enforces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margins {
    /// Every part of the arm stays this far from keep-outs, safety planes and the body, m.
    pub position_m: f64,
    /// Speeds near the face stay this far below the face zone's limit, m/s.
    pub speed_m_s: f64,
}

impl Margins {
    /// UR's tolerances: planes 40 mm, speeds 50 mm/s (e-Series safety manual).
    pub const UR_TOLERANCE: Margins = Margins {
        position_m: 0.040,
        speed_m_s: 0.050,
    };
    /// The defaults: 50 mm and 60 mm/s.
    pub const DEFAULT: Margins = Margins {
        position_m: 0.050,
        speed_m_s: 0.060,
    };
}

impl Default for Margins {
    fn default() -> Self {
        Margins::DEFAULT
    }
}

/// What the safety layer enforces.
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyLimits {
    /// The TCP stays inside this box.
    pub workspace: Aabb,
    /// No part of the arm comes near these boxes (the TCP never enters them).
    pub keep_outs: Vec<KeepOut>,
    /// Planes the tool (and the elbow) stay behind.
    pub planes: Vec<SafetyPlane>,
    /// Largest commanded TCP speed, m/s; also the limit of every tool point while it turns.
    pub max_speed_m_s: f64,
    /// Largest commanded TCP acceleration, m/s².
    pub max_acceleration_m_s2: f64,
    /// Largest commanded tool angular speed, rad/s.
    pub max_angular_speed_rad_s: f64,
    /// Largest commanded tool angular acceleration, rad/s².
    pub max_angular_acceleration_rad_s2: f64,
    /// The margins kept beyond the limits.
    pub margins: Margins,
    /// The tool orientation and total wrist rotation limits, and the tool's extent.
    pub rotation: RotationLimits,
    /// The orientation in which the user holds things (tilts are measured from it); `None`
    /// is the tool's orientation when the safety layer is built (the user is strapped in
    /// holding).
    pub holding: Option<UnitQuaternion<f64>>,
    /// The user's body; `None` only where no person is attached (bench set-ups).
    pub body: Option<BodyModel>,
}

/// Largest angle between two checked poses of a tool rotation, radians (2°).
const ROTATION_CHECK_STEP_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

impl SafetyLimits {
    /// Checks the limits themselves: finite boxes and planes, positive limits, margins wider
    /// than UR's tolerances, a valid body.
    pub fn validate(&self) -> Result<(), SafetyViolation> {
        if !self.workspace.is_valid() || self.keep_outs.iter().any(|k| !k.zone.is_valid()) {
            return Err(SafetyViolation::InvalidLimits(
                "a box is not finite or has min > max",
            ));
        }
        let limits = [
            self.max_speed_m_s,
            self.max_acceleration_m_s2,
            self.max_angular_speed_rad_s,
            self.max_angular_acceleration_rad_s2,
            self.rotation.max_tilt_rad,
            self.rotation.max_wrist_rotation_rad,
            self.rotation.tool_reach_m,
        ];
        if limits.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(SafetyViolation::InvalidLimits(
                "a speed, acceleration or rotation limit is not positive",
            ));
        }
        let planes_finite = self
            .planes
            .iter()
            .all(|p| p.point.is_finite() && p.normal.iter().all(|c| c.is_finite()));
        let holding_finite = self
            .holding
            .is_none_or(|q| q.coords.iter().all(|c| c.is_finite()));
        if !planes_finite || !holding_finite {
            return Err(SafetyViolation::InvalidLimits(
                "a safety plane or the holding orientation is not finite",
            ));
        }
        let m = &self.margins;
        if !(m.position_m.is_finite()
            && m.speed_m_s.is_finite()
            && m.position_m > Margins::UR_TOLERANCE.position_m
            && m.speed_m_s > Margins::UR_TOLERANCE.speed_m_s)
        {
            return Err(SafetyViolation::InvalidLimits(
                "the margins must be wider than UR's tolerances (40 mm, 50 mm/s)",
            ));
        }
        if let Some(body) = &self.body {
            if !body.is_valid() {
                return Err(SafetyViolation::InvalidLimits(
                    "the body model has a value that is not finite or not positive",
                ));
            }
            if body.face_zone.max_speed_m_s <= m.speed_m_s {
                return Err(SafetyViolation::InvalidLimits(
                    "the face zone's speed must be above the speed margin",
                ));
            }
        }
        Ok(())
    }

    /// The holding orientation (the identity when unset; the safety layer sets it).
    pub fn holding(&self) -> UnitQuaternion<f64> {
        self.holding.unwrap_or_else(UnitQuaternion::identity)
    }

    /// The axis the wrist turns about, tool frame: the body's forearm, else the tool's x.
    pub fn wrist_axis(&self) -> Unit<Vector3<f64>> {
        self.body
            .as_ref()
            .map_or_else(Vector3::x_axis, |b| b.arm.forearm_axis)
    }

    /// The speed the face zone allows (its limit less the speed margin), m/s.
    pub fn face_speed_m_s(&self) -> Option<f64> {
        self.body
            .as_ref()
            .map(|b| b.face_zone.max_speed_m_s - self.margins.speed_m_s)
    }

    /// Checks that a point is inside the workspace and outside every keep-out zone.
    pub fn check_point(&self, p: &Point3<Base>) -> Result<(), SafetyViolation> {
        if !p.is_finite() {
            return Err(SafetyViolation::NotFinite);
        }
        if !self.workspace.contains(p) {
            return Err(SafetyViolation::OutsideWorkspace {
                x: p.x(),
                y: p.y(),
                z: p.z(),
            });
        }
        match self.keep_outs.iter().find(|k| k.zone.contains(p)) {
            Some(k) => Err(SafetyViolation::InKeepOut(k.name.clone())),
            None => Ok(()),
        }
    }

    /// Checks a straight TCP path: both ends in the workspace (a box is convex, so the path
    /// is too) and no keep-out zone crossed.
    pub fn check_segment(&self, from: &Pose, to: &Pose) -> Result<(), SafetyViolation> {
        if !from.is_finite() || !to.is_finite() {
            return Err(SafetyViolation::NotFinite);
        }
        self.check_point(&from.position)?;
        self.check_point(&to.position)?;
        match self
            .keep_outs
            .iter()
            .find(|k| k.zone.intersects_segment(&from.position, &to.position))
        {
            Some(k) => Err(SafetyViolation::InKeepOut(k.name.clone())),
            None => Ok(()),
        }
    }

    /// Checks a tool rotation from `start`: the TCP along the arc, sampled every 2°, with
    /// the straight pieces between samples.
    pub fn check_rotation(
        &self,
        start: &Pose,
        rotation: &ToolRotation,
    ) -> Result<(), SafetyViolation> {
        if !rotation.is_finite() || !start.is_finite() {
            return Err(SafetyViolation::NotFinite);
        }
        let pieces = (rotation.angle_rad.abs() / ROTATION_CHECK_STEP_RAD)
            .ceil()
            .max(1.0);
        if pieces > 10_000.0 {
            return Err(SafetyViolation::AboveLimit {
                quantity: "rotation angle (rad)",
                requested: rotation.angle_rad,
                limit: 10_000.0 * ROTATION_CHECK_STEP_RAD,
            });
        }
        let pieces = pieces as usize;
        let mut previous = *start;
        for i in 1..=pieces {
            let next = rotation.pose_at(start, i as f64 / pieces as f64);
            self.check_segment(&previous, &next)?;
            previous = next;
        }
        Ok(())
    }

    /// The tool point's path of a motion: a straight move with
    /// [`SafetyLimits::check_segment`], a turn with [`SafetyLimits::check_rotation`].
    pub fn check_tool_path(&self, motion: &Motion) -> Result<(), SafetyViolation> {
        match motion {
            Motion::Linear { from, to } => self.check_segment(from, to),
            Motion::Turn { from, rotation } => self.check_rotation(from, rotation),
        }
    }

    /// Checks a linear move's commanded speed and acceleration against the limits.
    pub fn check_linear_limits(&self, limits: &LinearLimits) -> Result<(), SafetyViolation> {
        check_limit("speed (m/s)", limits.speed_m_s, self.max_speed_m_s)?;
        check_limit(
            "acceleration (m/s²)",
            limits.acceleration_m_s2,
            self.max_acceleration_m_s2,
        )
    }

    /// Checks a rotation's commanded angular speed and acceleration against the limits, and
    /// the speed of the tool's farthest point from the pivot against the linear limit.
    pub fn check_angular_limits(
        &self,
        rotation: &ToolRotation,
        limits: &AngularLimits,
    ) -> Result<(), SafetyViolation> {
        check_limit(
            "angular speed (rad/s)",
            limits.speed_rad_s,
            self.max_angular_speed_rad_s,
        )?;
        check_limit(
            "angular acceleration (rad/s²)",
            limits.acceleration_rad_s2,
            self.max_angular_acceleration_rad_s2,
        )?;
        let speed_m_s = limits.speed_rad_s * self.tool_lever_m(rotation);
        if speed_m_s.is_nan() || speed_m_s > self.max_speed_m_s {
            return Err(SafetyViolation::ToolPointSpeed {
                speed_m_s,
                limit_m_s: self.max_speed_m_s,
            });
        }
        Ok(())
    }

    /// The largest distance of a tool point (the hand and what it holds, within
    /// `rotation.tool_reach_m` of the TCP) from the rotation's axis, metres.
    pub fn tool_lever_m(&self, rotation: &ToolRotation) -> f64 {
        rotation.pivot_m.norm() + self.rotation.tool_reach_m
    }
}

fn check_limit(quantity: &'static str, requested: f64, limit: f64) -> Result<(), SafetyViolation> {
    if !requested.is_finite() {
        return Err(SafetyViolation::NotFinite);
    }
    if requested <= 0.0 {
        return Err(SafetyViolation::NotPositive(quantity));
    }
    if requested > limit {
        return Err(SafetyViolation::AboveLimit {
            quantity,
            requested,
            limit,
        });
    }
    Ok(())
}
