//! The safety layer: an [`Arm`] that wraps any [`Arm`] and refuses every command that would
//! take the tool outside the workspace, into a keep-out zone, faster than the limits allow,
//! or to a pose that is not finite. It knows nothing of grammars or actions, so a wrong
//! grammar or action file still cannot drive the arm outside. A refused command never reaches
//! the wrapped driver.

use thiserror::Error;

use super::arm::{AngularLimits, Arm, ArmError, ArmStatus, LinearLimits, ToolRotation};
use super::pose::Pose;
use super::zone::Aabb;
use crate::perception::frames::{Base, Point3};

/// A named box the tool must never enter (the user's body, the table edge).
#[derive(Clone, Debug, PartialEq)]
pub struct KeepOut {
    /// A name for messages.
    pub name: String,
    /// The zone.
    pub zone: Aabb,
}

/// What the safety layer enforces.
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyLimits {
    /// The TCP stays inside this box.
    pub workspace: Aabb,
    /// The TCP never enters these boxes, nor does a straight path cross them.
    pub keep_outs: Vec<KeepOut>,
    /// Largest commanded TCP speed, m/s.
    pub max_speed_m_s: f64,
    /// Largest commanded TCP acceleration, m/s².
    pub max_acceleration_m_s2: f64,
    /// Largest commanded tool angular speed, rad/s.
    pub max_angular_speed_rad_s: f64,
    /// Largest commanded tool angular acceleration, rad/s².
    pub max_angular_acceleration_rad_s2: f64,
}

/// Why the safety layer refused a command.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SafetyViolation {
    /// A pose, axis, angle or limit is NaN or infinite.
    #[error("a pose or limit is not finite")]
    NotFinite,
    /// The safety limits themselves are invalid (a box with min > max, a limit <= 0).
    #[error("the safety limits are invalid: {0}")]
    InvalidLimits(&'static str),
    /// A point of the motion lies outside the workspace box.
    #[error("({x:.3}, {y:.3}, {z:.3}) m is outside the workspace")]
    OutsideWorkspace {
        /// Base-frame x, metres.
        x: f64,
        /// Base-frame y, metres.
        y: f64,
        /// Base-frame z, metres.
        z: f64,
    },
    /// The motion enters a keep-out zone.
    #[error("the motion enters the keep-out zone `{0}`")]
    InKeepOut(String),
    /// A commanded speed or acceleration is not positive.
    #[error("commanded {0} is not positive")]
    NotPositive(&'static str),
    /// A commanded speed or acceleration is above the limit.
    #[error("commanded {quantity} {requested} exceeds the limit {limit}")]
    AboveLimit {
        /// Which quantity (with its unit).
        quantity: &'static str,
        /// What was asked.
        requested: f64,
        /// The limit.
        limit: f64,
    },
}

/// Largest angle between two checked poses of a tool rotation, radians (2°).
const ROTATION_CHECK_STEP_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

impl SafetyLimits {
    /// Checks the limits themselves.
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
        ];
        if limits.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(SafetyViolation::InvalidLimits(
                "a speed or acceleration limit is not positive",
            ));
        }
        Ok(())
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

    /// Checks a linear move's commanded speed and acceleration against the limits.
    pub fn check_linear_limits(&self, limits: &LinearLimits) -> Result<(), SafetyViolation> {
        check_limit("speed (m/s)", limits.speed_m_s, self.max_speed_m_s)?;
        check_limit(
            "acceleration (m/s²)",
            limits.acceleration_m_s2,
            self.max_acceleration_m_s2,
        )
    }

    /// Checks a rotation's commanded angular speed and acceleration against the limits.
    pub fn check_angular_limits(&self, limits: &AngularLimits) -> Result<(), SafetyViolation> {
        check_limit(
            "angular speed (rad/s)",
            limits.speed_rad_s,
            self.max_angular_speed_rad_s,
        )?;
        check_limit(
            "angular acceleration (rad/s²)",
            limits.acceleration_rad_s2,
            self.max_angular_acceleration_rad_s2,
        )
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

/// An [`Arm`] that passes only safe commands to the arm it wraps, and stops the wrapped arm
/// when it reports a pose outside the limits.
#[derive(Debug)]
pub struct SafeArm<A> {
    inner: A,
    limits: SafetyLimits,
}

impl<A: Arm> SafeArm<A> {
    /// Wraps `inner`; fails when the limits are invalid.
    pub fn new(inner: A, limits: SafetyLimits) -> Result<Self, SafetyViolation> {
        limits.validate()?;
        Ok(SafeArm { inner, limits })
    }

    /// The limits enforced.
    pub fn limits(&self) -> &SafetyLimits {
        &self.limits
    }

    /// The wrapped arm, read-only (commands must go through the wrapper).
    pub fn inner(&self) -> &A {
        &self.inner
    }

    /// Unwraps the arm.
    pub fn into_inner(self) -> A {
        self.inner
    }
}

impl<A: Arm> Arm for SafeArm<A> {
    fn move_linear(
        &mut self,
        now_s: f64,
        target: &Pose,
        limits: &LinearLimits,
    ) -> Result<(), ArmError> {
        self.limits.check_linear_limits(limits)?;
        self.limits.check_segment(&self.inner.pose(), target)?;
        self.inner.move_linear(now_s, target, limits)
    }

    fn rotate_tool(
        &mut self,
        now_s: f64,
        rotation: &ToolRotation,
        limits: &AngularLimits,
    ) -> Result<(), ArmError> {
        self.limits.check_angular_limits(limits)?;
        self.limits.check_rotation(&self.inner.pose(), rotation)?;
        self.inner.rotate_tool(now_s, rotation, limits)
    }

    fn stop(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.inner.stop(now_s)
    }

    fn poll(&mut self, now_s: f64) -> Result<ArmStatus, ArmError> {
        let status = self.inner.poll(now_s)?;
        let pose = self.inner.pose();
        let outside = if pose.is_finite() {
            self.limits.check_point(&pose.position)
        } else {
            Err(SafetyViolation::NotFinite)
        };
        if let (Err(violation), ArmStatus::Moving) = (outside, status) {
            self.inner.stop(now_s)?;
            return Err(violation.into());
        }
        Ok(status)
    }

    fn pose(&self) -> Pose {
        self.inner.pose()
    }

    fn status(&self) -> ArmStatus {
        self.inner.status()
    }

    fn check_reachable(&self, target: &Pose) -> Result<(), ArmError> {
        self.limits.check_segment(&self.inner.pose(), target)?;
        self.inner.check_reachable(target)
    }

    fn check_reachable_from(&self, from: &Pose, to: &Pose) -> Result<(), ArmError> {
        self.limits.check_segment(from, to)?;
        self.inner.check_reachable_from(from, to)
    }

    fn clear_fault(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.inner.clear_fault(now_s)
    }
}
