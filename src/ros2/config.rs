//! The node's configuration file (`config/ros2.yaml`): DDS domain and networks, topic names
//! and QoS, the grammar and catalogue, the fixed transforms of the set-up, the safety limits,
//! staleness limits, how the arm and glove are driven and the UR controller. Errors name file, line and column.

use std::collections::BTreeMap;
use std::net::IpAddr;
use std::path::Path;

use serde::Deserialize;
use thiserror::Error;

use crate::drivers::ur::arm::UrArmConfig;
pub use crate::machine::GrammarFiles;
use crate::perception::depth::{DepthError, DepthWindow};
use crate::perception::frames::{Base, Camera, Head, Isometry, World};
use crate::perception::grasp_classifier::GraspCalibration;
use crate::perception::observer::{ConfigError as ObserverConfigError, ObserverConfig};
use crate::perception::yaml::{YamlError, from_yaml};
use crate::session::setup::{EngineSetup, SetupError, Transform};

/// The whole node configuration.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeConfig {
    /// The ROS 2 node's name and namespace.
    #[serde(default)]
    pub node: NodeName,
    /// DDS domain and the networks DDS may use.
    #[serde(default)]
    pub dds: DdsConfig,
    /// The grammar, `objects.yaml` and `actions/` (relative to the configuration file).
    pub grammar: GrammarFiles,
    /// Topic names and QoS of everything the node reads and writes.
    #[serde(default)]
    pub topics: Topics,
    /// TF frame names used in the published messages.
    #[serde(default)]
    pub frames: FrameNames,
    /// Fixed transforms of the set-up.
    pub rig: RigConfig,
    /// The k×k depth window and valid depth range.
    #[serde(default)]
    pub depth: DepthConfig,
    /// How old the newest head pose, detector frame and glove reading may be at a gaze
    /// sample before new plans stop, milliseconds.
    #[serde(default)]
    pub staleness_ms: StalenessConfig,
    /// Context and intent (dwell, parts, tracking).
    #[serde(default)]
    pub gaze: ObserverConfig,
    /// The glove's grasp-state thresholds.
    pub grasp_calibration: GraspCalibration,
    /// The engine's safety limits, TCP offset, accelerations and tolerances.
    pub engine: EngineSetup,
    /// How the arm and the glove are driven.
    #[serde(default)]
    pub devices: Devices,
    /// The UR controller (`devices.arm: ur`).
    #[serde(default)]
    pub ur: Option<UrSection>,
    /// Refuse a grammar (at start and on reload) that has warnings, not only errors.
    #[serde(default)]
    pub deny_warnings: bool,
}

/// The node's name and namespace.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NodeName {
    /// The node name, e.g. `gazegrammar`.
    pub name: String,
    /// The namespace, e.g. `/`.
    pub namespace: String,
}

impl Default for NodeName {
    fn default() -> Self {
        NodeName {
            name: "gazegrammar".to_string(),
            namespace: "/".to_string(),
        }
    }
}

/// The DDS domain and the interfaces DDS may use.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DdsConfig {
    /// The DDS domain id (`ROS_DOMAIN_ID`).
    pub domain_id: u16,
    /// Only interfaces with these addresses are used for discovery, multicast and advertised
    /// locators. The default is loopback only; a lab network needs its interface address.
    pub networks: Vec<IpAddr>,
}

impl Default for DdsConfig {
    fn default() -> Self {
        DdsConfig {
            domain_id: 0,
            networks: vec![IpAddr::from([127, 0, 0, 1])],
        }
    }
}

/// Delivery guarantee of a topic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reliability {
    /// Lost samples are retransmitted.
    Reliable,
    /// Samples may be lost (sensor data).
    BestEffort,
}

/// Whether late joiners get earlier samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Durability {
    /// Only samples published while a subscription is alive.
    Volatile,
    /// Late joiners get the last `depth` samples (latched).
    TransientLocal,
}

/// One topic: its ROS name and QoS.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopicConfig {
    /// The ROS topic name, e.g. `/camera/depth/image_rect_raw`.
    pub name: String,
    /// Reliability (default reliable).
    #[serde(default = "reliable")]
    pub reliability: Reliability,
    /// Durability (default volatile).
    #[serde(default = "volatile")]
    pub durability: Durability,
    /// Keep-last history depth (default 10).
    #[serde(default = "ten")]
    pub depth: usize,
}

fn reliable() -> Reliability {
    Reliability::Reliable
}
fn volatile() -> Durability {
    Durability::Volatile
}
fn ten() -> usize {
    10
}

impl TopicConfig {
    /// A reliable, volatile topic with history depth 10.
    pub fn reliable(name: &str) -> Self {
        TopicConfig {
            name: name.to_string(),
            reliability: Reliability::Reliable,
            durability: Durability::Volatile,
            depth: 10,
        }
    }

    /// A best-effort topic (ROS's sensor-data QoS) with history depth 5.
    pub fn sensor(name: &str) -> Self {
        TopicConfig {
            reliability: Reliability::BestEffort,
            depth: 5,
            ..TopicConfig::reliable(name)
        }
    }

    /// A latched (transient-local) reliable topic with depth 1.
    pub fn latched(name: &str) -> Self {
        TopicConfig {
            durability: Durability::TransientLocal,
            depth: 1,
            ..TopicConfig::reliable(name)
        }
    }
}

/// Every topic the node reads or writes. Defaults follow `realsense2_camera` and common
/// mocap and detector nodes.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Topics {
    /// In: gaze samples (`gazegrammar_msgs/Gaze`).
    pub gaze: TopicConfig,
    /// In: the depth image aligned to the scene image (`sensor_msgs/Image`, 16UC1 or 32FC1).
    pub depth: TopicConfig,
    /// In: the depth camera's `sensor_msgs/CameraInfo` (its `roi` places a cropped image).
    pub camera_info: TopicConfig,
    /// In: the head pose (`geometry_msgs/PoseStamped`, world frame).
    pub head_pose: TopicConfig,
    /// In: detections (`vision_msgs/Detection2DArray`, scene image pixels).
    pub detections: TopicConfig,
    /// In: the glove's state (`gazegrammar_msgs/GloveState`).
    pub glove_state: TopicConfig,
    /// In: reset after an emergency stop or fault (`std_msgs/Empty`).
    pub reset: TopicConfig,
    /// In: pause (`true`) or resume (`false`) new plans (`std_msgs/Bool`).
    pub pause: TopicConfig,
    /// In: reload the grammar at this path, or the configured one if empty
    /// (`std_msgs/String`).
    pub reload: TopicConfig,
    /// In: emergency stop (`std_msgs/Empty`).
    pub emergency_stop: TopicConfig,
    /// Out: the 3D gaze point (`geometry_msgs/PointStamped`, base frame).
    pub gaze_point: TopicConfig,
    /// Out: the observation of every gaze sample.
    pub observation: TopicConfig,
    /// Out: intents (an observation whose dwell completed).
    pub intent: TopicConfig,
    /// Out: the grammar state, latched.
    pub state: TopicConfig,
    /// Out: every engine event and the node's own notices.
    pub events: TopicConfig,
    /// Out: `visualization_msgs/MarkerArray` for RViz and Foxglove.
    pub markers: TopicConfig,
    /// Out: `/tf` (`tf2_msgs/TFMessage`).
    pub tf: TopicConfig,
    /// Out: glove commands when the glove is driven through topics.
    pub glove_command: TopicConfig,
    /// In: the arm driver node's state (`gazegrammar_msgs/ArmState`), when the arm is driven
    /// through topics.
    pub arm_state: TopicConfig,
    /// Out: arm commands (`gazegrammar_msgs/ActionCommand`) when the arm is driven through
    /// topics.
    pub arm_command: TopicConfig,
}

impl Default for Topics {
    fn default() -> Self {
        Topics {
            gaze: TopicConfig::sensor("/gaze"),
            depth: TopicConfig::sensor("/camera/depth/image_rect_raw"),
            camera_info: TopicConfig::sensor("/camera/depth/camera_info"),
            head_pose: TopicConfig::sensor("/head/pose"),
            detections: TopicConfig::reliable("/detections"),
            glove_state: TopicConfig::reliable("/glove/state"),
            reset: TopicConfig::reliable("~/reset"),
            pause: TopicConfig::reliable("~/pause"),
            reload: TopicConfig::reliable("~/reload"),
            emergency_stop: TopicConfig::reliable("~/emergency_stop"),
            gaze_point: TopicConfig::reliable("~/gaze_point"),
            observation: TopicConfig::reliable("~/observation"),
            intent: TopicConfig::reliable("~/intent"),
            state: TopicConfig::latched("~/state"),
            events: TopicConfig::reliable("~/events"),
            markers: TopicConfig::reliable("~/markers"),
            tf: TopicConfig::reliable("/tf"),
            glove_command: TopicConfig::reliable("/glove/command"),
            arm_state: TopicConfig::reliable("/arm/state"),
            arm_command: TopicConfig::reliable("/arm/command"),
        }
    }
}

/// The TF frame names of the published messages.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrameNames {
    /// The robot base (gaze points, targets, markers).
    pub base: String,
    /// The motion-capture world.
    pub world: String,
    /// The tracked head.
    pub head: String,
}

impl Default for FrameNames {
    fn default() -> Self {
        FrameNames {
            base: "base".to_string(),
            world: "world".to_string(),
            head: "head".to_string(),
        }
    }
}

/// The fixed transforms of the set-up.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigConfig {
    /// The depth camera on the tracked head (camera → head).
    pub camera_to_head: Transform,
    /// The motion-capture world in the robot base (world → base).
    pub world_to_base: Transform,
}

impl RigConfig {
    /// The camera → head transform.
    pub fn camera_to_head(&self) -> Result<Isometry<Camera, Head>, SetupError> {
        self.camera_to_head.isometry("rig.camera_to_head")
    }

    /// The world → base transform.
    pub fn world_to_base(&self) -> Result<Isometry<World, Base>, SetupError> {
        self.world_to_base.isometry("rig.world_to_base")
    }
}

/// The depth window around the gaze pixel, and how gaze samples are paired with depth images.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DepthConfig {
    /// Window side, pixels (odd).
    pub window_px: usize,
    /// Nearest valid depth, metres.
    pub min_m: f64,
    /// Farthest valid depth, metres.
    pub max_m: f64,
    /// A gaze sample takes the depth image stamped nearest at or before it, at most this
    /// much earlier, milliseconds.
    pub tolerance_ms: f64,
    /// How long (in stamp time) a gaze sample waits for a depth image that may still come,
    /// milliseconds.
    pub wait_ms: f64,
}

impl Default for DepthConfig {
    fn default() -> Self {
        DepthConfig {
            window_px: 5,
            min_m: 0.1,
            max_m: 5.0,
            tolerance_ms: 50.0,
            wait_ms: 100.0,
        }
    }
}

impl DepthConfig {
    /// The depth window.
    pub fn window(&self) -> Result<DepthWindow, DepthError> {
        DepthWindow::new(self.window_px, self.min_m, self.max_m)
    }
}

/// Staleness limits, milliseconds.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StalenessConfig {
    /// The newest head pose.
    pub head_pose: f64,
    /// The newest detector frame.
    pub detections: f64,
    /// The newest glove state.
    pub glove: f64,
    /// The newest arm state (arm driven through topics); during a motion an older one is
    /// a lost arm and stops the plan.
    pub arm: f64,
}

impl Default for StalenessConfig {
    fn default() -> Self {
        StalenessConfig {
            head_pose: 100.0,
            detections: 500.0,
            glove: 250.0,
            arm: 100.0,
        }
    }
}

/// How the arm is driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmDriver {
    /// The in-process UR10 twin (`drivers::sim`).
    Sim,
    /// The built-in UR10 driver (`drivers::ur`: RTDE, URScript, dashboard) on the controller
    /// of the `ur` section.
    Ur,
    /// Commands out on `topics.arm_command`, the driver node's state in on
    /// `topics.arm_state`.
    Topics,
}

/// The UR controller the built-in driver connects to.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UrSection {
    /// The controller's address.
    pub host: IpAddr,
    /// RTDE port.
    #[serde(default = "rtde_port")]
    pub rtde_port: u16,
    /// Secondary (URScript) port.
    #[serde(default = "secondary_port")]
    pub secondary_port: u16,
    /// Dashboard port.
    #[serde(default = "dashboard_port")]
    pub dashboard_port: u16,
    /// RTDE output rate: 125 (CB3) or 500 (e-Series) Hz.
    #[serde(default = "rtde_hz")]
    pub frequency_hz: f64,
    /// Timeout of every connect and blocking read, milliseconds.
    #[serde(default = "io_timeout_ms")]
    pub io_timeout_ms: u64,
    /// The TCP offset from the flange `[x, y, z, rx, ry, rz]` (m, rad).
    #[serde(default)]
    pub tcp_offset: [f64; 6],
    /// Power the arm on and release the brakes through the dashboard at start.
    #[serde(default)]
    pub power_up: bool,
}

fn rtde_port() -> u16 {
    30004
}
fn secondary_port() -> u16 {
    30002
}
fn dashboard_port() -> u16 {
    29999
}
fn rtde_hz() -> f64 {
    125.0
}
fn io_timeout_ms() -> u64 {
    500
}

impl UrSection {
    /// The driver's configuration.
    pub fn driver_config(&self) -> UrArmConfig {
        let at = |port| std::net::SocketAddr::new(self.host, port);
        UrArmConfig {
            rtde: at(self.rtde_port),
            secondary: at(self.secondary_port),
            dashboard: at(self.dashboard_port),
            frequency_hz: self.frequency_hz,
            tcp_offset: self.tcp_offset,
            io_timeout: std::time::Duration::from_millis(self.io_timeout_ms),
            ..UrArmConfig::standard(self.host)
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        let invalid = |field, reason: &str| {
            Err(ConfigError::Invalid {
                field,
                reason: reason.to_string(),
            })
        };
        if ![125.0, 500.0].contains(&self.frequency_hz) {
            return invalid("ur.frequency_hz", "must be 125 (CB3) or 500 (e-Series)");
        }
        if self.io_timeout_ms == 0 {
            return invalid("ur.io_timeout_ms", "must be at least 1 ms");
        }
        if !self.tcp_offset.iter().all(|v| v.is_finite()) {
            return invalid("ur.tcp_offset", "needs finite numbers");
        }
        Ok(())
    }
}

/// How the glove is driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GloveDriver {
    /// The in-process simulated glove (`drivers::sim`).
    Sim,
    /// Commands out on `topics.glove_command`, sensor state in on `topics.glove_state`.
    Topics,
}

/// The arm and glove drivers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Devices {
    /// The arm.
    pub arm: ArmDriver,
    /// The glove.
    pub glove: GloveDriver,
}

impl Default for Devices {
    fn default() -> Self {
        Devices {
            arm: ArmDriver::Sim,
            glove: GloveDriver::Topics,
        }
    }
}

/// A configuration that cannot be used.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The file cannot be read.
    #[error("{path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// Malformed YAML or an unknown or mistyped field, with its line and column.
    #[error(transparent)]
    Yaml(#[from] YamlError),
    /// A value is out of range.
    #[error("`{field}`: {reason}")]
    Invalid {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The gaze section is out of range.
    #[error("`gaze`: {0}")]
    Gaze(#[from] ObserverConfigError),
    /// A transform (or another part the node shares with a session's set-up) cannot be used.
    #[error(transparent)]
    Setup(#[from] SetupError),
}

impl NodeConfig {
    /// Parses and checks a configuration; `path` names the file in errors and is the base
    /// of relative grammar paths.
    pub fn from_yaml(text: &str, path: &Path) -> Result<Self, ConfigError> {
        let mut config: NodeConfig = from_yaml(text, &path.display().to_string())?;
        if let Some(dir) = path.parent() {
            let files = &mut config.grammar;
            for file in [&mut files.grammar, &mut files.objects, &mut files.actions] {
                *file = dir.join(&*file);
            }
        }
        config.validate()?;
        Ok(config)
    }

    /// Reads and checks a configuration file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.display().to_string(),
            source,
        })?;
        NodeConfig::from_yaml(&text, path)
    }

    /// Checks the values serde cannot.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.gaze.validate()?;
        self.depth.window().map_err(|e| ConfigError::Invalid {
            field: "depth",
            reason: e.to_string(),
        })?;
        self.rig.camera_to_head()?;
        self.rig.world_to_base()?;
        let depth_times = [
            ("depth.tolerance_ms", self.depth.tolerance_ms),
            ("depth.wait_ms", self.depth.wait_ms),
        ];
        if let Some((field, _)) = depth_times
            .iter()
            .find(|(_, v)| !(v.is_finite() && (0.0..=10_000.0).contains(v)))
        {
            return Err(ConfigError::Invalid {
                field,
                reason: "must be 0 to 10000 milliseconds".to_string(),
            });
        }
        let limits = [
            ("staleness_ms.head_pose", self.staleness_ms.head_pose),
            ("staleness_ms.detections", self.staleness_ms.detections),
            ("staleness_ms.glove", self.staleness_ms.glove),
            ("staleness_ms.arm", self.staleness_ms.arm),
        ];
        if let Some((field, _)) = limits.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
            return Err(ConfigError::Invalid {
                field,
                reason: "must be a positive number of milliseconds".to_string(),
            });
        }
        match (self.devices.arm, &self.ur) {
            (ArmDriver::Ur, None) => {
                return Err(ConfigError::Invalid {
                    field: "ur",
                    reason: "`devices.arm: ur` needs a `ur` section with the controller's host"
                        .to_string(),
                });
            }
            (_, Some(ur)) => ur.validate()?,
            (_, None) => {}
        }
        if self.dds.networks.is_empty() {
            return Err(ConfigError::Invalid {
                field: "dds.networks",
                reason: "name at least one interface address (127.0.0.1 for loopback)".to_string(),
            });
        }
        let mut names = BTreeMap::new();
        for (field, topic) in self.topics.all() {
            if topic.name.is_empty() || topic.depth == 0 {
                return Err(ConfigError::Invalid {
                    field,
                    reason: "needs a topic name and a history depth of at least 1".to_string(),
                });
            }
            if let Some(other) = names.insert(topic.name.clone(), field) {
                return Err(ConfigError::Invalid {
                    field,
                    reason: format!("topic `{}` is also used by `{other}`", topic.name),
                });
            }
        }
        self.engine
            .engine_config()
            .validate()
            .map_err(|e| ConfigError::Invalid {
                field: "engine",
                reason: e.to_string(),
            })
    }
}

impl Topics {
    /// Every topic with its field name, to change.
    pub fn all_mut(&mut self) -> [(&'static str, &mut TopicConfig); 20] {
        [
            ("topics.gaze", &mut self.gaze),
            ("topics.depth", &mut self.depth),
            ("topics.camera_info", &mut self.camera_info),
            ("topics.head_pose", &mut self.head_pose),
            ("topics.detections", &mut self.detections),
            ("topics.glove_state", &mut self.glove_state),
            ("topics.reset", &mut self.reset),
            ("topics.pause", &mut self.pause),
            ("topics.reload", &mut self.reload),
            ("topics.emergency_stop", &mut self.emergency_stop),
            ("topics.gaze_point", &mut self.gaze_point),
            ("topics.observation", &mut self.observation),
            ("topics.intent", &mut self.intent),
            ("topics.state", &mut self.state),
            ("topics.events", &mut self.events),
            ("topics.markers", &mut self.markers),
            ("topics.tf", &mut self.tf),
            ("topics.glove_command", &mut self.glove_command),
            ("topics.arm_state", &mut self.arm_state),
            ("topics.arm_command", &mut self.arm_command),
        ]
    }

    /// Every topic with its field name.
    pub fn all(&self) -> [(&'static str, &TopicConfig); 20] {
        [
            ("topics.gaze", &self.gaze),
            ("topics.depth", &self.depth),
            ("topics.camera_info", &self.camera_info),
            ("topics.head_pose", &self.head_pose),
            ("topics.detections", &self.detections),
            ("topics.glove_state", &self.glove_state),
            ("topics.reset", &self.reset),
            ("topics.pause", &self.pause),
            ("topics.reload", &self.reload),
            ("topics.emergency_stop", &self.emergency_stop),
            ("topics.gaze_point", &self.gaze_point),
            ("topics.observation", &self.observation),
            ("topics.intent", &self.intent),
            ("topics.state", &self.state),
            ("topics.events", &self.events),
            ("topics.markers", &self.markers),
            ("topics.tf", &self.tf),
            ("topics.glove_command", &self.glove_command),
            ("topics.arm_state", &self.arm_state),
            ("topics.arm_command", &self.arm_command),
        ]
    }
}
