//! Where the seated user's head and the glasses' camera are, and how the head moves: it
//! turns to an aim point (placing it at a chosen column of the image) and sways a little.
//! Also the fixed transforms of the set-up: camera -> head (the 3D-printed frame), and the
//! motion-capture world -> robot base.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::RngExt;
use rand_pcg::Pcg64;

use crate::perception::camera::{CameraModel, Distortion, FieldOfView, Intrinsics};
use crate::perception::frames::{Base, Camera, Head, Isometry, Point3, World};

/// The nominal position of the depth camera on the seated user's head, base frame, metres
/// (where the engine's default configuration seats its user).
pub const EYE_M: [f64; 3] = crate::engine::config::SEATED_EYE_M;

/// The glasses' depth camera (the scene image is aligned to it): an Intel RealSense D435
/// depth stream at 1280×720 with the datasheet field of view for the paper's method.
pub fn camera() -> CameraModel {
    let intrinsics = Intrinsics {
        width: 1280,
        height: 720,
        fx: 645.0,
        fy: 645.0,
        ppx: 637.5,
        ppy: 359.5,
    };
    // Valid by construction: positive focal lengths, no distortion.
    match CameraModel::new(intrinsics, Distortion::None) {
        Ok(model) => model.with_fov(FieldOfView {
            horizontal_rad: 87_f64.to_radians(),
            vertical_rad: 58_f64.to_radians(),
        }),
        Err(_) => unreachable!("the D435 intrinsics are valid"),
    }
}

/// The camera on the tracked rigid body: 3.5 cm above and 1.5 cm in front of its origin.
pub fn camera_to_head() -> Isometry<Camera, Head> {
    Isometry::from_parts(Vector3::new(0.0, -0.035, 0.015), UnitQuaternion::identity())
}

/// The robot base in the motion-capture world: the table corner is the world origin, the
/// base stands 1.2 m along x and 0.4 m along y from it on the 0.75 m high table, turned 90°.
pub fn base_to_world() -> Isometry<Base, World> {
    Isometry::from_parts(
        Vector3::new(1.2, 0.4, 0.75),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
    )
}

/// A camera orientation (camera axes in the base frame: x right, y down, z forward)
/// looking from `eye` at `aim`, turned so that `aim` appears at image column `u_px`.
pub fn look_at(
    eye: &Vector3<f64>,
    aim: &Vector3<f64>,
    camera: &CameraModel,
    u_px: f64,
) -> UnitQuaternion<f64> {
    let forward = (aim - eye).normalize();
    let right = forward.cross(&Vector3::z()).normalize();
    let down = forward.cross(&right);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[right, down, forward]));
    let k = camera.intrinsics();
    let alpha = ((u_px - k.ppx) / k.fx).atan();
    let turn = Rotation3::from_axis_angle(&Vector3::y_axis(), -alpha);
    UnitQuaternion::from_rotation_matrix(&(rotation * turn))
}

/// The head's rigid body at rest (at [`EYE_M`], looking at the grid's middle, no sway), base
/// frame: the pose the engine tests and benchmarks feed the safety layer.
pub fn head_at_rest() -> Isometry<Head, Base> {
    let eye = Vector3::from(EYE_M);
    let camera = camera();
    let look = look_at(
        &eye,
        &Vector3::new(0.58, 0.0, 0.0),
        &camera,
        camera.intrinsics().ppx,
    );
    let camera_to_base: Isometry<Camera, Base> = Isometry::from_parts(eye, look);
    camera_to_base * camera_to_head().inverse()
}

/// How the real set-up differs from what the session is told ([`camera_to_head`],
/// [`base_to_world`]): the calibrations' errors of [`super::budget`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigErrors {
    /// The true camera in the camera frame the rigid body implies.
    pub rigid_body: Isometry<Camera, Camera>,
    /// The base frame the world-to-robot calibration implies, relative to the true base.
    pub world_to_robot: Isometry<Base, Base>,
}

impl RigErrors {
    /// A set-up calibrated perfectly.
    pub fn none() -> Self {
        RigErrors {
            rigid_body: Isometry::identity(),
            world_to_robot: Isometry::identity(),
        }
    }
}

/// The user's head: where it aims now and its natural sway.
#[derive(Clone, Debug)]
pub struct SimHead {
    eye: Vector3<f64>,
    rotation: UnitQuaternion<f64>,
    sway_m: f64,
    phases: [f64; 6],
    errors: RigErrors,
}

impl SimHead {
    /// A head at the nominal position looking at the grid, swaying by `sway_m`, on a rig
    /// with `errors`.
    pub fn new(sway_m: f64, errors: RigErrors, rng: &mut Pcg64) -> Self {
        let eye = Vector3::from(EYE_M);
        let camera = camera();
        let rotation = look_at(
            &eye,
            &Vector3::new(0.58, 0.0, 0.0),
            &camera,
            camera.intrinsics().ppx,
        );
        SimHead {
            eye,
            rotation,
            sway_m,
            phases: std::array::from_fn(|_| rng.random_range(0.0..std::f64::consts::TAU)),
            errors,
        }
    }

    /// Where the camera is when the head does not sway, base frame, metres.
    pub fn eye(&self) -> Vector3<f64> {
        self.eye
    }

    /// Leans: the camera moves to `offset` from its nominal place (keeping its aim).
    pub fn lean(&mut self, offset: Vector3<f64>) {
        self.eye = Vector3::from(EYE_M) + offset;
    }

    /// Turns the head to put `aim` at column `u_px`.
    pub fn aim(&mut self, aim: &Point3<Base>, u_px: f64) {
        self.rotation = look_at(&self.eye, &aim.coords, &camera(), u_px);
    }

    /// The true camera pose in the base frame at `time_s` (aim plus sway).
    pub fn camera_to_base(&self, time_s: f64) -> Isometry<Camera, Base> {
        let p = &self.phases;
        let w = |f: f64, phase: f64| (std::f64::consts::TAU * f * time_s + phase).sin();
        let sway = Vector3::new(w(0.23, p[0]), w(0.17, p[1]), w(0.31, p[2])) * self.sway_m;
        // About 0.3° of rotation per 5 mm of sway.
        let angle = self.sway_m / 0.005 * 0.3_f64.to_radians();
        let wobble = UnitQuaternion::from_euler_angles(
            angle * w(0.19, p[3]),
            angle * w(0.27, p[4]),
            angle * 0.3 * w(0.11, p[5]),
        );
        Isometry::from_isometry(Isometry3::from_parts(
            Translation3::from(self.eye + sway),
            self.rotation * wobble,
        ))
    }

    /// The true head (rigid body) pose in the world at `time_s`: where the motion capture
    /// sees the rigid body, given where the camera really is.
    pub fn head_to_world(&self, time_s: f64) -> Isometry<Head, World> {
        let e = &self.errors;
        base_to_world()
            * e.world_to_robot
            * self.camera_to_base(time_s)
            * e.rigid_body
            * camera_to_head().inverse()
    }
}
