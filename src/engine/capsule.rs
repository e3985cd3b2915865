//! Capsules (a segment with a radius) and the distances the safety layer measures with them:
//! to a point, to another capsule, to a plane, and whether one comes near a box. Base frame,
//! metres.

use nalgebra::Vector3;

use super::zone::Aabb;

/// The points within `radius_m` of the segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// One end of the axis.
    pub a: Vector3<f64>,
    /// The other end.
    pub b: Vector3<f64>,
    /// The radius.
    pub radius_m: f64,
}

impl Capsule {
    /// A capsule from `a` to `b`.
    pub fn new(a: Vector3<f64>, b: Vector3<f64>, radius_m: f64) -> Self {
        Capsule { a, b, radius_m }
    }

    /// A ball (a capsule of zero length).
    pub fn ball(centre: Vector3<f64>, radius_m: f64) -> Self {
        Capsule::new(centre, centre, radius_m)
    }

    /// The point of the axis nearest `p`.
    pub fn nearest_on_axis(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let d = self.b - self.a;
        let len2 = d.norm_squared();
        if len2 < 1e-24 {
            return self.a;
        }
        let t = ((p - self.a).dot(&d) / len2).clamp(0.0, 1.0);
        self.a + d * t
    }

    /// Distance from the surface to `p` (negative inside).
    pub fn distance_to_point(&self, p: &Vector3<f64>) -> f64 {
        (p - self.nearest_on_axis(p)).norm() - self.radius_m
    }

    /// Distance between the two surfaces (negative when they overlap).
    pub fn distance_to(&self, other: &Capsule) -> f64 {
        segment_distance(&self.a, &self.b, &other.a, &other.b) - self.radius_m - other.radius_m
    }

    /// True when the two surfaces are closer than `distance_m`; two capsules whose bounding
    /// balls are that far apart are told apart without the segment distance.
    pub fn is_closer_than(&self, other: &Capsule, distance_m: f64) -> bool {
        let reach = |c: &Capsule| (c.b - c.a).norm() / 2.0 + c.radius_m;
        let centres = ((self.a + self.b) / 2.0 - (other.a + other.b) / 2.0).norm();
        centres - reach(self) - reach(other) < distance_m && self.distance_to(other) < distance_m
    }

    /// The smallest signed distance of the capsule's points to the plane through `point`
    /// with unit `normal` (positive on the side the normal points to).
    pub fn distance_to_plane(&self, point: &Vector3<f64>, normal: &Vector3<f64>) -> f64 {
        (self.a - point)
            .dot(normal)
            .min((self.b - point).dot(normal))
            - self.radius_m
    }

    /// True when some point of the capsule is within `clearance_m` of the box (tested against
    /// the box grown by radius + clearance, so near its edges and corners it errs toward
    /// "near").
    pub fn is_near_box(&self, zone: &Aabb, clearance_m: f64) -> bool {
        let grow = Vector3::repeat(self.radius_m + clearance_m);
        let grown = Aabb {
            min: crate::perception::frames::Point3::from_vector(zone.min.coords - grow),
            max: crate::perception::frames::Point3::from_vector(zone.max.coords + grow),
        };
        grown.intersects_segment(
            &crate::perception::frames::Point3::from_vector(self.a),
            &crate::perception::frames::Point3::from_vector(self.b),
        )
    }
}

/// The distance between the segments `p0 p1` and `q0 q1` (closest points by the clamped
/// parametric method).
pub fn segment_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    const TINY: f64 = 1e-24;
    let (s, t) = if a <= TINY && e <= TINY {
        (0.0, 0.0)
    } else if a <= TINY {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= TINY {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > TINY {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::frames::Point3;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn the_bounding_ball_shortcut_agrees_with_the_distance() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let mut point = || {
            v(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                0.0,
            )
        };
        let (mut near, mut far) = (0, 0);
        for _ in 0..2000 {
            let c = Capsule::new(point(), point(), 0.05);
            let d = Capsule::new(point(), point(), 0.1);
            for limit in [0.0, 0.05, 0.3] {
                let closer = c.distance_to(&d) < limit;
                assert_eq!(c.is_closer_than(&d, limit), closer, "{c:?} {d:?} {limit}");
                (near, far) = if closer {
                    (near + 1, far)
                } else {
                    (near, far + 1)
                };
            }
        }
        assert!(near > 500 && far > 500, "both answers tested: {near} {far}");
    }

    #[test]
    fn segment_distances_match_hand_computed_cases() {
        // Crossing at right angles 1 m apart.
        let d = segment_distance(
            &v(-1., 0., 0.),
            &v(1., 0., 0.),
            &v(0., -1., 1.),
            &v(0., 1., 1.),
        );
        assert!((d - 1.0).abs() < 1e-12);
        // Parallel, overlapping in x, 0.5 apart.
        let d = segment_distance(
            &v(0., 0., 0.),
            &v(1., 0., 0.),
            &v(0.5, 0.5, 0.),
            &v(2., 0.5, 0.),
        );
        assert!((d - 0.5).abs() < 1e-12);
        // End to end.
        let d = segment_distance(
            &v(0., 0., 0.),
            &v(1., 0., 0.),
            &v(2., 0., 0.),
            &v(3., 0., 0.),
        );
        assert!((d - 1.0).abs() < 1e-12);
        // A point and a segment.
        let d = segment_distance(
            &v(0., 2., 0.),
            &v(0., 2., 0.),
            &v(-1., 0., 0.),
            &v(1., 0., 0.),
        );
        assert!((d - 2.0).abs() < 1e-12);
    }

    #[test]
    fn capsules_measure_surfaces() {
        let c = Capsule::new(v(0., 0., 0.), v(0., 0., 1.), 0.1);
        assert!((c.distance_to_point(&v(0.5, 0., 0.5)) - 0.4).abs() < 1e-12);
        assert!((c.distance_to(&Capsule::ball(v(0., 0., 1.5), 0.2)) - 0.2).abs() < 1e-12);
        assert!((c.distance_to_plane(&v(0., 0., -0.3), &v(0., 0., 1.)) - 0.2).abs() < 1e-12);
        let zone = Aabb::new(Point3::new(0.3, -1., -1.), Point3::new(1., 1., 1.));
        assert!(c.is_near_box(&zone, 0.25));
        assert!(!c.is_near_box(&zone, 0.15));
    }
}
