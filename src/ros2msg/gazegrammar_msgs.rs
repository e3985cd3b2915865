//! `gazegrammar_msgs`: our own messages (definitions in `msg/gazegrammar_msgs/`).

use serde::{Deserialize, Serialize};

use super::geometry_msgs::{Point, Pose};
use super::message;
use super::sensor_msgs::Image;
use super::std_msgs::Header;

/// One eye-tracker sample on the scene image.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GazeSample {
    /// Sample time and the scene camera's frame.
    pub header: Header,
    /// The session clock's exact seconds (the stamp is this to the nanosecond).
    pub time_s: f64,
    /// Column, pixels from the left edge.
    pub x_px: f64,
    /// Row, pixels from the top edge.
    pub y_px: f64,
    /// Confidence, 0..=1.
    pub confidence: f64,
}
message!(
    GazeSample,
    "gazegrammar_msgs" / "GazeSample",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

/// The depth around a gaze sample.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DepthRoi {
    /// Sample time and the depth camera's frame.
    pub header: Header,
    /// Left column in the full image.
    pub x_offset: u32,
    /// Top row in the full image.
    pub y_offset: u32,
    /// Metres per count.
    pub unit_m: f64,
    /// The rectangle, `16UC1`.
    pub image: Image,
}
message!(
    DepthRoi,
    "gazegrammar_msgs" / "DepthRoi",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "sensor_msgs" / "Image"
);

/// What the engine sees for one gaze sample.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// Sample time; frame `base`.
    pub header: Header,
    /// Whether an object is gazed at.
    pub has_object: bool,
    /// Its track.
    pub track_id: u64,
    /// Its class index in `objects.yaml`.
    pub class_id: u32,
    /// Its class name.
    pub class_name: String,
    /// Its affordance bits.
    pub affordances: u64,
    /// [`Observation::REGION_LEFT`], ...
    pub region: u8,
    /// Whether `target` is set.
    pub has_target: bool,
    /// Where to reach, base frame, metres.
    pub target: Point,
    /// True where a dwell completes.
    pub intent: bool,
    /// Dwell progress, 0..=1.
    pub dwell: f64,
}
message!(
    Observation,
    "gazegrammar_msgs" / "Observation",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Point"
);

impl Observation {
    /// The left part of a box.
    pub const REGION_LEFT: u8 = 0;
    /// The middle part.
    pub const REGION_MIDDLE: u8 = 1;
    /// The right part: the intent region.
    pub const REGION_RIGHT: u8 = 2;
}

/// A grammar transition taken.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    /// When.
    pub header: Header,
    /// [`Transition::KIND_CHOSEN`] or [`Transition::KIND_RECOVERY`].
    pub kind: u8,
    /// Its index in the machine.
    pub transition_id: u32,
    /// The state it leaves.
    pub from_state: String,
    /// The state it enters.
    pub to_state: String,
    /// The source state's code.
    pub from_code: String,
    /// The target state's code.
    pub to_code: String,
    /// `intent`, `grasp_lost`, `action_failed` or `entry`.
    pub trigger: String,
    /// Its actions.
    pub actions: Vec<String>,
    /// `file:line:column` of its declaration.
    pub source: String,
}
message!(
    Transition,
    "gazegrammar_msgs" / "Transition",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

impl Transition {
    /// Chosen on an intent (or on entry).
    pub const KIND_CHOSEN: u8 = 0;
    /// A failure transition (`grasp_lost`, `action_failed`).
    pub const KIND_RECOVERY: u8 = 1;
}

/// One engine event.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EngineEvent {
    /// When.
    pub header: Header,
    /// The kind, e.g. `TransitionChosen`.
    pub kind: String,
    /// The machine's state after it.
    pub state: String,
    /// The event in words.
    pub text: String,
    /// Every field.
    pub detail: String,
}
message!(
    EngineEvent,
    "gazegrammar_msgs" / "EngineEvent",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

/// A plan step issued to a device.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ActionCommand {
    /// When; frame `base`.
    pub header: Header,
    /// Its index in the plan.
    pub step_index: u32,
    /// Its action.
    pub action: String,
    /// [`ActionCommand::PRIMITIVE_MOVE_LINEAR`], ...
    pub primitive: u8,
    /// End pose of an arm step.
    pub target: Pose,
    /// Speed limit (m/s or rad/s).
    pub speed: f64,
    /// Acceleration limit (m/s² or rad/s²).
    pub acceleration: f64,
    /// Glove force level.
    pub force: f64,
    /// Wait, seconds.
    pub duration_s: f64,
}
message!(
    ActionCommand,
    "gazegrammar_msgs" / "ActionCommand",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion"
);

impl ActionCommand {
    /// A straight tool move.
    pub const PRIMITIVE_MOVE_LINEAR: u8 = 0;
    /// A tool rotation.
    pub const PRIMITIVE_ROTATE_TOOL: u8 = 1;
    /// Close the glove.
    pub const PRIMITIVE_GLOVE_CLOSE: u8 = 2;
    /// Open the glove.
    pub const PRIMITIVE_GLOVE_OPEN: u8 = 3;
    /// Wait.
    pub const PRIMITIVE_WAIT: u8 = 4;
    /// Stop the arm (decelerating).
    pub const PRIMITIVE_ARM_STOP: u8 = 5;
    /// Hold the glove's fingers where they are.
    pub const PRIMITIVE_GLOVE_HOLD: u8 = 6;
}

/// An arm driver node's state (the arm driven through ROS topics).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ArmState {
    /// When, on the gaze samples' clock; frame `base`.
    pub header: Header,
    /// The TCP pose, base frame.
    pub tool: Pose,
    /// [`ArmState::STEADY`], ...
    pub status: u8,
    /// The fault's name when faulted.
    pub fault: String,
    /// The sequence number of the newest command taken (0 = none).
    pub step_index: u32,
}
message!(
    ArmState,
    "gazegrammar_msgs" / "ArmState",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion"
);

impl ArmState {
    /// At rest.
    pub const STEADY: u8 = 0;
    /// Executing a command.
    pub const MOVING: u8 = 1;
    /// Stopped by a fault.
    pub const FAULT: u8 = 2;
}

/// How a plan step ended.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ActionResult {
    /// When.
    pub header: Header,
    /// Its index in the plan.
    pub step_index: u32,
    /// Whether it finished.
    pub success: bool,
    /// Why not.
    pub failure: String,
}
message!(
    ActionResult,
    "gazegrammar_msgs" / "ActionResult",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

/// The glove's sensors.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GloveReading {
    /// When.
    pub header: Header,
    /// The session clock's exact seconds (the stamp is this to the nanosecond).
    pub time_s: f64,
    /// Tendon tension, N.
    pub tendon_tension_n: f64,
    /// Motor voltage, V.
    pub motor_voltage_v: f64,
    /// Fingertip forces, N: thumb, middle, ring.
    pub fingertip_force_n: [f64; 3],
}
message!(
    GloveReading,
    "gazegrammar_msgs" / "GloveReading",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

/// The classified grasp.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GraspState {
    /// When.
    pub header: Header,
    /// [`GraspState::OPEN`], ...
    pub state: u8,
}
message!(
    GraspState,
    "gazegrammar_msgs" / "GraspState",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

impl GraspState {
    /// Open.
    pub const OPEN: u8 = 0;
    /// Closed on an object.
    pub const CLOSED_HOLDING: u8 = 1;
    /// Closed on nothing.
    pub const CLOSED_EMPTY: u8 = 2;
}

/// The devices after a control-loop tick.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// When; frame `base`.
    pub header: Header,
    /// The session clock's exact seconds (the stamp is this to the nanosecond).
    pub time_s: f64,
    /// The TCP pose.
    pub tool: Pose,
    /// [`RobotState::ARM_STEADY`], ...
    pub arm_status: u8,
    /// The arm's fault.
    pub arm_fault: String,
    /// [`RobotState::GLOVE_STILL`], ...
    pub glove_status: u8,
    /// The glove's fault.
    pub glove_fault: String,
    /// The glove's reading at the tick's poll.
    pub glove: GloveReading,
    /// The machine's state.
    pub machine_state: String,
    /// Its code.
    pub machine_code: String,
}
message!(
    RobotState,
    "gazegrammar_msgs" / "RobotState",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion",
    "gazegrammar_msgs" / "GloveReading"
);

impl RobotState {
    /// At rest.
    pub const ARM_STEADY: u8 = 0;
    /// Moving.
    pub const ARM_MOVING: u8 = 1;
    /// Faulted.
    pub const ARM_FAULT: u8 = 2;
    /// Fingers still.
    pub const GLOVE_STILL: u8 = 0;
    /// Fingers moving.
    pub const GLOVE_MOVING: u8 = 1;
    /// Faulted.
    pub const GLOVE_FAULT: u8 = 2;
}

/// One detector box, exact corners.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    /// The detector's label.
    pub label: String,
    /// Confidence, 0..=1.
    pub confidence: f64,
    /// Left, pixels.
    pub x_min_px: f64,
    /// Top, pixels.
    pub y_min_px: f64,
    /// Right, pixels.
    pub x_max_px: f64,
    /// Bottom, pixels.
    pub y_max_px: f64,
}
message!(Detection, "gazegrammar_msgs" / "Detection");

/// A detector frame, exact.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Detections {
    /// Capture time and the scene camera's frame.
    pub header: Header,
    /// The session clock's exact seconds (the stamp is this to the nanosecond).
    pub time_s: f64,
    /// The boxes.
    pub detections: Vec<Detection>,
}
message!(
    Detections,
    "gazegrammar_msgs" / "Detections",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "gazegrammar_msgs" / "Detection"
);

/// A head pose, exact.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HeadPose {
    /// Capture time; frame `world`.
    pub header: Header,
    /// The session clock's exact seconds (the stamp is this to the nanosecond).
    pub time_s: f64,
    /// The pose in the world.
    pub pose: Pose,
    /// Whether the tracker saw the body.
    pub tracked: bool,
}
message!(
    HeadPose,
    "gazegrammar_msgs" / "HeadPose",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "geometry_msgs" / "Pose",
    "geometry_msgs" / "Point",
    "geometry_msgs" / "Quaternion"
);

/// A fault, emergency stop or reset given to the engine.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OperatorInput {
    /// When.
    pub header: Header,
    /// The session clock's exact seconds (the stamp is this to the nanosecond).
    pub time_s: f64,
    /// [`OperatorInput::FAULT`], ...
    pub kind: u8,
    /// What happened, for a fault.
    pub reason: String,
}
message!(
    OperatorInput,
    "gazegrammar_msgs" / "OperatorInput",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time"
);

impl OperatorInput {
    /// A fault the controller detected.
    pub const FAULT: u8 = 0;
    /// The emergency stop.
    pub const EMERGENCY_STOP: u8 = 1;
    /// A reset by the operator.
    pub const RESET: u8 = 2;
}

/// A glove node's state: its status and sensors.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GloveState {
    /// When; frame `tool`.
    pub header: Header,
    /// [`GloveState::STILL`], ...
    pub status: u8,
    /// The sensors.
    pub reading: GloveReading,
}
message!(
    GloveState,
    "gazegrammar_msgs" / "GloveState",
    "std_msgs" / "Header",
    "builtin_interfaces" / "Time",
    "gazegrammar_msgs" / "GloveReading"
);

impl GloveState {
    /// The fingers are not moving.
    pub const STILL: u8 = 0;
    /// The fingers are closing or opening.
    pub const MOVING: u8 = 1;
    /// A motor or tendon fault.
    pub const FAULT_ACTUATOR: u8 = 2;
    /// The glove node lost its glove.
    pub const FAULT_CONNECTION_LOST: u8 = 3;
}
