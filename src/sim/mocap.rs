//! The simulated motion capture: the head's rigid body at 120 Hz with sub-millimetre noise,
//! stamped late by the budget's head-pose lag (the pose stamped `t` is the head at
//! `t − lag`).

use nalgebra::{UnitQuaternion, Vector3};
use rand_pcg::Pcg64;

use super::budget::GazeBudget;
use super::noise::gaussian;
use super::rig::SimHead;
use crate::perception::head_pose::PoseSample;

/// Frame rate, hertz.
pub const RATE_HZ: f64 = 120.0;

/// The tracker.
#[derive(Clone, Debug)]
pub struct SimMocap {
    budget: GazeBudget,
    rng: Pcg64,
}

impl SimMocap {
    /// A tracker with its own noise stream.
    pub fn new(budget: GazeBudget, rng: Pcg64) -> Self {
        SimMocap { budget, rng }
    }

    /// The head pose stamped `time_s`.
    pub fn sample(&mut self, time_s: f64, head: &SimHead) -> PoseSample {
        let truth = head.head_to_world(time_s - self.budget.head_pose_lag_s);
        let (sp, sr) = (self.budget.mocap_position_m, self.budget.mocap_rotation_rad);
        let mut g = |sd| gaussian(&mut self.rng, sd);
        let position = truth.translation() + Vector3::new(g(sp), g(sp), g(sp));
        let wobble = UnitQuaternion::from_scaled_axis(Vector3::new(g(sr), g(sr), g(sr)));
        PoseSample {
            time_s,
            position_m: position,
            orientation: (truth.rotation() * wobble).into_inner(),
            tracked: true,
        }
    }
}
