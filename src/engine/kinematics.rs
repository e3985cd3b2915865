//! Kinematics of the Universal Robots arm family (standard Denavit-Hartenberg parameters with
//! twists `[pi/2, 0, 0, pi/2, -pi/2, 0]`): forward kinematics (the flange and every joint
//! frame), the closed-form inverse with up to 8 solutions, joint limits, and the choice of the
//! solution nearest a configuration. The one copy: the safety layer (link capsules), the
//! reachability check of every arm, the simulated UR10 and ursim use it.

use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::arm::Unreachable;

/// Six joint angles, radians: base, shoulder, elbow, wrist 1, wrist 2, wrist 3.
pub type Joints = [f64; 6];

/// The link lengths and offsets of a UR arm, metres (the other DH lengths are zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UrGeometry {
    /// Base to shoulder height.
    pub d1: f64,
    /// Upper arm length (negative, the DH convention).
    pub a2: f64,
    /// Forearm length (negative, the DH convention).
    pub a3: f64,
    /// Shoulder offset to wrist 1.
    pub d4: f64,
    /// Wrist 1 to wrist 2.
    pub d5: f64,
    /// Wrist 2 to the flange.
    pub d6: f64,
}

/// The UR10 (CB3).
pub const UR10: UrGeometry = UrGeometry {
    d1: 0.1273,
    a2: -0.612,
    a3: -0.5723,
    d4: 0.163941,
    d5: 0.1157,
    d6: 0.0922,
};

/// The DH twist of each joint, radians.
/// `(sin, cos)` of half of each DH twist `alpha` (`[pi/2, 0, 0, pi/2, -pi/2, 0]`).
const HALF_ALPHA_SIN_COS: [(f64, f64); 6] = [
    (FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    (0.0, 1.0),
    (0.0, 1.0),
    (FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    (-FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    (0.0, 1.0),
];

/// Tolerance for the boundary of the reachable space and for singular wrists.
const EPS: f64 = 1e-9;

/// Position and speed limits of the joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Smallest angle of each joint, radians.
    pub min_rad: Joints,
    /// Largest angle of each joint, radians.
    pub max_rad: Joints,
    /// Largest speed of each joint, rad/s.
    pub max_speed_rad_s: Joints,
}

/// The UR10's limits: ±360° on every joint; 120°/s base and shoulder, 180°/s elsewhere.
pub const UR10_LIMITS: JointLimits = JointLimits {
    min_rad: [-TAU; 6],
    max_rad: [TAU; 6],
    max_speed_rad_s: [120.0 * PI / 180.0, 120.0 * PI / 180.0, PI, PI, PI, PI],
};

/// An angle wrapped to `(-pi, pi]`.
pub fn wrap(angle: f64) -> f64 {
    if -PI < angle && angle <= PI {
        return angle;
    }
    let a = (angle + PI).rem_euclid(TAU) - PI;
    if a <= -PI { a + TAU } else { a }
}

impl UrGeometry {
    /// The DH length `d` of joint `i`.
    fn d(&self, i: usize) -> f64 {
        match i {
            0 => self.d1,
            3 => self.d4,
            4 => self.d5,
            5 => self.d6,
            _ => 0.0,
        }
    }

    /// The DH length `a` of joint `i`.
    fn a(&self, i: usize) -> f64 {
        match i {
            1 => self.a2,
            2 => self.a3,
            _ => 0.0,
        }
    }

    /// The transform of link `i` at angle `theta`: `Rz(theta) Tz(d) Tx(a) Rx(alpha)`, with
    /// one `sin_cos` (of the half angle; the rotation is the product of the two quaternions
    /// written out).
    fn link(&self, i: usize, theta: f64) -> Isometry3<f64> {
        let (sh, ch) = (theta / 2.0).sin_cos();
        let (s, c) = (2.0 * sh * ch, ch * ch - sh * sh);
        let (sa, ca) = HALF_ALPHA_SIN_COS[i];
        let a = self.a(i);
        // (ch + sh k)(ca + sa i) = ch ca + ch sa i + sh sa j + sh ca k.
        let rotation =
            UnitQuaternion::new_unchecked(Quaternion::new(ch * ca, ch * sa, sh * sa, sh * ca));
        Isometry3::from_parts(Translation3::new(a * c, a * s, self.d(i)), rotation)
    }

    /// The flange pose in the base frame for joint angles `q`.
    pub fn forward(&self, q: &Joints) -> Isometry3<f64> {
        (0..6).fold(Isometry3::identity(), |t, i| t * self.link(i, q[i]))
    }

    /// The DH frames 0..=6 in the base frame for joint angles `q`: frame 0 is the base, frame
    /// `i` the end of link `i` (1 the shoulder, 2 the elbow, 3 wrist 1, 4 wrist 2, 5 wrist 3,
    /// 6 the flange).
    pub fn frames(&self, q: &Joints) -> [Isometry3<f64>; 7] {
        let mut frames = [Isometry3::identity(); 7];
        for i in 0..6 {
            frames[i + 1] = frames[i] * self.link(i, q[i]);
        }
        frames
    }

    /// Every joint configuration (angles in `(-pi, pi]`) that puts the flange at `flange`:
    /// up to 8 (shoulder left/right, wrist up/down, elbow up/down). At a singular wrist the
    /// last joint is set to 0 and the others follow. Fails when the pose is out of reach.
    pub fn inverse(&self, flange: &Isometry3<f64>) -> Result<Vec<Joints>, Unreachable> {
        let mut solutions = Vec::with_capacity(8);
        self.solve(flange, None, &mut |q| solutions.push(q))?;
        if solutions.is_empty() {
            Err(Unreachable::NoSolution)
        } else {
            Ok(solutions)
        }
    }

    /// The one configuration on the branch of `near` (at each of the shoulder, wrist and
    /// elbow choices, the angle nearer `near`'s), if that branch reaches `flange`: what a
    /// continuous motion from `near` follows, at an eighth of [`UrGeometry::inverse`]'s cost.
    pub fn inverse_on_branch(&self, flange: &Isometry3<f64>, near: &Joints) -> Option<Joints> {
        let mut found = None;
        self.solve(flange, Some(near), &mut |q| found = Some(q))
            .ok()?;
        found
    }

    /// The closed-form solutions, each given to `found`; with `near`, only the branch whose
    /// choices are nearer it.
    fn solve(
        &self,
        flange: &Isometry3<f64>,
        near: Option<&Joints>,
        found: &mut dyn FnMut(Joints),
    ) -> Result<(), Unreachable> {
        let rotation = flange.rotation.to_rotation_matrix();
        let m = rotation.matrix();
        let (x, y, z) = (m.column(0), m.column(1), m.column(2));
        let p = flange.translation.vector;
        if !(p.iter().all(|c| c.is_finite()) && m.iter().all(|c| c.is_finite())) {
            return Err(Unreachable::NoSolution);
        }
        // Wrist centre (origin of frame 5): its distance from joint 2's axis plane is d4.
        let p05 = p - self.d6 * z;
        let rho = p05.x.hypot(p05.y);
        if rho < self.d4 - EPS {
            return Err(Unreachable::NoSolution);
        }
        let phi = p05.y.atan2(p05.x);
        let psi = (self.d4 / rho).min(1.0).asin();
        for theta1 in choices([phi + psi, phi + PI - psi], 0, near) {
            let (s1, c1) = theta1.sin_cos();
            let c5 = (p.x * s1 - p.y * c1 - self.d4) / self.d6;
            if c5.abs() > 1.0 + EPS {
                continue;
            }
            let wrist = c5.clamp(-1.0, 1.0).acos();
            for theta5 in choices([wrist, -wrist], 4, near) {
                let s5 = theta5.sin();
                let theta6 = if s5.abs() < EPS {
                    0.0
                } else {
                    ((-y.x * s1 + y.y * c1) / s5).atan2((x.x * s1 - x.y * c1) / s5)
                };
                let t14 = self.link(0, theta1).inverse()
                    * flange
                    * self.link(5, theta6).inverse()
                    * self.link(4, theta5).inverse();
                let (px, py) = (t14.translation.x, t14.translation.y);
                let c3 = (px * px + py * py - self.a2 * self.a2 - self.a3 * self.a3)
                    / (2.0 * self.a2 * self.a3);
                if c3.abs() > 1.0 + EPS {
                    continue;
                }
                let elbow = c3.clamp(-1.0, 1.0).acos();
                let x4 = t14.rotation * Vector3::x();
                let theta234 = x4.y.atan2(x4.x);
                for theta3 in choices([elbow, -elbow], 2, near) {
                    let (s3, c3) = theta3.sin_cos();
                    let theta2 = py.atan2(px) - (self.a3 * s3).atan2(self.a2 + self.a3 * c3);
                    let theta4 = theta234 - theta2 - theta3;
                    found([theta1, theta2, theta3, theta4, theta5, theta6].map(wrap));
                }
            }
        }
        Ok(())
    }
}

/// Both candidate angles of joint `joint`, or with `near` the one nearer its angle there.
fn choices(pair: [f64; 2], joint: usize, near: Option<&Joints>) -> impl Iterator<Item = f64> {
    let keep =
        near.map(|q| usize::from(wrap(pair[1] - q[joint]).abs() < wrap(pair[0] - q[joint]).abs()));
    pair.into_iter()
        .enumerate()
        .filter(move |(i, _)| keep.is_none_or(|k| k == *i))
        .map(|(_, angle)| angle)
}

impl JointLimits {
    /// True when every angle is within its limits.
    pub fn contains(&self, q: &Joints) -> bool {
        (0..6).all(|i| self.min_rad[i] <= q[i] && q[i] <= self.max_rad[i])
    }

    /// `solution` with each angle moved by whole turns to the value within the limits that is
    /// nearest `current`; `None` when some joint has no such value.
    pub fn unwrap_near(&self, solution: &Joints, current: &Joints) -> Option<Joints> {
        let mut q = [0.0; 6];
        for i in 0..6 {
            let near = current[i] + wrap(solution[i] - current[i]);
            q[i] = [near, near - TAU, near + TAU]
                .into_iter()
                .filter(|a| self.min_rad[i] <= *a && *a <= self.max_rad[i])
                .min_by(|a, b| (a - current[i]).abs().total_cmp(&(b - current[i]).abs()))?;
        }
        Some(q)
    }

    /// The time the slowest joint needs to go from `from` to `to` at full speed, seconds.
    pub fn travel_time_s(&self, from: &Joints, to: &Joints) -> f64 {
        (0..6)
            .map(|i| (to[i] - from[i]).abs() / self.max_speed_rad_s[i])
            .fold(0.0, f64::max)
    }

    /// Among IK solutions, the one within the limits that the joints reach soonest from
    /// `current`, unwrapped near it.
    pub fn nearest(&self, solutions: &[Joints], current: &Joints) -> Result<Joints, Unreachable> {
        solutions
            .iter()
            .filter_map(|s| self.unwrap_near(s, current))
            .map(|q| (self.travel_time_s(current, &q), q))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, q)| q)
            .ok_or(Unreachable::JointLimits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_configuration_matches_the_dh_table() {
        // All joints at zero: the arm lies along -x (a2 + a3), offset by d4 along -y... as the
        // DH product gives: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
        let t = UR10.forward(&[0.0; 6]);
        let p = t.translation.vector;
        assert!((p.x - (UR10.a2 + UR10.a3)).abs() < 1e-12, "{p}");
        assert!((p.y - -(UR10.d4 + UR10.d6)).abs() < 1e-12, "{p}");
        assert!((p.z - (UR10.d1 - UR10.d5)).abs() < 1e-12, "{p}");
    }

    #[test]
    fn a_continuous_step_on_the_start_joints_branch_is_the_nearest_solution() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let mut checked = 0;
        for _ in 0..500 {
            let q: Joints = std::array::from_fn(|_| rng.random_range(-PI..PI));
            // A small continuous step away from `q`.
            let step: Joints = std::array::from_fn(|_| rng.random_range(-0.02..0.02));
            let flange = UR10.forward(&std::array::from_fn(|j| q[j] + step[j]));
            let (Some(branch), Ok(all)) =
                (UR10.inverse_on_branch(&flange, &q), UR10.inverse(&flange))
            else {
                continue;
            };
            let nearest = UR10_LIMITS.nearest(&all, &q).expect("within the limits");
            let branch = UR10_LIMITS
                .unwrap_near(&branch, &q)
                .expect("within the limits");
            // A branch solution that jumps (next to a singular wrist both wrist signs look
            // near) is not taken: `ArmModel::solve_near` searches all eight then.
            if (0..6).any(|j| (branch[j] - q[j]).abs() > 0.1) {
                continue;
            }
            // As near as the nearest (at a straight elbow both elbow signs can tie).
            let time = |to: &Joints| UR10_LIMITS.travel_time_s(&q, to);
            assert!(
                time(&branch) <= time(&nearest) + 1e-12,
                "{q:?} {branch:?} {nearest:?}"
            );
            checked += 1;
        }
        assert!(checked > 400, "only {checked} continuous steps checked");
    }

    #[test]
    fn wrap_stays_in_half_open_interval() {
        for a in [-7.0, -PI, -1.0, 0.0, PI, 4.0, 13.0] {
            let w = wrap(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-12);
        }
    }
}
