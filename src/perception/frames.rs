//! Typed coordinate frames: a point knows its frame, a transform knows the two frames it
//! joins, so a camera-frame point cannot be used as a robot-base point by mistake.
//!
//! Units are SI: metres for positions.
//!
//! Mixing frames does not compile:
//!
//! ```compile_fail
//! use gazegrammar::perception::frames::{Base, Camera, Isometry, Point3, World};
//! let in_camera = Point3::<Camera>::new(0.0, 0.0, 1.0);
//! let world_to_base = Isometry::<World, Base>::identity();
//! let _ = world_to_base * in_camera; // a camera point is not a world point
//! ```

use std::fmt;
use std::marker::PhantomData;
use std::ops::Mul;

use nalgebra::{Isometry3, Point3 as NPoint3, UnitQuaternion, Vector3 as NVector3};

/// A named coordinate frame (a zero-sized marker type).
pub trait Frame: Copy + Default + fmt::Debug + PartialEq + 'static {
    /// The frame's name, for messages and recordings.
    const NAME: &'static str;
}

macro_rules! frame {
    ($(#[$doc:meta])* $name:ident, $text:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct $name;
        impl Frame for $name {
            const NAME: &'static str = $text;
        }
    };
}

frame!(
    /// The depth camera on the glasses (x right, y down, z forward, as RealSense).
    Camera,
    "camera"
);
frame!(
    /// The tracked rigid body on the user's head.
    Head,
    "head"
);
frame!(
    /// The motion-capture world.
    World,
    "world"
);
frame!(
    /// The robot's base.
    Base,
    "base"
);
frame!(
    /// The robot's tool (flange plus the configured TCP).
    Tool,
    "tool"
);
frame!(
    /// The eye tracker's scene camera (x right, y down, z forward).
    Scene,
    "scene"
);

/// A point in frame `F`, in metres.
#[derive(Clone, Copy, PartialEq)]
pub struct Point3<F: Frame> {
    /// Coordinates in metres.
    pub coords: NVector3<f64>,
    frame: PhantomData<F>,
}

impl<F: Frame> fmt::Debug for Point3<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Point3<{}>({}, {}, {})",
            F::NAME,
            self.coords.x,
            self.coords.y,
            self.coords.z
        )
    }
}

impl<F: Frame> Point3<F> {
    /// A point from coordinates in metres.
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Point3::from_vector(NVector3::new(x, y, z))
    }

    /// A point from a coordinate vector in metres.
    pub fn from_vector(coords: NVector3<f64>) -> Self {
        Point3 {
            coords,
            frame: PhantomData,
        }
    }

    /// The origin of the frame.
    pub fn origin() -> Self {
        Point3::new(0.0, 0.0, 0.0)
    }

    /// x in metres.
    pub fn x(&self) -> f64 {
        self.coords.x
    }

    /// y in metres.
    pub fn y(&self) -> f64 {
        self.coords.y
    }

    /// z in metres.
    pub fn z(&self) -> f64 {
        self.coords.z
    }

    /// True when every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.coords.iter().all(|c| c.is_finite())
    }

    /// Euclidean distance to another point of the same frame, metres.
    pub fn distance(&self, other: &Point3<F>) -> f64 {
        (self.coords - other.coords).norm()
    }
}

/// A displacement (free vector) in frame `F`, in metres; unlike a point it ignores translation.
#[derive(Clone, Copy, PartialEq)]
pub struct Vector3<F: Frame> {
    /// Components in metres.
    pub coords: NVector3<f64>,
    frame: PhantomData<F>,
}

impl<F: Frame> fmt::Debug for Vector3<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Vector3<{}>({}, {}, {})",
            F::NAME,
            self.coords.x,
            self.coords.y,
            self.coords.z
        )
    }
}

impl<F: Frame> Vector3<F> {
    /// A vector from components in metres.
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Vector3::from_vector(NVector3::new(x, y, z))
    }

    /// A vector from a nalgebra vector in metres.
    pub fn from_vector(coords: NVector3<f64>) -> Self {
        Vector3 {
            coords,
            frame: PhantomData,
        }
    }

    /// Length in metres.
    pub fn norm(&self) -> f64 {
        self.coords.norm()
    }
}

impl<F: Frame> std::ops::Sub for Point3<F> {
    type Output = Vector3<F>;
    fn sub(self, rhs: Point3<F>) -> Vector3<F> {
        Vector3::from_vector(self.coords - rhs.coords)
    }
}

impl<F: Frame> std::ops::Add<Vector3<F>> for Point3<F> {
    type Output = Point3<F>;
    fn add(self, rhs: Vector3<F>) -> Point3<F> {
        Point3::from_vector(self.coords + rhs.coords)
    }
}

impl<F: Frame> std::ops::Sub<Vector3<F>> for Point3<F> {
    type Output = Point3<F>;
    fn sub(self, rhs: Vector3<F>) -> Point3<F> {
        Point3::from_vector(self.coords - rhs.coords)
    }
}

/// A rigid transform that maps points in frame `From` to frame `To`
/// (the pose of `From` expressed in `To`).
#[derive(Clone, Copy, PartialEq)]
pub struct Isometry<From: Frame, To: Frame> {
    /// The underlying rotation + translation (metres).
    pub iso: Isometry3<f64>,
    frames: PhantomData<(From, To)>,
}

impl<From: Frame, To: Frame> fmt::Debug for Isometry<From, To> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Isometry<{}, {}>({:?})", From::NAME, To::NAME, self.iso)
    }
}

impl<From: Frame, To: Frame> Isometry<From, To> {
    /// Wraps a nalgebra isometry that maps `From` coordinates to `To` coordinates.
    pub fn from_isometry(iso: Isometry3<f64>) -> Self {
        Isometry {
            iso,
            frames: PhantomData,
        }
    }

    /// From a translation (metres) and a rotation.
    pub fn from_parts(translation: NVector3<f64>, rotation: UnitQuaternion<f64>) -> Self {
        Isometry::from_isometry(Isometry3::from_parts(translation.into(), rotation))
    }

    /// The identity (the two frames coincide).
    pub fn identity() -> Self {
        Isometry::from_isometry(Isometry3::identity())
    }

    /// The inverse transform, `To` to `From`.
    pub fn inverse(&self) -> Isometry<To, From> {
        Isometry::from_isometry(self.iso.inverse())
    }

    /// Maps a point.
    pub fn transform(&self, p: &Point3<From>) -> Point3<To> {
        Point3::from_vector(self.iso.transform_point(&NPoint3::from(p.coords)).coords)
    }

    /// Maps a free vector (rotation only).
    pub fn transform_vector(&self, v: &Vector3<From>) -> Vector3<To> {
        Vector3::from_vector(self.iso.rotation * v.coords)
    }

    /// The translation part: the origin of `From` expressed in `To`, metres.
    pub fn translation(&self) -> NVector3<f64> {
        self.iso.translation.vector
    }

    /// The rotation part.
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        self.iso.rotation
    }
}

impl<From: Frame, To: Frame> Mul<Point3<From>> for Isometry<From, To> {
    type Output = Point3<To>;
    fn mul(self, p: Point3<From>) -> Point3<To> {
        self.transform(&p)
    }
}

impl<A: Frame, B: Frame, C: Frame> Mul<Isometry<A, B>> for Isometry<B, C> {
    type Output = Isometry<A, C>;
    fn mul(self, rhs: Isometry<A, B>) -> Isometry<A, C> {
        Isometry::from_isometry(self.iso * rhs.iso)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn composition_follows_frames() {
        let camera_to_head: Isometry<Camera, Head> =
            Isometry::from_parts(NVector3::new(0.0, 0.0, 0.1), UnitQuaternion::identity());
        let head_to_world: Isometry<Head, World> = Isometry::from_parts(
            NVector3::new(1.0, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        );
        let camera_to_world: Isometry<Camera, World> = head_to_world * camera_to_head;
        let p = camera_to_world * Point3::<Camera>::new(1.0, 0.0, 0.0);
        assert!((p.coords - NVector3::new(1.0, 1.0, 0.1)).norm() < 1e-12);
        let back = camera_to_world.inverse() * p;
        assert!((back.coords - NVector3::new(1.0, 0.0, 0.0)).norm() < 1e-12);
    }
}
