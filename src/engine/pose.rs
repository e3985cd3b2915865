//! A tool pose in the robot base frame: where the TCP is and how the tool is turned.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::perception::frames::{Base, Isometry, Point3, Tool};

/// The pose of the tool (the TCP) in the robot base frame. Positions in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The TCP position in the base frame.
    pub position: Point3<Base>,
    /// The tool's orientation: maps tool-frame directions to base-frame directions.
    pub rotation: UnitQuaternion<f64>,
}

impl Pose {
    /// A pose from a position and an orientation.
    pub fn new(position: Point3<Base>, rotation: UnitQuaternion<f64>) -> Self {
        Pose { position, rotation }
    }

    /// A pose from a position and an axis-angle rotation vector (radians), as URScript's
    /// `p[x, y, z, rx, ry, rz]`.
    pub fn from_rotation_vector(position: Point3<Base>, rotation_vector: Vector3<f64>) -> Self {
        Pose::new(position, UnitQuaternion::from_scaled_axis(rotation_vector))
    }

    /// The orientation as an axis-angle rotation vector (radians), angle in `0..=pi`.
    pub fn rotation_vector(&self) -> Vector3<f64> {
        self.rotation.scaled_axis()
    }

    /// The pose as a typed transform from the tool frame to the base frame.
    pub fn to_isometry(&self) -> Isometry<Tool, Base> {
        Isometry::from_isometry(self.to_nalgebra())
    }

    /// The pose from a typed transform from the tool frame to the base frame.
    pub fn from_isometry(iso: &Isometry<Tool, Base>) -> Self {
        Pose::from_nalgebra(&iso.iso)
    }

    /// The pose as a plain nalgebra isometry (tool to base).
    pub fn to_nalgebra(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position.coords), self.rotation)
    }

    /// The pose from a plain nalgebra isometry (tool to base).
    pub fn from_nalgebra(iso: &Isometry3<f64>) -> Self {
        Pose::new(Point3::from_vector(iso.translation.vector), iso.rotation)
    }

    /// True when every coordinate and every rotation component is finite.
    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.rotation.coords.iter().all(|c| c.is_finite())
    }

    /// Distance between the two TCP positions, metres.
    pub fn distance(&self, other: &Pose) -> f64 {
        self.position.distance(&other.position)
    }

    /// Angle of the rotation between the two orientations, radians in `0..=pi`.
    pub fn angle_to(&self, other: &Pose) -> f64 {
        self.rotation.angle_to(&other.rotation)
    }

    /// The same orientation at another position.
    pub fn with_position(&self, position: Point3<Base>) -> Pose {
        Pose::new(position, self.rotation)
    }

    /// The pose a fraction `u` (0..=1) of the way to `other`: straight line for the position,
    /// shortest-arc rotation for the orientation.
    pub fn interpolate(&self, other: &Pose, u: f64) -> Pose {
        let position = self.position.coords.lerp(&other.position.coords, u);
        let rotation = self
            .rotation
            .try_slerp(&other.rotation, u, 1e-12)
            .unwrap_or(other.rotation);
        Pose::new(Point3::from_vector(position), rotation)
    }

    /// The pose after rotating the tool by `angle_rad` about `axis` (tool frame) through the
    /// point `pivot` (tool frame, metres from the TCP).
    pub fn rotated_about(
        &self,
        pivot: &Vector3<f64>,
        axis: &Unit<Vector3<f64>>,
        angle_rad: f64,
    ) -> Pose {
        let turn = Isometry3::from_parts(
            Translation3::from(*pivot),
            UnitQuaternion::from_axis_angle(axis, angle_rad),
        ) * Translation3::from(-pivot);
        Pose::from_nalgebra(&(self.to_nalgebra() * turn))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn rotation_about_a_pivot_keeps_the_pivot_still() {
        let start =
            Pose::from_rotation_vector(Point3::new(0.5, 0.2, 0.3), Vector3::new(0.1, -0.4, 0.2));
        let pivot = Vector3::new(0.0, 0.05, 0.12);
        let axis = Vector3::x_axis();
        let end = start.rotated_about(&pivot, &axis, FRAC_PI_2);
        let before = start.to_nalgebra() * nalgebra::Point3::from(pivot);
        let after = end.to_nalgebra() * nalgebra::Point3::from(pivot);
        assert!((before - after).norm() < 1e-12);
        assert!((start.angle_to(&end) - FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn rotation_vector_round_trips() {
        let rv = Vector3::new(0.3, -1.2, 2.0);
        let pose = Pose::from_rotation_vector(Point3::new(1.0, 2.0, 3.0), rv);
        assert!((pose.rotation_vector() - rv).norm() < 1e-12);
        assert!(pose.is_finite());
        let bad = Pose::from_rotation_vector(Point3::new(f64::NAN, 0.0, 0.0), rv);
        assert!(!bad.is_finite());
    }
}
