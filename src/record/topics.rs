//! The channels of a recording: topic and ROS 2 type.

use crate::ros2msg::Message;
use crate::ros2msg::gazegrammar_msgs as gg;
use crate::ros2msg::geometry_msgs::{PointStamped, PoseStamped};
use crate::ros2msg::sensor_msgs::{CameraInfo, Image};
use crate::ros2msg::tf2_msgs::TFMessage;
use crate::ros2msg::vision_msgs::Detection2DArray;
use crate::ros2msg::visualization_msgs::MarkerArray;

/// Raw gaze samples.
pub const GAZE: &str = "/gaze/sample";
/// The depth around each gaze sample.
pub const DEPTH: &str = "/gaze/depth";
/// The 3D gaze point.
pub const GAZE_POINT: &str = "/gaze/point";
/// Head poses (for other tools).
pub const HEAD_POSE: &str = "/head/pose";
/// Head poses exactly as received (the replay's input).
pub const HEAD_POSE_RAW: &str = "/head/pose/raw";
/// Detector frames (centre and size, for other tools).
pub const DETECTIONS: &str = "/detections";
/// Detector frames exactly as reported (the replay's input).
pub const DETECTIONS_RAW: &str = "/detections/raw";
/// Observations and intent.
pub const OBSERVATION: &str = "/observation";
/// Grammar transitions taken.
pub const TRANSITION: &str = "/engine/transition";
/// Every engine event.
pub const EVENT: &str = "/engine/event";
/// Plan steps issued.
pub const ACTION_COMMAND: &str = "/action/command";
/// Plan steps ended.
pub const ACTION_RESULT: &str = "/action/result";
/// Each new glove reading (one per glove sample), stamped when sampled.
pub const GLOVE_READING: &str = "/glove/reading";
/// The classified grasp.
pub const GRASP_STATE: &str = "/glove/grasp";
/// The devices after each tick.
pub const ROBOT_STATE: &str = "/robot/state";
/// Faults, emergency stops and resets given to the session.
pub const OPERATOR_INPUT: &str = "/session/input";
/// The scene camera's calibration (once, at the start).
pub const CAMERA_INFO: &str = "/scene_camera/camera_info";
/// The moving frames.
pub const TF: &str = "/tf";
/// The fixed frames.
pub const TF_STATIC: &str = "/tf_static";
/// Objects, gaze ray and point, tool.
pub const MARKERS: &str = "/scene/markers";
/// Whole depth images, `16UC1` in millimetres (an option; as `realsense2_camera` names it).
pub const DEPTH_IMAGE: &str = "/camera/depth/image_rect_raw";
/// The depth images' calibration, with each image.
pub const DEPTH_CAMERA_INFO: &str = "/camera/depth/camera_info";

/// The channels a file has only when the session records them (the depth images); the
/// others are in every file, with or without messages.
pub const ON_DEMAND: [&str; 2] = [DEPTH_IMAGE, DEPTH_CAMERA_INFO];

/// Every channel: topic, schema name, schema text.
pub const ALL: [(&str, &str, &str); 22] = [
    channel::<gg::GazeSample>(GAZE),
    channel::<gg::DepthRoi>(DEPTH),
    channel::<PointStamped>(GAZE_POINT),
    channel::<PoseStamped>(HEAD_POSE),
    channel::<gg::HeadPose>(HEAD_POSE_RAW),
    channel::<Detection2DArray>(DETECTIONS),
    channel::<gg::Detections>(DETECTIONS_RAW),
    channel::<gg::Observation>(OBSERVATION),
    channel::<gg::Transition>(TRANSITION),
    channel::<gg::EngineEvent>(EVENT),
    channel::<gg::ActionCommand>(ACTION_COMMAND),
    channel::<gg::ActionResult>(ACTION_RESULT),
    channel::<gg::GloveReading>(GLOVE_READING),
    channel::<gg::GraspState>(GRASP_STATE),
    channel::<gg::RobotState>(ROBOT_STATE),
    channel::<gg::OperatorInput>(OPERATOR_INPUT),
    channel::<CameraInfo>(CAMERA_INFO),
    channel::<TFMessage>(TF),
    channel::<TFMessage>(TF_STATIC),
    channel::<MarkerArray>(MARKERS),
    channel::<Image>(DEPTH_IMAGE),
    channel::<CameraInfo>(DEPTH_CAMERA_INFO),
];

const fn channel<M: Message>(topic: &'static str) -> (&'static str, &'static str, &'static str) {
    (topic, M::TYPE_NAME, M::SCHEMA)
}

/// Calls the macro `$m` with every message type a recording holds (each once), as paths:
/// `$m!(GazeSample, …, CameraInfo)`. For code that dispatches on a channel's schema name,
/// e.g. `if schema == <T as Message>::TYPE_NAME { … }` for each type.
#[macro_export]
macro_rules! with_recorded_types {
    ($m:ident) => {
        $m!(
            $crate::ros2msg::gazegrammar_msgs::GazeSample,
            $crate::ros2msg::gazegrammar_msgs::DepthRoi,
            $crate::ros2msg::gazegrammar_msgs::HeadPose,
            $crate::ros2msg::gazegrammar_msgs::Detections,
            $crate::ros2msg::gazegrammar_msgs::Observation,
            $crate::ros2msg::gazegrammar_msgs::Transition,
            $crate::ros2msg::gazegrammar_msgs::EngineEvent,
            $crate::ros2msg::gazegrammar_msgs::ActionCommand,
            $crate::ros2msg::gazegrammar_msgs::ActionResult,
            $crate::ros2msg::gazegrammar_msgs::GloveReading,
            $crate::ros2msg::gazegrammar_msgs::GraspState,
            $crate::ros2msg::gazegrammar_msgs::RobotState,
            $crate::ros2msg::gazegrammar_msgs::OperatorInput,
            $crate::ros2msg::geometry_msgs::PointStamped,
            $crate::ros2msg::geometry_msgs::PoseStamped,
            $crate::ros2msg::vision_msgs::Detection2DArray,
            $crate::ros2msg::tf2_msgs::TFMessage,
            $crate::ros2msg::visualization_msgs::MarkerArray,
            $crate::ros2msg::sensor_msgs::CameraInfo,
            $crate::ros2msg::sensor_msgs::Image
        )
    };
}
