//! The safety layer: an [`Arm`] that wraps any [`Arm`] and refuses every command that would
//! take the tool outside the workspace or into a keep-out zone, bring any link of the arm near
//! a keep-out, across a safety plane or near the user's body (head from the tracked head pose,
//! neck, torso), bend the strapped arm past its range of motion, tilt or wind the tool past its
//! rotation limits, move faster than the limits allow (every tool point while it turns, every
//! part near the face), go to a pose that is not finite, or start while the head pose is stale.
//! It knows nothing of grammars or actions, so a wrong grammar or action file still cannot
//! drive the arm outside. A refused command never reaches the wrapped driver.

mod limits;
mod whole_arm;

pub use super::violation::SafetyViolation;
pub use limits::{KeepOut, Margins, PlaneRestricts, SafetyLimits, SafetyPlane};
pub use whole_arm::{ArmState, Pace, PathCheck, Sample};

use super::arm::{AngularLimits, Arm, ArmError, ArmStatus, LinearLimits, ToolRotation};
use super::body::{HeadPose, PlacedBody, twist_rad};
use super::kinematics::{Joints, wrap};
use super::links::Link;
use super::motion::Motion;
use super::pose::Pose;
use super::twin::ArmModel;

/// An [`Arm`] that passes only safe commands to the arm it wraps, and stops the wrapped arm
/// when it reports a pose outside the limits.
#[derive(Debug)]
pub struct SafeArm<A> {
    inner: A,
    limits: SafetyLimits,
    /// The newest head pose.
    head: Option<HeadPose>,
    /// The wrist's unwrapped rotation at the last poll, and the pose it was measured at.
    wrist: (f64, Pose),
    /// The pace of the motion commanded last.
    pace: Option<Pace>,
    /// The wrapped arm's kinematic twin.
    model: ArmModel,
}

impl<A: Arm> SafeArm<A> {
    /// Wraps `inner`; fails when the limits are invalid.
    pub fn new(inner: A, mut limits: SafetyLimits) -> Result<Self, SafetyViolation> {
        limits.validate()?;
        let pose = inner.pose();
        limits.holding.get_or_insert(pose.rotation);
        let model = inner.model();
        let wrist = twist_rad(&limits.wrist_axis(), &limits.holding(), &pose.rotation);
        Ok(SafeArm {
            inner,
            limits,
            head: None,
            wrist: (wrist, pose),
            pace: None,
            model,
        })
    }

    /// A new head pose (base frame); an older one than the newest is ignored.
    pub fn set_head_pose(&mut self, head: HeadPose) {
        if self.head.is_none_or(|h| head.time_s >= h.time_s) {
            self.head = Some(head);
        }
    }

    /// The newest head pose.
    pub fn head_pose(&self) -> Option<&HeadPose> {
        self.head.as_ref()
    }

    /// Where the arm is now: its joints and the wrist's unwrapped rotation.
    pub fn state(&self) -> ArmState {
        ArmState {
            joints: self.inner.joints(),
            wrist_rad: self.wrist.0,
        }
    }

    /// The body at the newest head pose, refused when there is none or it is older than the
    /// body model allows at `now_s` (`None` without a body model).
    pub fn body_at(&self, now_s: f64) -> Result<Option<PlacedBody>, SafetyViolation> {
        let Some(body) = &self.limits.body else {
            return Ok(None);
        };
        let head = self.head.ok_or(SafetyViolation::NoHeadPose)?;
        let age_s = now_s - head.time_s;
        if age_s.is_nan() || age_s > body.head_pose_max_age_s {
            return Err(SafetyViolation::HeadPoseStale {
                age_s,
                max_age_s: body.head_pose_max_age_s,
            });
        }
        Ok(Some(body.place(&head.pose)))
    }

    /// Checks one motion of a plan from `at` (where the arm will be) at `pace`, at time
    /// `now_s`: the tool's path, the commanded speeds, the arm's reach (the one reachability
    /// check, from the motion's start), then the whole arm along the path. Returns where the
    /// arm ends.
    pub fn check_planned(
        &self,
        now_s: f64,
        at: &ArmState,
        motion: &Motion,
        pace: &Pace,
    ) -> Result<ArmState, ArmError> {
        self.path_check(None).check_orientations(at, motion)?;
        self.limits.check_tool_path(motion)?;
        match (pace, motion) {
            (Pace::Linear(l), _) => self.limits.check_linear_limits(l)?,
            (Pace::Turn(a), Motion::Turn { rotation, .. }) => {
                self.limits.check_angular_limits(rotation, a)?
            }
            (Pace::Turn(_), Motion::Linear { .. }) => {
                return Err(ArmError::InvalidCommand(
                    "a turn's pace for a straight move",
                ));
            }
        }
        self.inner.check_reachable(motion)?;
        let body = self.body_at(now_s)?;
        self.path_check(body.as_ref())
            .check(&self.placed(at, motion)?, motion, Some(pace))
    }

    /// The whole-arm samples of `motion` from `at` with the body at `now_s` (for slowing a
    /// plan near the face), and that body.
    pub fn samples(
        &self,
        now_s: f64,
        at: &ArmState,
        motion: &Motion,
    ) -> Result<(Vec<Sample>, Option<PlacedBody>), ArmError> {
        let body = self.body_at(now_s)?;
        let samples = self
            .path_check(body.as_ref())
            .samples(&self.placed(at, motion)?, motion)?;
        Ok((samples, body))
    }

    /// The whole-arm check with `body`.
    pub fn path_check<'a>(&'a self, body: Option<&'a PlacedBody>) -> PathCheck<'a> {
        PathCheck {
            limits: &self.limits,
            model: &self.model,
            body,
        }
    }

    /// The arm at the start of `motion`: its joints solved nearest `at`'s.
    fn placed(&self, at: &ArmState, motion: &Motion) -> Result<ArmState, ArmError> {
        let joints = self
            .inner
            .model()
            .solve_near(&motion.start(), &at.joints)
            .map_err(ArmError::Unreachable)?;
        Ok(ArmState { joints, ..*at })
    }

    /// The wrist's rotation at the inner arm's pose, unwrapped from the last poll's.
    fn track_wrist(&mut self) {
        let pose = self.inner.pose();
        if !pose.is_finite() {
            return;
        }
        let (wrist, last) = self.wrist;
        let axis = self.limits.wrist_axis();
        let turned = twist_rad(&axis, &self.limits.holding(), &pose.rotation)
            - twist_rad(&axis, &self.limits.holding(), &last.rotation);
        self.wrist = (wrist + wrap(turned), pose);
    }

    /// What must stop a motion now: the tool outside, the head pose stale, a link too near
    /// the body, a keep-out or a plane (at half the margin: planned motions keep the whole
    /// margin, so only a body or a device that moved trips this), or a fast tool near the
    /// face.
    fn check_now(&self, now_s: f64) -> Result<(), SafetyViolation> {
        let pose = self.inner.pose();
        if !pose.is_finite() {
            return Err(SafetyViolation::NotFinite);
        }
        self.limits.check_point(&pose.position)?;
        let body = self.body_at(now_s)?;
        let check = self.path_check(body.as_ref());
        check.check_here(&self.state())?;
        if let (Some(pace), Some(limit), Some(body)) =
            (&self.pace, self.limits.face_speed_m_s(), &body)
        {
            let speed_m_s = match pace {
                Pace::Linear(l) => l.speed_m_s,
                Pace::Turn(a) => a.speed_rad_s * self.limits.rotation.tool_reach_m,
            };
            let zone = self
                .limits
                .body
                .as_ref()
                .map_or(0.0, |b| b.face_zone.radius_m);
            if (pose.position.coords - body.face).norm() <= zone && speed_m_s > limit + 1e-9 {
                return Err(SafetyViolation::FaceZoneSpeed {
                    link: Link::Cuff.name(),
                    speed_m_s,
                    limit_m_s: limit,
                });
            }
        }
        Ok(())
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
        let motion = Motion::Linear {
            from: self.inner.pose(),
            to: *target,
        };
        let pace = Pace::Linear(*limits);
        self.check_planned(now_s, &self.state(), &motion, &pace)?;
        self.inner.move_linear(now_s, target, limits)?;
        self.pace = Some(pace);
        Ok(())
    }

    fn rotate_tool(
        &mut self,
        now_s: f64,
        rotation: &ToolRotation,
        limits: &AngularLimits,
    ) -> Result<(), ArmError> {
        let motion = Motion::Turn {
            from: self.inner.pose(),
            rotation: *rotation,
        };
        let pace = Pace::Turn(*limits);
        self.check_planned(now_s, &self.state(), &motion, &pace)?;
        self.inner.rotate_tool(now_s, rotation, limits)?;
        self.pace = Some(pace);
        Ok(())
    }

    fn stop(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.inner.stop(now_s)
    }

    fn poll(&mut self, now_s: f64) -> Result<ArmStatus, ArmError> {
        let status = self.inner.poll(now_s)?;
        self.track_wrist();
        if status != ArmStatus::Moving {
            self.pace = None;
            return Ok(status);
        }
        if let Err(violation) = self.check_now(now_s) {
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

    fn model(&self) -> ArmModel {
        self.model
    }

    fn joints(&self) -> Joints {
        self.inner.joints()
    }

    /// The reach, the tool's path and the whole arm along it, with the newest head pose
    /// whatever its age (a command at a time checks the age too).
    fn check_reachable(&self, motion: &Motion) -> Result<(), ArmError> {
        self.limits.check_tool_path(motion)?;
        self.inner.check_reachable(motion)?;
        let body = self
            .limits
            .body
            .as_ref()
            .zip(self.head.as_ref())
            .map(|(b, h)| b.place(&h.pose));
        if self.limits.body.is_some() && body.is_none() {
            return Err(SafetyViolation::NoHeadPose.into());
        }
        let at = self.placed(&self.state(), motion)?;
        self.path_check(body.as_ref()).check(&at, motion, None)?;
        Ok(())
    }

    fn clear_fault(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.inner.clear_fault(now_s)
    }
}
