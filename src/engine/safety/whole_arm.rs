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
    /// The wrist's rotation at this pose, wrapped (what `wrist_rad` unwraps).
    twist_rad: f64,
    /// For each joint, the distance from its axis to the farthest link point it moves.
    pub reach_m: [f64; 6],
    /// The farthest any link point moved from the previous sample (0 at the first).
    pub moved_m: f64,
}

/// Most samples of one path.
const MAX_SAMPLES: usize = 4096;

/// How much of the spacing a step aims to use, so that most steps fit at the first try.
const STEP_FILL: f64 = 0.9;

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
    /// axis; that distance is at most the farther sample's reach plus half the spacing (a
    /// point moving at most the spacing is never further than half of it from both ends).
    /// Each step goes as far along the path as the last one's bound says keeps that bound
    /// under the spacing (never more than the spacing of the TCP or 5° of the tool); a step
    /// whose bound still exceeds the spacing is taken again, shorter.
    pub fn samples(&self, start: &ArmState, motion: &Motion) -> Result<Vec<Sample>, ArmError> {
        let (length, angle) = motion.extent();
        let spacing = self.spacing_m();
        let pieces = ((length / spacing).max(angle / SAMPLE_ANGLE_RAD).ceil() as usize)
            .clamp(1, MAX_SAMPLES);
        let longest = 1.0 / pieces as f64;
        let mut samples = Vec::with_capacity(2 * pieces + 1);
        let mut last = self.sample(0.0, start.joints, start.wrist_rad);
        let mut step = longest;
        while last.u < 1.0 {
            if step < 1e-6 || samples.len() >= MAX_SAMPLES {
                return Err(ArmError::Unreachable(Unreachable::PathSingular));
            }
            let u = (last.u + step).min(1.0);
            let joints = self
                .model
                .solve_near(&motion.pose_at(u), &last.joints)
                .map_err(ArmError::Unreachable)?;
            let candidate = self.sample(u, joints, last.wrist_rad);
            let bound = moved_bound(&last, &candidate, spacing);
            // The step that would have moved the points by a little less than the spacing.
            let fitting = (u - last.u) * STEP_FILL * spacing / bound.max(f64::MIN_POSITIVE);
            step = fitting.min(longest);
            if bound > spacing {
                continue;
            }
            let wrist_rad = last.wrist_rad + wrap(candidate.twist_rad - last.twist_rad);
            let next = Sample {
                wrist_rad,
                moved_m: bound,
                ..candidate
            };
            samples.push(std::mem::replace(&mut last, next));
        }
        samples.push(last);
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
        self.check_samples(&samples, self.clearance_m(), CARRY)?;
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
        self.face_factors_carried(samples, motion, CARRY)
    }

    /// [`PathCheck::face_factors`] with the face's gaps carried at `carry` (see [`Gaps`]).
    fn face_factors_carried(
        &self,
        samples: &[Sample],
        motion: &Motion,
        carry: f64,
    ) -> Vec<Option<(Link, f64)>> {
        let (Some(body), Some(limits)) = (self.body, self.limits.body.as_ref()) else {
            return vec![None; samples.len().saturating_sub(1)];
        };
        let zone = limits.face_zone.radius_m + self.limits.margins.position_m;
        let lever = match motion {
            Motion::Turn { rotation, .. } => Some(self.limits.tool_lever_m(rotation)),
            Motion::Linear { .. } => None,
        };
        let mut gaps = Gaps::new(Link::ALL.len(), carry);
        let near: Vec<[bool; 9]> = samples
            .iter()
            .map(|s| {
                gaps.travel(s.moved_m);
                std::array::from_fn(|k| {
                    gaps.gap(k, || s.capsules[k].distance_to_point(&body.face) - zone) <= 0.0
                })
            })
            .collect();
        samples
            .windows(2)
            .zip(near.windows(2))
            .map(|(pair, near)| {
                let (a, b) = (&pair[0], &pair[1]);
                let (length, angle) = (a.pose.distance(&b.pose), a.pose.angle_to(&b.pose));
                let per = match lever {
                    Some(_) => angle,
                    None => length,
                };
                let mut fastest: Option<(Link, f64)> = None;
                for (k, link) in Link::ALL.iter().enumerate() {
                    if !(near[0][k] || near[1][k]) {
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
        let axes: [(Vector3<f64>, Vector3<f64>); 6] =
            std::array::from_fn(|j| (frames[j].translation.vector, frames[j] * Vector3::z()));
        let mut reach2 = [0.0_f64; 6];
        for (c, moved_by) in capsules.iter().zip(MOVED_BY) {
            for p in [c.a, c.b] {
                for (j, (origin, axis)) in axes.iter().enumerate().take(moved_by) {
                    let r = p - origin;
                    let along = r.dot(axis);
                    reach2[j] = reach2[j].max(r.norm_squared() - along * along);
                }
            }
        }
        let pose = Pose::from_nalgebra(&(frames[6] * self.model.tcp));
        Sample {
            u,
            joints,
            twist_rad: self.twist(&pose),
            pose,
            capsules,
            wrist_rad,
            reach_m: reach2.map(|r2| r2.max(0.0).sqrt()),
            moved_m: 0.0,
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
        self.check_samples(&[sample], self.limits.margins.position_m / 2.0, CARRY)
    }

    /// Every limit at each of `samples`, links kept `clearance` from the hazards. A link's
    /// gap to a hazard is carried from sample to sample (see [`Gaps`]; `carry` scales the
    /// travel, 1 in use) and measured again only when the arm may have used it up.
    fn check_samples(
        &self,
        samples: &[Sample],
        clearance: f64,
        carry: f64,
    ) -> Result<(), SafetyViolation> {
        let hazards = self.limits.keep_outs.len() + BODY_PARTS;
        let mut gaps = Gaps::new(Link::ALL.len() * hazards, carry);
        for s in samples {
            gaps.travel(s.moved_m);
            self.check_sample(s, clearance, &mut gaps)?;
        }
        Ok(())
    }

    /// Every limit at one sample, links kept `clearance` from the hazards.
    fn check_sample(
        &self,
        s: &Sample,
        clearance: f64,
        gaps: &mut Gaps,
    ) -> Result<(), SafetyViolation> {
        let l = self.limits;
        let hazards = l.keep_outs.len() + BODY_PARTS;
        for (k, link) in Link::ALL.iter().enumerate() {
            let c = &s.capsules[k];
            let first = k * hazards;
            if let Some(zone) = l.keep_outs.iter().enumerate().find_map(|(h, z)| {
                let gap = gaps.gap(first + h, || {
                    if c.is_near_box(&z.zone, clearance) {
                        -1.0
                    } else {
                        c.box_gap_lower_bound_m(&z.zone, clearance).max(0.0)
                    }
                });
                (gap < 0.0).then_some(z)
            }) {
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
                let first = first + l.keep_outs.len();
                if let Some((_, _, part)) = parts
                    .iter()
                    .enumerate()
                    .find(|(h, (p, m, _))| gaps.gap(first + h, || c.distance_to(p) - m) < 0.0)
                    .map(|(_, part)| part)
                {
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

/// The body's parts the links keep clear of: head, neck, torso.
const BODY_PARTS: usize = 3;

/// The travel scale of the checks in use: every bit of travel uses up as much gap.
const CARRY: f64 = 1.0;

/// How far each link is from each hazard beyond its clearance, carried along the samples.
/// Between two samples no link point moves further than the later sample's `moved_m`, so a
/// distance to a fixed hazard shrinks by at most that much: a gap measured at one sample,
/// less the travel since, still holds, and needs no new distance while it is positive.
struct Gaps {
    /// The travel so far (the sum of the samples' `moved_m`, times `carry`).
    travelled_m: f64,
    /// For each (link, hazard), the travel at which its last measured gap is used up.
    used_up_at_m: Vec<f64>,
    /// The travel scale (1 in use; tests use infinity to measure at every sample).
    carry: f64,
}

impl Gaps {
    /// `count` gaps, none measured yet.
    fn new(count: usize, carry: f64) -> Self {
        Gaps {
            travelled_m: 0.0,
            used_up_at_m: vec![f64::NEG_INFINITY; count],
            carry,
        }
    }

    /// The arm moved on to a sample at most `moved_m` away.
    fn travel(&mut self, moved_m: f64) {
        self.travelled_m += moved_m * self.carry;
    }

    /// Gap `i` now: what is left of the last measured one while positive (a lower bound),
    /// else `measure()` (negative: the hazard is within the clearance).
    fn gap(&mut self, i: usize, measure: impl FnOnce() -> f64) -> f64 {
        let left = self.used_up_at_m[i] - self.travelled_m - GAP_ROUNDING_M;
        if left > 0.0 {
            return left;
        }
        let gap = measure();
        self.used_up_at_m[i] = self.travelled_m + gap;
        gap
    }
}

/// What the carried gaps keep back for rounding, metres.
const GAP_ROUNDING_M: f64 = 1e-9;

/// How many joints move each link of [`Link::ALL`] (joint `j` turns the links whose count
/// exceeds `j`): the base none, the shoulder one, ..., the cuff all six.
const MOVED_BY: [usize; 9] = [0, 1, 2, 2, 3, 3, 4, 6, 6];

/// The farthest any link point can move between samples `a` and `b` (see
/// [`PathCheck::samples`]).
fn moved_bound(a: &Sample, b: &Sample, spacing: f64) -> f64 {
    (0..6)
        .map(|j| {
            (b.joints[j] - a.joints[j]).abs() * (a.reach_m[j].max(b.reach_m[j]) + spacing / 2.0)
        })
        .sum()
}

/// The commanded speed of a pace (m/s or rad/s).
fn pace_speed(pace: &Pace) -> f64 {
    match pace {
        Pace::Linear(l) => l.speed_m_s,
        Pace::Turn(a) => a.speed_rad_s,
    }
}

#[cfg(all(test, feature = "sim"))]
mod tests {
    use rand::{RngExt, SeedableRng};

    use super::*;
    use crate::drivers::sim::{SimArm, SimArmConfig};
    use crate::engine::EngineConfig;
    use crate::engine::arm::Arm;
    use crate::engine::safety::{HeadPose, SafeArm};
    use crate::perception::frames::Point3;
    use crate::sim::rig;

    /// Seeded reaches from random starts to random targets in and around the workspace:
    /// for each, whether the checks with gaps carried at `carry` refuse it as the checks that
    /// measure every gap at every sample do, and whether the face-zone factors agree.
    /// Returns how many were checked and refused, and how many refusals and face-zone factors
    /// differed.
    fn disagreements(carry: f64, cases: usize) -> (usize, usize, usize, usize) {
        let mut arm = SafeArm::new(
            SimArm::new(SimArmConfig::default()),
            EngineConfig::default().safety,
        )
        .expect("the simulated limits are valid");
        arm.set_head_pose(HeadPose {
            time_s: 0.0,
            pose: rig::head_at_rest(),
        });
        let body = arm.body_at(0.0).expect("a fresh head pose");
        let check = arm.path_check(body.as_ref());
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let point = |rng: &mut rand_pcg::Pcg64| {
            Point3::new(
                rng.random_range(0.0..1.1),
                rng.random_range(-0.8..0.8),
                rng.random_range(-0.1..0.9),
            )
        };
        let (mut checked, mut refused, mut differ, mut faces_differ) = (0, 0, 0, 0);
        let home = arm.pose();
        for _ in 0..cases {
            let from = home.with_position(point(&mut rng));
            let to = home.with_position(point(&mut rng));
            let Ok(joints) = check.model.solve_near(&from, &arm.joints()) else {
                continue;
            };
            let start = ArmState {
                joints,
                wrist_rad: 0.0,
            };
            let motion = Motion::Linear { from, to };
            let Ok(samples) = check.samples(&start, &motion) else {
                continue;
            };
            checked += 1;
            let clearance = check.clearance_m();
            let measured = check.check_samples(&samples, clearance, f64::INFINITY);
            refused += usize::from(measured.is_err());
            let carried = check.check_samples(&samples, clearance, carry);
            let faces = |carry| check.face_factors_carried(&samples, &motion, carry);
            differ += usize::from(measured != carried);
            faces_differ += usize::from(faces(f64::INFINITY) != faces(carry));
        }
        (checked, refused, differ, faces_differ)
    }

    #[test]
    fn carried_gaps_refuse_exactly_what_measuring_every_sample_refuses() {
        let (checked, refused, differ, faces_differ) = disagreements(CARRY, 400);
        assert_eq!((differ, faces_differ), (0, 0));
        assert!(
            refused > 40 && checked - refused > 10,
            "{refused} of {checked} reaches refused: both answers are tested"
        );
    }

    /// The mutation check: gaps that the arm's travel does not use up miss hazards.
    #[test]
    fn gaps_kept_whatever_the_arm_travels_miss_hazards() {
        let (_, _, differ, faces_differ) = disagreements(0.0, 400);
        assert!(differ > 10, "only {differ} reaches told apart");
        assert!(
            faces_differ > 10,
            "only {faces_differ} face-zone factors told apart"
        );
    }
}
