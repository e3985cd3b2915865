//! From a gaze pixel on the depth image, its depth and the head pose to a 3D gaze point in
//! the robot's base frame: camera -> head (the rigid body's offset to the camera) -> world
//! (motion capture) -> base (the world-to-base calibration).

use thiserror::Error;

use super::camera::{CameraModel, DeprojectError, Method, Pixel};
use super::depth::{DepthError, DepthImage, DepthWindow};
use super::frames::{Base, Camera, Head, Isometry, Point3, World};
use super::head_pose::{HeadTrack, PoseError};
use super::mapping::{ImageMap, MappingError};

/// Why a gaze sample gives no 3D point.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GazeError {
    /// No usable depth at the gaze pixel.
    #[error(transparent)]
    Depth(#[from] DepthError),
    /// The pixel and depth cannot be deprojected.
    #[error(transparent)]
    Deproject(#[from] DeprojectError),
    /// No usable head pose at the sample's time.
    #[error(transparent)]
    Pose(#[from] PoseError),
    /// The scene-camera pixel cannot be mapped to the depth image.
    #[error(transparent)]
    Mapping(#[from] MappingError),
}

/// The fixed parts of the chain: the depth camera's model and where it sits.
#[derive(Clone, Copy, Debug)]
pub struct GazeRig {
    /// The depth camera.
    pub camera: CameraModel,
    /// Deprojection method.
    pub method: Method,
    /// The camera's pose on the tracked rigid body (the 3D-printed frame on the glasses).
    pub camera_to_head: Isometry<Camera, Head>,
    /// The motion-capture world in the robot's base frame (from calibration).
    pub world_to_base: Isometry<World, Base>,
}

impl GazeRig {
    /// The gaze point in the base frame for a gaze pixel with depth `depth_m` and the head
    /// pose at the sample's time.
    #[inline]
    pub fn to_base(
        &self,
        pixel: Pixel,
        depth_m: f64,
        head_to_world: &Isometry<Head, World>,
    ) -> Result<Point3<Base>, GazeError> {
        let in_camera = self.camera.deproject_with(self.method, pixel, depth_m)?;
        Ok(self.world_to_base * (*head_to_world * (self.camera_to_head * in_camera)))
    }

    /// One gaze sample end to end: robust depth from the depth image, deprojection, the head
    /// pose interpolated to `time_s`, and the frame chain.
    pub fn gaze_point(
        &self,
        pixel: Pixel,
        time_s: f64,
        depth: &DepthImage<'_>,
        window: &DepthWindow,
        head: &HeadTrack,
    ) -> Result<Point3<Base>, GazeError> {
        let depth_m = depth.depth_at(pixel, window)?;
        let head_to_world = head.at(time_s)?;
        self.to_base(pixel, depth_m, &head_to_world)
    }

    /// [`GazeRig::gaze_point`] for a pixel of the eye tracker's scene camera, mapped to the
    /// depth image with the calibrated `scene_to_depth` map.
    pub fn gaze_point_from_scene(
        &self,
        scene_pixel: Pixel,
        scene_to_depth: &ImageMap,
        time_s: f64,
        depth: &DepthImage<'_>,
        window: &DepthWindow,
        head: &HeadTrack,
    ) -> Result<Point3<Base>, GazeError> {
        let pixel = scene_to_depth.apply(scene_pixel)?;
        self.gaze_point(pixel, time_s, depth, window, head)
    }
}
