//! Axis-aligned boxes in the robot base frame: the workspace and the keep-out zones.

use nalgebra::Vector3;

use crate::perception::frames::{Base, Point3};

/// An axis-aligned box in the base frame, closed (its faces belong to it). Metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The corner with the smallest coordinates.
    pub min: Point3<Base>,
    /// The corner with the largest coordinates.
    pub max: Point3<Base>,
}

impl Aabb {
    /// A box from two opposite corners in any order.
    pub fn new(a: Point3<Base>, b: Point3<Base>) -> Self {
        Aabb {
            min: Point3::from_vector(a.coords.inf(&b.coords)),
            max: Point3::from_vector(a.coords.sup(&b.coords)),
        }
    }

    /// True when every coordinate of both corners is finite and `min <= max`.
    pub fn is_valid(&self) -> bool {
        self.min.is_finite()
            && self.max.is_finite()
            && (0..3).all(|i| self.min.coords[i] <= self.max.coords[i])
    }

    /// True when the point is inside or on the box.
    pub fn contains(&self, p: &Point3<Base>) -> bool {
        (0..3).all(|i| self.min.coords[i] <= p.coords[i] && p.coords[i] <= self.max.coords[i])
    }

    /// True when the straight segment from `a` to `b` touches the box (slab method).
    pub fn intersects_segment(&self, a: &Point3<Base>, b: &Point3<Base>) -> bool {
        let d: Vector3<f64> = b.coords - a.coords;
        let (mut t_enter, mut t_exit) = (0.0_f64, 1.0_f64);
        for i in 0..3 {
            let (lo, hi, p) = (self.min.coords[i], self.max.coords[i], a.coords[i]);
            if d[i].abs() < 1e-15 {
                if p < lo || p > hi {
                    return false;
                }
                continue;
            }
            let (t1, t2) = ((lo - p) / d[i], (hi - p) / d[i]);
            t_enter = t_enter.max(t1.min(t2));
            t_exit = t_exit.min(t1.max(t2));
            if t_enter > t_exit {
                return false;
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Aabb {
        Aabb::new(Point3::new(1.0, 1.0, 1.0), Point3::new(0.0, 0.0, 0.0))
    }

    #[test]
    fn containment_is_closed() {
        let b = unit_box();
        assert!(b.contains(&Point3::new(0.0, 0.5, 1.0)));
        assert!(!b.contains(&Point3::new(-1e-9, 0.5, 0.5)));
    }

    #[test]
    fn segments_through_missing_and_inside() {
        let b = unit_box();
        let p = Point3::new;
        assert!(b.intersects_segment(&p(-1.0, 0.5, 0.5), &p(2.0, 0.5, 0.5)));
        assert!(b.intersects_segment(&p(0.2, 0.2, 0.2), &p(0.3, 0.3, 0.3)));
        assert!(!b.intersects_segment(&p(-1.0, 2.0, 0.5), &p(2.0, 2.0, 0.5)));
        assert!(!b.intersects_segment(&p(-1.0, 0.5, 0.5), &p(-0.5, 0.5, 0.5)));
        // Passes the corner diagonally outside.
        assert!(!b.intersects_segment(&p(1.5, 0.8, 0.5), &p(0.8, 1.5, 0.5)));
    }
}
