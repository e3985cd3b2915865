//! The arm and the glove the node drives, as `devices` in the configuration chooses them:
//! the in-process twins, the built-in UR10 driver, or driver nodes behind ROS topics (with
//! the handles through which the node feeds their states and takes their commands).

use crate::drivers::sim::{SimArm, SimArmConfig, SimGlove, SimGloveConfig};
use crate::drivers::ur::arm::UrArm;
use crate::engine::kinematics::Joints;
use crate::engine::{
    AngularLimits, Arm, ArmError, ArmModel, ArmStatus, Glove, GloveError, GloveStatus,
    LinearLimits, Pose, ToolRotation,
};
use crate::perception::grasp::GloveReading;

use super::arm::{TopicArm, TopicArmHandle};
use super::config::{ArmDriver, GloveDriver, NodeConfig};
use super::error::NodeError;
use super::glove::{TopicGlove, TopicGloveHandle};

/// The arm the node drives (the engine wraps it in its `SafeArm`).
pub enum NodeArm {
    /// `drivers::sim`.
    Sim(Box<SimArm>),
    /// The built-in UR10 driver.
    Ur(Box<UrArm>),
    /// Over ROS topics.
    Topic(Box<TopicArm>),
}

impl NodeArm {
    fn inner(&self) -> &dyn Arm {
        match self {
            NodeArm::Sim(a) => a.as_ref(),
            NodeArm::Ur(a) => a.as_ref(),
            NodeArm::Topic(a) => a.as_ref(),
        }
    }
    fn inner_mut(&mut self) -> &mut dyn Arm {
        match self {
            NodeArm::Sim(a) => a.as_mut(),
            NodeArm::Ur(a) => a.as_mut(),
            NodeArm::Topic(a) => a.as_mut(),
        }
    }
}

impl Arm for NodeArm {
    fn move_linear(
        &mut self,
        now_s: f64,
        target: &Pose,
        limits: &LinearLimits,
    ) -> Result<(), ArmError> {
        self.inner_mut().move_linear(now_s, target, limits)
    }
    fn rotate_tool(
        &mut self,
        now_s: f64,
        rotation: &ToolRotation,
        limits: &AngularLimits,
    ) -> Result<(), ArmError> {
        self.inner_mut().rotate_tool(now_s, rotation, limits)
    }
    fn stop(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.inner_mut().stop(now_s)
    }
    fn poll(&mut self, now_s: f64) -> Result<ArmStatus, ArmError> {
        self.inner_mut().poll(now_s)
    }
    fn pose(&self) -> Pose {
        self.inner().pose()
    }
    fn status(&self) -> ArmStatus {
        self.inner().status()
    }
    fn model(&self) -> ArmModel {
        self.inner().model()
    }
    fn joints(&self) -> Joints {
        self.inner().joints()
    }
    fn clear_fault(&mut self, now_s: f64) -> Result<(), ArmError> {
        self.inner_mut().clear_fault(now_s)
    }
}

/// The glove the node drives.
#[derive(Debug)]
pub enum NodeGlove {
    /// `drivers::sim`.
    Sim(Box<SimGlove>),
    /// Over ROS topics.
    Topic(TopicGlove),
}

impl NodeGlove {
    fn inner(&self) -> &dyn Glove {
        match self {
            NodeGlove::Sim(g) => g.as_ref(),
            NodeGlove::Topic(g) => g,
        }
    }
    fn inner_mut(&mut self) -> &mut dyn Glove {
        match self {
            NodeGlove::Sim(g) => g.as_mut(),
            NodeGlove::Topic(g) => g,
        }
    }
}

impl Glove for NodeGlove {
    fn close(&mut self, now_s: f64, force: f64) -> Result<(), GloveError> {
        self.inner_mut().close(now_s, force)
    }
    fn open(&mut self, now_s: f64) -> Result<(), GloveError> {
        self.inner_mut().open(now_s)
    }
    fn hold(&mut self, now_s: f64) -> Result<(), GloveError> {
        self.inner_mut().hold(now_s)
    }
    fn poll(&mut self, now_s: f64) -> Result<GloveStatus, GloveError> {
        self.inner_mut().poll(now_s)
    }
    fn reading(&self) -> GloveReading {
        self.inner().reading()
    }
    fn status(&self) -> GloveStatus {
        self.inner().status()
    }
}

/// The devices of a configuration, and the handles of those behind topics.
pub struct NodeDevices {
    /// The arm.
    pub arm: NodeArm,
    /// The glove.
    pub glove: NodeGlove,
    /// The arm's handle when it is driven through topics.
    pub arm_topics: Option<TopicArmHandle>,
    /// The glove's handle when it is driven through topics.
    pub glove_topics: Option<TopicGloveHandle>,
}

impl NodeDevices {
    /// The devices `config.devices` names; `ur` connects to the controller of `config.ur`
    /// (and powers it up if configured).
    pub fn build(config: &NodeConfig) -> Result<Self, NodeError> {
        let (arm, arm_topics) = match config.devices.arm {
            ArmDriver::Sim => (
                NodeArm::Sim(Box::new(SimArm::new(SimArmConfig::default()))),
                None,
            ),
            ArmDriver::Ur => {
                let Some(ur) = &config.ur else {
                    return Err(NodeError::Arm(
                        "`devices.arm: ur` needs a `ur` section".into(),
                    ));
                };
                let mut arm = UrArm::connect(ur.driver_config(), 0.0)
                    .map_err(|e| NodeError::Arm(format!("UR controller at {}: {e}", ur.host)))?;
                if ur.power_up {
                    arm.power_up()
                        .map_err(|e| NodeError::Arm(format!("power up: {e}")))?;
                }
                (NodeArm::Ur(Box::new(arm)), None)
            }
            ArmDriver::Topics => {
                let stale_s = config.staleness_ms.arm * 1e-3;
                let (arm, handle) = TopicArm::new(SimArmConfig::default(), stale_s);
                (NodeArm::Topic(Box::new(arm)), Some(handle))
            }
        };
        let (glove, glove_topics) = match config.devices.glove {
            GloveDriver::Sim => (
                NodeGlove::Sim(Box::new(SimGlove::new(SimGloveConfig::default()))),
                None,
            ),
            GloveDriver::Topics => {
                let (glove, handle) = TopicGlove::new();
                (NodeGlove::Topic(glove), Some(handle))
            }
        };
        Ok(NodeDevices {
            arm,
            glove,
            arm_topics,
            glove_topics,
        })
    }
}
