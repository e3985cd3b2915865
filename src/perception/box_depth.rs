//! The depth fallback for a gazed object whose gaze point has no depth: the 3D point at the
//! centre of the object's box, through the 3D gaze chain (depth image, head pose, frames).

use super::depth::{DepthImage, DepthWindow};
use super::frames::{Base, Point3};
use super::gaze3d::GazeRig;
use super::head_pose::HeadTrack;
use super::mapping::ImageMap;
use super::observer::DepthFallback;
use super::tracking::Track;

/// Everything the 3D gaze chain needs for one depth frame.
#[derive(Clone, Copy)]
pub struct BoxDepth<'a> {
    /// The depth camera and where it sits.
    pub rig: &'a GazeRig,
    /// Scene-camera pixels to depth-image pixels.
    pub scene_to_depth: &'a ImageMap,
    /// The current depth image.
    pub depth: &'a DepthImage<'a>,
    /// The robust-depth window around a pixel.
    pub window: &'a DepthWindow,
    /// Head poses over time.
    pub head: &'a HeadTrack,
}

impl DepthFallback for BoxDepth<'_> {
    /// The box centre's 3D point, `None` when it has no usable depth or head pose.
    fn target_of(&self, time_s: f64, track: &Track) -> Option<Point3<Base>> {
        self.rig
            .gaze_point_from_scene(
                track.bbox.centre().to_camera_pixel(),
                self.scene_to_depth,
                time_s,
                self.depth,
                self.window,
                self.head,
            )
            .ok()
    }
}
