//! The devices of a replay. With the recorded grammar the arm and the glove accept the
//! replayed commands and report what the recorded devices reported (fed from `/robot/state`
//! before each tick), so that a real UR10 or an arm behind ROS topics replays as it ran. For a
//! what-if the arm must react to commands the recording never saw: the UR10 twin.

use std::cell::RefCell;
use std::rc::Rc;

use crate::drivers::sim::SimArm;
use crate::engine::kinematics::Joints;
use crate::engine::{
    AngularLimits, Arm, ArmError, ArmModel, ArmStatus, Glove, GloveError, GloveStatus,
    LinearLimits, Pose, ToolRotation,
};
use crate::perception::grasp::GloveReading;

/// What a replayed device reports at its next poll, set by the replay before each tick.
#[derive(Debug)]
pub struct Feed<T>(Rc<RefCell<Option<T>>>);

impl<T> Default for Feed<T> {
    fn default() -> Self {
        Feed(Rc::default())
    }
}

impl<T> Clone for Feed<T> {
    fn clone(&self) -> Self {
        Feed(self.0.clone())
    }
}

impl<T> Feed<T> {
    /// What the next poll reports.
    pub fn set(&self, value: T) {
        *self.0.borrow_mut() = Some(value);
    }

    fn take(&self) -> Option<T> {
        self.0.borrow_mut().take()
    }
}

/// What the glove of a replay reads: the recorded status and reading.
pub type GloveFeed = Feed<(GloveStatus, GloveReading)>;

/// What the arm of a replay reports: the recorded status and tool pose.
pub type ArmFeed = Feed<(ArmStatus, Pose)>;

/// The glove of a replay: it accepts commands and reports what the recorded glove reported.
#[derive(Clone, Debug)]
pub struct ReplayGlove {
    feed: GloveFeed,
    status: GloveStatus,
    reading: GloveReading,
}

impl ReplayGlove {
    /// An open glove reading nothing, fed by `feed`.
    pub fn new(feed: GloveFeed) -> Self {
        ReplayGlove {
            feed,
            status: GloveStatus::Still,
            reading: GloveReading {
                time_s: 0.0,
                tendon_tension: 0.0,
                motor_voltage: 0.0,
                fingertip_force: [0.0; 3],
            },
        }
    }

    fn command(&mut self) -> Result<(), GloveError> {
        if let GloveStatus::Fault(f) = self.status {
            return Err(GloveError::Faulted(f));
        }
        self.status = GloveStatus::Moving;
        Ok(())
    }
}

impl Glove for ReplayGlove {
    fn close(&mut self, _now_s: f64, force: f64) -> Result<(), GloveError> {
        if !(0.0..=1.0).contains(&force) {
            return Err(GloveError::InvalidForce(force));
        }
        self.command()
    }

    fn open(&mut self, _now_s: f64) -> Result<(), GloveError> {
        self.command()
    }

    /// The recorded glove held when the engine said so; its status stays what is recorded.
    fn hold(&mut self, _now_s: f64) -> Result<(), GloveError> {
        Ok(())
    }

    fn poll(&mut self, _now_s: f64) -> Result<GloveStatus, GloveError> {
        if let Some((status, reading)) = self.feed.take() {
            self.status = status;
            self.reading = reading;
        }
        Ok(self.status)
    }

    fn reading(&self) -> GloveReading {
        self.reading
    }

    fn status(&self) -> GloveStatus {
        self.status
    }
}

/// The arm of a replay with the recorded grammar: it accepts commands (the replay compares
/// them with the recorded ones) and reports the recorded status and tool pose. Whether a motion
/// can be followed is asked of the UR10 twin (the one reachability check of every arm) with the
/// joints of a twin parked at the recorded pose (nearest the last parking).
#[derive(Clone, Debug)]
pub struct ReplayArm {
    feed: ArmFeed,
    status: ArmStatus,
    pose: Pose,
    /// The twin, and whether it is parked at `pose`.
    reach: RefCell<(SimArm, bool)>,
}

impl ReplayArm {
    /// An arm at rest at `pose`, fed by `feed`; `reach` is the twin parked there.
    pub fn new(feed: ArmFeed, reach: SimArm, pose: Pose) -> Self {
        ReplayArm {
            feed,
            status: ArmStatus::Steady,
            pose,
            reach: RefCell::new((reach, false)),
        }
    }

    fn command(&mut self) -> Result<(), ArmError> {
        match self.status {
            ArmStatus::Fault(f) => Err(ArmError::Faulted(f)),
            ArmStatus::Moving => Err(ArmError::Busy),
            ArmStatus::Steady => {
                self.status = ArmStatus::Moving;
                Ok(())
            }
        }
    }
}

impl Arm for ReplayArm {
    fn move_linear(&mut self, _: f64, _: &Pose, _: &LinearLimits) -> Result<(), ArmError> {
        self.command()
    }

    fn rotate_tool(&mut self, _: f64, _: &ToolRotation, _: &AngularLimits) -> Result<(), ArmError> {
        self.command()
    }

    fn stop(&mut self, _now_s: f64) -> Result<(), ArmError> {
        Ok(())
    }

    fn poll(&mut self, _now_s: f64) -> Result<ArmStatus, ArmError> {
        if let Some((status, pose)) = self.feed.take() {
            self.status = status;
            if pose != self.pose {
                self.pose = pose;
                self.reach.get_mut().1 = false;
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
        self.reach.borrow().0.model()
    }

    /// The joints of the twin parked at the recorded pose (a pose the kinematics cannot
    /// place keeps the last placed one).
    fn joints(&self) -> Joints {
        let mut reach = self.reach.borrow_mut();
        let (twin, parked) = &mut *reach;
        if !*parked {
            let _ = twin.park(&self.pose);
            *parked = true;
        }
        twin.joints()
    }

    fn clear_fault(&mut self, _now_s: f64) -> Result<(), ArmError> {
        if let ArmStatus::Fault(_) = self.status {
            self.status = ArmStatus::Steady;
        }
        Ok(())
    }
}

/// The arm a replay runs: the recorded one, or the twin for a what-if.
#[derive(Clone, Debug)]
pub enum ReplayedArm {
    /// Reports the recording.
    Recorded(ReplayArm),
    /// The UR10 twin, started at the recorded initial pose.
    Twin(SimArm),
}

impl ReplayedArm {
    fn arm(&self) -> &dyn Arm {
        match self {
            ReplayedArm::Recorded(a) => a,
            ReplayedArm::Twin(a) => a,
        }
    }

    fn arm_mut(&mut self) -> &mut dyn Arm {
        match self {
            ReplayedArm::Recorded(a) => a,
            ReplayedArm::Twin(a) => a,
        }
    }
}

impl Arm for ReplayedArm {
    fn move_linear(&mut self, now_s: f64, t: &Pose, l: &LinearLimits) -> Result<(), ArmError> {
        self.arm_mut().move_linear(now_s, t, l)
    }

    fn rotate_tool(
        &mut self,
        now_s: f64,
        r: &ToolRotation,
        l: &AngularLimits,
    ) -> Result<(), ArmError> {
        self.arm_mut().rotate_tool(now_s, r, l)
    }

    fn stop(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.arm_mut().stop(now_s)
    }

    fn poll(&mut self, now_s: f64) -> Result<ArmStatus, ArmError> {
        self.arm_mut().poll(now_s)
    }

    fn pose(&self) -> Pose {
        self.arm().pose()
    }

    fn status(&self) -> ArmStatus {
        self.arm().status()
    }

    fn model(&self) -> ArmModel {
        self.arm().model()
    }

    fn joints(&self) -> Joints {
        self.arm().joints()
    }

    fn clear_fault(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.arm_mut().clear_fault(now_s)
    }
}
