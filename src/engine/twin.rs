//! The kinematic twin of a UR arm: its geometry, joint limits and TCP, and the one
//! reachability check every arm uses (the simulator, the UR10 driver, the arm behind topics,
//! the replay's arm): from a given start pose, solved nearest the arm's joints, the path of
//! the motion is followed point by point for reach, joint limits, singularities and joint
//! speeds.

use nalgebra::Isometry3;

use super::arm::{ArmError, Unreachable};
use super::kinematics::{JointLimits, Joints, UR10, UR10_LIMITS, UrGeometry};
use super::motion::Motion;
use super::pose::Pose;

/// Largest joint change between two checked points of a path, radians; a larger jump means the
/// path passes a singularity or changes configuration.
const MAX_JOINT_STEP_RAD: f64 = 0.1;

/// Path length between checked points: 5 mm or 1°.
const CHECK_STEP_M: f64 = 0.005;
const CHECK_STEP_RAD: f64 = std::f64::consts::PI / 180.0;

/// Most checked points per path.
const MAX_CHECKS: usize = 4000;

/// A UR arm as kinematics: link geometry, joint limits and the TCP in the flange frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmModel {
    /// Link geometry.
    pub geometry: UrGeometry,
    /// Joint position and speed limits.
    pub limits: JointLimits,
    /// The TCP in the flange frame.
    pub tcp: Isometry3<f64>,
}

impl ArmModel {
    /// A UR10 with the TCP at `tcp` in the flange frame.
    pub fn ur10(tcp: Isometry3<f64>) -> Self {
        ArmModel {
            geometry: UR10,
            limits: UR10_LIMITS,
            tcp,
        }
    }

    /// The TCP pose for joint angles.
    pub fn tcp_pose(&self, joints: &Joints) -> Pose {
        Pose::from_nalgebra(&(self.geometry.forward(joints) * self.tcp))
    }

    /// The IK solution for a TCP pose nearest `near`, within the joint limits: the solution
    /// on `near`'s branch when no joint turns more than [`MAX_JOINT_STEP_RAD`] to it (a
    /// continuous step), else the one of all eight that the joints reach soonest.
    pub fn solve_near(&self, pose: &Pose, near: &Joints) -> Result<Joints, Unreachable> {
        let flange = pose.to_nalgebra() * self.tcp.inverse();
        let step = self
            .geometry
            .inverse_on_branch(&flange, near)
            .and_then(|q| self.limits.unwrap_near(&q, near))
            .filter(|q| (0..6).all(|j| (q[j] - near[j]).abs() <= MAX_JOINT_STEP_RAD));
        if let Some(q) = step {
            return Ok(q);
        }
        let solutions = self.geometry.inverse(&flange)?;
        self.limits.nearest(&solutions, near)
    }

    /// The reachability check: `motion` from its start pose, whose joints are the solution
    /// nearest `near` (the arm's joints now). Returns the joints at the end.
    pub fn check(&self, near: &Joints, motion: &Motion) -> Result<Joints, ArmError> {
        if !motion.is_finite() {
            return Err(ArmError::InvalidCommand("pose is not finite"));
        }
        let start = self
            .solve_near(&motion.start(), near)
            .map_err(ArmError::Unreachable)?;
        self.trace(&start, motion, None)
            .map_err(ArmError::Unreachable)
    }

    /// Follows `motion` from the joints `start`: every checked point has an IK solution within
    /// the joint limits, the joints move continuously, and (when the path speed is known, in
    /// path fractions per second) no joint exceeds its speed limit. Returns the end joints.
    pub fn trace(
        &self,
        start: &Joints,
        motion: &Motion,
        max_u_speed: Option<f64>,
    ) -> Result<Joints, Unreachable> {
        let (length, angle) = motion.extent();
        let pieces = ((length / CHECK_STEP_M).max(angle / CHECK_STEP_RAD).ceil() as usize)
            .clamp(1, MAX_CHECKS);
        // The end first, so a target out of reach is reported as such.
        self.solve_near(&motion.pose_at(1.0), start)?;
        let mut joints = *start;
        for i in 1..=pieces {
            let u = i as f64 / pieces as f64;
            let next = self.solve_near(&motion.pose_at(u), &joints)?;
            let step = (0..6)
                .map(|j| (next[j] - joints[j]).abs())
                .fold(0.0, f64::max);
            if step > MAX_JOINT_STEP_RAD.max(2.0 * (length + angle) / pieces as f64) {
                return Err(Unreachable::PathSingular);
            }
            if let Some(u_speed) = max_u_speed {
                let du = 1.0 / pieces as f64;
                let too_fast = (0..6).any(|j| {
                    (next[j] - joints[j]).abs() / du * u_speed > self.limits.max_speed_rad_s[j]
                });
                if too_fast {
                    return Err(Unreachable::JointSpeed);
                }
            }
            joints = next;
        }
        Ok(joints)
    }
}
