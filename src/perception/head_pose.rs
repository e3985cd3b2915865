//! Head pose from motion capture, interpolated to each gaze sample's time: translation
//! linearly, rotation by slerp. A sample time past the newest pose by more than the age
//! limit, a gap in tracking around it, or a bad quaternion gives a typed error, never a pose.

use std::collections::VecDeque;

use nalgebra::{Quaternion, UnitQuaternion, Vector3 as NVector3};
use thiserror::Error;

use super::frames::{Head, Isometry, World};

/// One motion-capture report of the head's rigid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseSample {
    /// Capture time, seconds on the session clock.
    pub time_s: f64,
    /// The rigid body's position in the world, metres.
    pub position_m: NVector3<f64>,
    /// Its orientation as reported (x, y, z, w); must be a unit quaternion.
    pub orientation: Quaternion<f64>,
    /// False when the tracker lost the body in this frame.
    pub tracked: bool,
}

/// Limits for [`HeadTrack`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseLimits {
    /// A gaze sample may be at most this much newer than the newest pose, seconds.
    pub max_age_s: f64,
    /// Two poses further apart than this are a tracking gap: no interpolation across it.
    pub max_gap_s: f64,
    /// Accepted deviation of a quaternion's norm from 1 (it is then normalised).
    pub unit_tolerance: f64,
    /// How many poses to keep.
    pub capacity: usize,
}

impl Default for PoseLimits {
    /// 50 ms age and gap (six frames at 120 Hz), norm within 1e-3, 2 s at 240 Hz kept.
    fn default() -> Self {
        PoseLimits {
            max_age_s: 0.05,
            max_gap_s: 0.05,
            unit_tolerance: 1e-3,
            capacity: 480,
        }
    }
}

/// Why no head pose can be given or a sample is refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PoseError {
    /// A time or position is NaN or infinite.
    #[error("pose sample at t = {time_s} s has a non-finite time, position or orientation")]
    NotFinite {
        /// Its time, seconds.
        time_s: f64,
    },
    /// The quaternion's norm is not 1 within the tolerance.
    #[error(
        "pose at t = {time_s} s has a quaternion of norm {norm}, not 1: check the tracker's axis and quaternion order (x, y, z, w)"
    )]
    NonUnitQuaternion {
        /// Its time, seconds.
        time_s: f64,
        /// Its norm.
        norm: f64,
    },
    /// Samples must arrive in time order (see [`HeadTrack::push`]).
    #[error("pose at t = {time_s} s is older than the previous one at {previous_s} s")]
    OutOfOrder {
        /// Its time, seconds.
        time_s: f64,
        /// The previous sample's time, seconds.
        previous_s: f64,
    },
    /// No pose has arrived yet, or none as early as the gaze sample.
    #[error("no head pose at or before t = {time_s} s")]
    NoPose {
        /// The gaze sample's time, seconds.
        time_s: f64,
    },
    /// The newest pose is too old for the gaze sample.
    #[error(
        "head pose is stale: the newest is {age_s} s older than the gaze sample at {time_s} s (limit {max_age_s} s); is the motion capture running?"
    )]
    Stale {
        /// The gaze sample's time, seconds.
        time_s: f64,
        /// How much older the newest pose is, seconds.
        age_s: f64,
        /// The limit, seconds.
        max_age_s: f64,
    },
    /// Tracking was lost around the gaze sample's time.
    #[error(
        "head tracking gap from {from_s} s to {to_s} s around the gaze sample at {time_s} s: markers occluded?"
    )]
    TrackingGap {
        /// The gaze sample's time, seconds.
        time_s: f64,
        /// Last good pose before, seconds.
        from_s: f64,
        /// First good pose after, seconds (infinite when not yet back).
        to_s: f64,
    },
}

/// Recent head poses, for interpolation to gaze sample times. `None` marks a frame in which
/// the tracker lost the head.
#[derive(Clone, Debug)]
pub struct HeadTrack {
    limits: PoseLimits,
    poses: VecDeque<(f64, Option<Isometry<Head, World>>)>,
}

impl HeadTrack {
    /// An empty track.
    pub fn new(limits: PoseLimits) -> Self {
        HeadTrack {
            limits,
            poses: VecDeque::with_capacity(limits.capacity),
        }
    }

    /// Adds a pose report (checked). An untracked report is kept as a gap marker. Time never
    /// goes back: an older report is refused and changes nothing; one stamped like the
    /// newest replaces it (the newest word about that instant).
    pub fn push(&mut self, sample: PoseSample) -> Result<(), PoseError> {
        let time_s = sample.time_s;
        let q = sample.orientation;
        if !(time_s.is_finite() && sample.position_m.iter().all(|c| c.is_finite())) {
            return Err(PoseError::NotFinite { time_s });
        }
        let replaces = match self.poses.back() {
            Some(&(previous_s, _)) if time_s < previous_s => {
                return Err(PoseError::OutOfOrder { time_s, previous_s });
            }
            Some(&(previous_s, _)) => time_s == previous_s,
            None => false,
        };
        let pose = if sample.tracked {
            if !q.coords.iter().all(|c| c.is_finite()) {
                return Err(PoseError::NotFinite { time_s });
            }
            let norm = q.norm();
            if (norm - 1.0).abs() > self.limits.unit_tolerance {
                return Err(PoseError::NonUnitQuaternion { time_s, norm });
            }
            Some(Isometry::from_parts(
                sample.position_m,
                UnitQuaternion::from_quaternion(q),
            ))
        } else {
            None
        };
        if replaces {
            self.poses.pop_back();
        } else if self.poses.len() == self.limits.capacity.max(2) {
            self.poses.pop_front();
        }
        self.poses.push_back((time_s, pose));
        Ok(())
    }

    /// The time of the newest tracked pose at or before `time_s`, if any.
    pub fn newest_tracked_at(&self, time_s: f64) -> Option<f64> {
        let after = self.poses.partition_point(|&(t, _)| t <= time_s);
        self.poses
            .iter()
            .take(after)
            .rev()
            .find(|(_, p)| p.is_some())
            .map(|(t, _)| *t)
    }

    /// The head pose at `time_s`: interpolated between the poses around it, or the newest
    /// pose when `time_s` is at most `max_age_s` past it (held, not extrapolated).
    pub fn at(&self, time_s: f64) -> Result<Isometry<Head, World>, PoseError> {
        if !time_s.is_finite() {
            return Err(PoseError::NotFinite { time_s });
        }
        let after = self.poses.partition_point(|&(t, _)| t <= time_s);
        if after == 0 {
            return Err(PoseError::NoPose { time_s });
        }
        let (t0, p0) = self.poses[after - 1];
        let Some(p0) = p0 else {
            let to_s = self.next_tracked(after).unwrap_or(f64::INFINITY);
            return Err(PoseError::TrackingGap {
                time_s,
                from_s: self.last_tracked_before(after - 1).unwrap_or(t0),
                to_s,
            });
        };
        let Some(&(t1, p1)) = self.poses.get(after) else {
            let age_s = time_s - t0;
            if age_s > self.limits.max_age_s {
                return Err(PoseError::Stale {
                    time_s,
                    age_s,
                    max_age_s: self.limits.max_age_s,
                });
            }
            return Ok(p0);
        };
        let gap = |to_s| PoseError::TrackingGap {
            time_s,
            from_s: t0,
            to_s,
        };
        let Some(p1) = p1 else {
            return Err(gap(self.next_tracked(after).unwrap_or(f64::INFINITY)));
        };
        if t1 - t0 > self.limits.max_gap_s {
            return Err(gap(t1));
        }
        let s = (time_s - t0) / (t1 - t0);
        let translation = p0.translation().lerp(&p1.translation(), s);
        // Two reports half a turn apart within one frame are a tracking glitch.
        let rotation = p0
            .rotation()
            .try_slerp(&p1.rotation(), s, 1e-9)
            .ok_or(gap(t1))?;
        Ok(Isometry::from_parts(translation, rotation))
    }

    fn next_tracked(&self, from: usize) -> Option<f64> {
        self.poses
            .range(from..)
            .find(|(_, p)| p.is_some())
            .map(|&(t, _)| t)
    }

    fn last_tracked_before(&self, index: usize) -> Option<f64> {
        self.poses
            .range(..index)
            .rev()
            .find(|(_, p)| p.is_some())
            .map(|&(t, _)| t)
    }
}
