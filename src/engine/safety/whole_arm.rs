//! The whole arm along the whole path of a motion: the kinematic twin is solved at samples
//! dense enough that no point of any link moves more than the position margin between two
//! of them, and at every sample each link's capsule is kept from the keep-outs, the safety
//! planes (tool, or tool and elbow) and the user's body (head, neck, torso), the strapped arm
//! within its range of motion, the tool within its orientation and total rotation limits, and
//! the parts near the face within the face zone's speed.
//!
//! Between two samples a point moves at most the sample spacing `δ` (bounded from the joints'
//! changes), so it is within `δ / 2` of one of the two sampled places: demanding a clearance
//! of `margin + δ / 2` at the samples keeps `margin` everywhere along the path.

use nalgebra::Vector3;

use crate::engine::arm::{AngularLimits, ArmError, LinearLimits, Unreachable};
use crate::engine::body::{PlacedBody, twist_rad};
use crate::engine::capsule::Capsule;
use crate::engine::kinematics::Joints;
use crate::engine::kinematics::wrap;
use crate::engine::links::{self, Link};
use crate::engine::motion::Motion;
use crate::engine::pose::Pose;
use crate::engine::twin::ArmModel;

use super::limits::{PlaneRestricts, SafetyLimits};
use crate::engine::violation::SafetyViolation;

/// Where the arm is: its joints and the wrist's rotation from the holding orientation,
/// unwrapped (so that a full turn is not mistaken for none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmState {
    /// The joint angles, radians.
    pub joints: Joints,
    /// The wrist's rotation about the forearm axis from the holding orientation, radians.
    pub wrist_rad: f64,
}

/// How fast a motion is commanded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pace {
    /// A straight move's TCP speed.
    Linear(LinearLimits),
    /// A turn's angular speed.
    Turn(AngularLimits),
}

/// The arm at one point of a path.
#[derive(Clone, Debug)]
pub struct Sample {
    /// The path fraction.
    pub u: f64,
    /// The joints.
    pub joints: Joints,
    /// The TCP pose.
    pub pose: Pose,
    /// The links, in [`Link::ALL`] order.
    pub capsules: [Capsule; 9],
    /// The wrist's unwrapped rotation.
    pub wrist_rad: f64,
    /// For each joint, the distance from its axis to the farthest link point it moves.
    pub reach_m: [f64; 6],
}

/// Most samples of one path.
const MAX_SAMPLES: usize = 4096;

/// Largest orientation change between two samples, radians (5°).
const SAMPLE_ANGLE_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// One whole-arm check: the limits, the arm's twin and the body where the head is now.
#[derive(Clone, Copy, Debug)]
pub struct PathCheck<'a> {
    /// The limits.
    pub limits: &'a SafetyLimits,
    /// The arm's twin.
    pub model: &'a ArmModel,
    /// The body at the newest head pose (`None` without a body model).
    pub body: Option<&'a PlacedBody>,
}

impl PathCheck<'_> {
    /// The sample spacing: the position margin.
    fn spacing_m(&self) -> f64 {
        self.limits.margins.position_m
    }

    /// The clearance demanded at the samples.
    fn clearance_m(&self) -> f64 {
        self.limits.margins.position_m * 1.5
    }

    /// The rotation limits alone (no kinematics): the tool's tilt from the holding orientation
    /// and the wrist's unwrapped rotation along `motion` from `start`, every 5°.
    pub fn check_orientations(
        &self,
        start: &ArmState,
        motion: &Motion,
    ) -> Result<(), SafetyViolation> {
        let l = self.limits;
        let (_, angle) = motion.extent();
        let pieces = ((angle / SAMPLE_ANGLE_RAD).ceil() as usize).clamp(1, MAX_SAMPLES);
        let mut wrist_rad = start.wrist_rad;
        let mut previous = self.twist(&motion.start());
        for i in 0..=pieces {
            let pose = motion.pose_at(i as f64 / pieces as f64);
            let twist = self.twist(&pose);
            wrist_rad += wrap(twist - previous);
            previous = twist;
            let tilt_rad = l.holding().angle_to(&pose.rotation);
            if tilt_rad > l.rotation.max_tilt_rad {
                return Err(SafetyViolation::ToolTilt {
                    tilt_rad,
                    limit_rad: l.rotation.max_tilt_rad,
                });
            }
            if wrist_rad.abs() > l.rotation.max_wrist_rotation_rad {
                return Err(SafetyViolation::WristRotation {
                    total_rad: wrist_rad,
                    limit_rad: l.rotation.max_wrist_rotation_rad,
                });
            }
        }
        Ok(())
    }

    /// The samples of `motion` from `start`, dense enough for [`PathCheck::check`].
    ///
    /// Between two samples each joint turns by its change `Δq` (taken as monotone), so a
    /// link point moves at most `Σ |Δq_j| r_j`, with `r_j` its distance from joint `j`'s
    /// axis; that distance is at most the farther sample's reach plus the spacing (the point
    /// moved no more than that). A piece whose bound exceeds the spacing is cut into as many
    /// pieces as the bound says, and each is checked again.
    pub fn samples(&self, start: &ArmState, motion: &Motion) -> Result<Vec<Sample>, ArmError> {
        let (length, angle) = motion.extent();
        let spacing = self.spacing_m();
        let pieces = ((length / spacing).max(angle / SAMPLE_ANGLE_RAD).ceil() as usize)
            .clamp(1, MAX_SAMPLES);
        let mut samples = Vec::with_capacity(2 * pieces + 1);
        samples.push(self.sample(0.0, start.joints, start.wrist_rad));
        let mut stack = Vec::new();
        for i in (1..=pieces).rev() {
            stack.push(i as f64 / pieces as f64);
        }
        while let Some(u) = stack.pop() {
            let Some(last) = samples.last() else {
                break;
            };
            let joints = self
                .model
                .solve_near(&motion.pose_at(u), &last.joints)
                .map_err(ArmError::Unreachable)?;
            let candidate = self.sample(u, joints, last.wrist_rad);
            let bound = moved_bound(last, &candidate, spacing);
            if bound > spacing {
                let cuts = (bound / spacing).ceil().min(64.0) as usize;
                if u - last.u < 1e-6 || samples.len() + stack.len() + cuts >= MAX_SAMPLES {
                    return Err(ArmError::Unreachable(Unreachable::PathSingular));
                }
                let u0 = last.u;
                for k in (1..=cuts).rev() {
                    stack.push(u0 + (u - u0) * k as f64 / cuts as f64);
                }
                continue;
            }
            let turned = self.twist(&candidate.pose) - self.twist(&last.pose);
            let wrist_rad = last.wrist_rad + wrap(turned);
            samples.push(Sample {
                wrist_rad,
                ..candidate
            });
        }
        Ok(samples)
    }

    /// Checks `motion` from `start` (at `pace`, when known); returns where the arm ends.
    pub fn check(
        &self,
        start: &ArmState,
        motion: &Motion,
        pace: Option<&Pace>,
    ) -> Result<ArmState, ArmError> {
        let samples = self.samples(start, motion)?;
        for s in &samples {
            self.check_sample(s, self.clearance_m())?;
        }
        if let (Some(pace), Some(limit)) = (pace, self.limits.face_speed_m_s()) {
            for (link, factor) in self.face_factors(&samples, motion).into_iter().flatten() {
                let speed_m_s = pace_speed(pace) * factor;
                if speed_m_s > limit + 1e-9 {
                    return Err(SafetyViolation::FaceZoneSpeed {
                        link: link.name(),
                        speed_m_s,
                        limit_m_s: limit,
                    }
                    .into());
                }
            }
        }
        let end = samples.last().map_or(*start, |s| ArmState {
            joints: s.joints,
            wrist_rad: s.wrist_rad,
        });
        Ok(end)
    }

    /// For each piece between samples: `None` outside the face zone, else the fastest part in
    /// the zone and its speed per unit of commanded speed (m/s per m/s of TCP speed for a
    /// straight move, m/s per rad/s for a turn).
    pub fn face_factors(&self, samples: &[Sample], motion: &Motion) -> Vec<Option<(Link, f64)>> {
        let (Some(body), Some(limits)) = (self.body, self.limits.body.as_ref()) else {
            return vec![None; samples.len().saturating_sub(1)];
        };
        let zone = limits.face_zone.radius_m + self.limits.margins.position_m;
        let lever = match motion {
            Motion::Turn { rotation, .. } => Some(self.limits.tool_lever_m(rotation)),
            Motion::Linear { .. } => None,
        };
        samples
            .windows(2)
            .map(|pair| {
                let (a, b) = (&pair[0], &pair[1]);
                let (length, angle) = (a.pose.distance(&b.pose), a.pose.angle_to(&b.pose));
                let per = match lever {
                    Some(_) => angle,
                    None => length,
                };
                let mut fastest: Option<(Link, f64)> = None;
                for (k, link) in Link::ALL.iter().enumerate() {
                    let near = |c: &Capsule| c.distance_to_point(&body.face) <= zone;
                    if !(near(&a.capsules[k]) || near(&b.capsules[k])) {
                        continue;
                    }
                    let moved = (a.capsules[k].a - b.capsules[k].a)
                        .norm()
                        .max((a.capsules[k].b - b.capsules[k].b).norm());
                    let mut factor = if per > 1e-12 { moved / per } else { 0.0 };
                    if let (Some(lever), Link::Cuff) = (lever, link) {
                        // The hand and what it holds turn with the tool.
                        factor = factor.max(lever);
                    }
                    if fastest.is_none_or(|(_, f)| factor > f) {
                        fastest = Some((*link, factor));
                    }
                }
                fastest
            })
            .collect()
    }

    /// The arm at path fraction `u` with `joints`.
    fn sample(&self, u: f64, joints: Joints, wrist_rad: f64) -> Sample {
        let frames = self.model.geometry.frames(&joints);
        let capsules = links::capsules(&self.model.geometry, &frames, &self.model.tcp);
        let reach_m = std::array::from_fn(|j| {
            let (origin, axis) = (frames[j].translation.vector, frames[j] * Vector3::z());
            capsules
                .iter()
                .zip(MOVED_BY)
                .filter(|(_, joints)| *joints > j)
                .flat_map(|(c, _)| [c.a, c.b])
                .map(|p| {
                    let r = p - origin;
                    (r - axis * r.dot(&axis)).norm_squared()
                })
                .fold(0.0, f64::max)
                .sqrt()
        });
        Sample {
            u,
            joints,
            pose: Pose::from_nalgebra(&(frames[6] * self.model.tcp)),
            capsules,
            wrist_rad,
            reach_m,
        }
    }

    /// The wrist's rotation (wrapped) at `pose`.
    fn twist(&self, pose: &Pose) -> f64 {
        twist_rad(
            &self.limits.wrist_axis(),
            &self.limits.holding(),
            &pose.rotation,
        )
    }

    /// Every limit where the arm is now, with half the margin as clearance (planned motions
    /// keep the whole margin; this trips when the body or a device moved).
    pub fn check_here(&self, at: &ArmState) -> Result<(), SafetyViolation> {
        let sample = self.sample(0.0, at.joints, at.wrist_rad);
        self.check_sample(&sample, self.limits.margins.position_m / 2.0)
    }

    /// Every limit at one sample, links kept `clearance` from the hazards.
    fn check_sample(&self, s: &Sample, clearance: f64) -> Result<(), SafetyViolation> {
        let l = self.limits;
        for (k, link) in Link::ALL.iter().enumerate() {
            let c = &s.capsules[k];
            if let Some(zone) = l
                .keep_outs
                .iter()
                .find(|z| c.is_near_box(&z.zone, clearance))
            {
                return Err(SafetyViolation::TooClose {
                    link: link.name(),
                    hazard: format!("the keep-out zone `{}`", zone.name),
                    margin_m: l.margins.position_m,
                });
            }
            for plane in &l.planes {
                let restricted = *link == Link::Cuff
                    || (link.is_elbow() && plane.restricts == PlaneRestricts::ToolAndElbow);
                if restricted && c.distance_to_plane(&plane.point.coords, &plane.normal) < clearance
                {
                    return Err(SafetyViolation::BeyondPlane {
                        link: link.name(),
                        plane: plane.name.clone(),
                    });
                }
            }
            if let Some(body) = self.body {
                // The hand comes to the face on purpose (the face zone slows it); the rest
                // of the arm keeps the margin from the head.
                let head_clearance = if *link == Link::Cuff { 0.0 } else { clearance };
                let parts = [
                    (&body.head, head_clearance, "the user's head"),
                    (&body.neck, clearance, "the user's neck"),
                    (&body.torso, clearance, "the user's torso"),
                ];
                if let Some((_, _, part)) = parts.iter().find(|(p, m, _)| c.is_closer_than(p, *m)) {
                    return Err(SafetyViolation::TooClose {
                        link: link.name(),
                        hazard: (*part).to_string(),
                        margin_m: l.margins.position_m,
                    });
                }
            }
        }
        let tilt_rad = l.holding().angle_to(&s.pose.rotation);
        if tilt_rad > l.rotation.max_tilt_rad {
            return Err(SafetyViolation::ToolTilt {
                tilt_rad,
                limit_rad: l.rotation.max_tilt_rad,
            });
        }
        if s.wrist_rad.abs() > l.rotation.max_wrist_rotation_rad {
            return Err(SafetyViolation::WristRotation {
                total_rad: s.wrist_rad,
                limit_rad: l.rotation.max_wrist_rotation_rad,
            });
        }
        if let Some(body) = &l.body {
            let arm = &body.arm;
            let distance_m = arm.shoulder.distance(&s.pose.position);
            let [min_m, max_m] = arm.reach_m();
            if !(min_m..=max_m).contains(&distance_m) {
                return Err(SafetyViolation::UserElbow {
                    distance_m,
                    min_m,
                    max_m,
                });
            }
            let [min_rad, max_rad] = arm.forearm_rotation_rad;
            if !(min_rad..=max_rad).contains(&s.wrist_rad) {
                return Err(SafetyViolation::ForearmRotation {
                    rotation_rad: s.wrist_rad,
                    min_rad,
                    max_rad,
                });
            }
        }
        Ok(())
    }
}

/// How many joints move each link of [`Link::ALL`] (joint `j` turns the links whose count
/// exceeds `j`): the base none, the shoulder one, ..., the cuff all six.
const MOVED_BY: [usize; 9] = [0, 1, 2, 2, 3, 3, 4, 6, 6];

/// The farthest any link point can move between samples `a` and `b` (see
/// [`PathCheck::samples`]).
fn moved_bound(a: &Sample, b: &Sample, spacing: f64) -> f64 {
    (0..6)
        .map(|j| (b.joints[j] - a.joints[j]).abs() * (a.reach_m[j].max(b.reach_m[j]) + spacing))
        .sum()
}

/// The commanded speed of a pace (m/s or rad/s).
fn pace_speed(pace: &Pace) -> f64 {
    match pace {
        Pace::Linear(l) => l.speed_m_s,
        Pace::Turn(a) => a.speed_rad_s,
    }
}
