//! The node on DDS: one subscription or publisher per configured topic, a poll loop that
//! hands every message to the [`Bridge`] and publishes what it returns. Messages taken in one
//! wake-up are handed over in stamp order (camera info, depth, head pose, detections, glove
//! and arm state before the gaze sample of the same stamp), so a gaze sample meets the inputs
//! that were sent before it.

use std::time::Duration;

use ros2_client::dds::rustdds::mio1::{Events, Interest, Poll, Token};
use ros2_client::qos::{History, WhenFull};
use ros2_client::{MessageTypeName, Name, Node, Publisher, QosProfile, Subscription};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::ros2msg::Message;
use crate::ros2msg::gazegrammar_msgs as gg;
use crate::ros2msg::geometry_msgs::{PointStamped, PoseStamped};
use crate::ros2msg::sensor_msgs::{CameraInfo, Image};
use crate::ros2msg::std_msgs::{Bool, Empty, StringMsg};
use crate::ros2msg::tf2_msgs::TFMessage;
use crate::ros2msg::vision_msgs::Detection2DArray;
use crate::ros2msg::visualization_msgs::MarkerArray;
use crate::session::Recorder;

use super::bridge::{Bridge, Output};
use super::config::{Durability, NodeConfig, Reliability, TopicConfig};
use super::error::NodeError;
use super::participant::pinned_node;

/// The QoS profile of a configured topic.
pub fn qos(topic: &TopicConfig) -> QosProfile {
    let profile = QosProfile::publisher_default().history(History::KeepLast { depth: topic.depth });
    let profile = match topic.reliability {
        Reliability::Reliable => profile.reliability_reliable(WhenFull::DEFAULT),
        Reliability::BestEffort => profile.reliability_best_effort(),
    };
    profile.durability(match topic.durability {
        Durability::Volatile => ros2_client::qos::Durability::Volatile,
        Durability::TransientLocal => ros2_client::qos::Durability::TransientLocal,
    })
}

/// The absolute ROS name of a configured topic: `~/x` is in the node's private namespace.
pub fn topic_name(name: &str, node_fqn: &str) -> String {
    match name.strip_prefix("~/") {
        Some(rest) => format!("{}/{rest}", node_fqn.trim_end_matches('/')),
        None => name.to_string(),
    }
}

fn type_name<M: Message>() -> Result<MessageTypeName, NodeError> {
    let mut parts = M::TYPE_NAME.split('/');
    match (parts.next(), parts.next(), parts.next()) {
        (Some(package), Some("msg"), Some(name)) => Ok(MessageTypeName::new(package, name)),
        _ => Err(NodeError::Dds(format!("type name {}", M::TYPE_NAME))),
    }
}

fn dds_topic<M: Message>(
    node: &mut Node,
    topic: &TopicConfig,
) -> Result<ros2_client::dds::rustdds::Topic, NodeError> {
    let full = topic_name(&topic.name, &node.fully_qualified_name());
    let name =
        Name::parse(&full).map_err(|e| NodeError::Dds(format!("topic name `{full}`: {e:?}")))?;
    node.create_topic(&name, type_name::<M>()?, &qos(topic))
        .map_err(|e| NodeError::Dds(format!("topic `{full}`: {e:?}")))
}

fn subscribe<M: Message + DeserializeOwned + 'static>(
    node: &mut Node,
    topic: &TopicConfig,
) -> Result<Subscription<M>, NodeError> {
    let t = dds_topic::<M>(node, topic)?;
    node.create_subscription(&t, None)
        .map_err(|e| NodeError::Dds(format!("subscription `{}`: {e:?}", topic.name)))
}

fn advertise<M: Message + Serialize>(
    node: &mut Node,
    topic: &TopicConfig,
) -> Result<Publisher<M>, NodeError> {
    let t = dds_topic::<M>(node, topic)?;
    node.create_publisher(&t, None)
        .map_err(|e| NodeError::Dds(format!("publisher `{}`: {e:?}", topic.name)))
}

struct Inputs {
    gaze: Subscription<gg::GazeSample>,
    depth: Subscription<Image>,
    camera_info: Subscription<CameraInfo>,
    head_pose: Subscription<PoseStamped>,
    detections: Subscription<Detection2DArray>,
    glove_state: Subscription<gg::GloveState>,
    arm_state: Subscription<gg::ArmState>,
    reset: Subscription<Empty>,
    pause: Subscription<Bool>,
    reload: Subscription<StringMsg>,
    emergency_stop: Subscription<Empty>,
}

struct Outputs {
    gaze_point: Publisher<PointStamped>,
    observation: Publisher<gg::Observation>,
    intent: Publisher<gg::Observation>,
    state: Publisher<gg::RobotState>,
    events: Publisher<gg::EngineEvent>,
    markers: Publisher<MarkerArray>,
    tf: Publisher<TFMessage>,
    glove_command: Publisher<gg::ActionCommand>,
    arm_command: Publisher<gg::ActionCommand>,
}

/// A message taken from DDS, with its place in the hand-over order.
enum Incoming {
    CameraInfo(Box<CameraInfo>),
    Depth(Image),
    HeadPose(PoseStamped),
    Detections(Detection2DArray),
    GloveState(gg::GloveState),
    ArmState(gg::ArmState),
    Gaze(gg::GazeSample),
}

impl Incoming {
    fn key(&self) -> (f64, u8) {
        match self {
            Incoming::CameraInfo(m) => (m.header.stamp.seconds(), 0),
            Incoming::Depth(m) => (m.header.stamp.seconds(), 1),
            Incoming::HeadPose(m) => (m.header.stamp.seconds(), 2),
            Incoming::Detections(m) => (m.header.stamp.seconds(), 3),
            Incoming::GloveState(m) => (m.header.stamp.seconds(), 4),
            Incoming::ArmState(m) => (m.header.stamp.seconds(), 5),
            Incoming::Gaze(m) => (m.header.stamp.seconds(), 6),
        }
    }
}

/// What the node has done, for the operator and the tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Messages taken from DDS.
    pub received: u64,
    /// Messages that could not be read (bad CDR).
    pub unreadable: u64,
    /// Messages published.
    pub published: u64,
    /// Messages DDS would not send.
    pub unsent: u64,
}

/// The running node.
pub struct RosNode<R: Recorder> {
    bridge: Bridge<R>,
    inputs: Inputs,
    outputs: Outputs,
    poll: Poll,
    events: Events,
    counts: Counts,
    node: Node,
}

const WAKE: Token = Token(0);

impl<R: Recorder> RosNode<R> {
    /// Creates the participant (on the configured networks only), the node and every topic.
    pub fn new(config: &NodeConfig, bridge: Bridge<R>) -> Result<Self, NodeError> {
        let mut node = pinned_node(config)?;
        let t = &config.topics;
        let mut inputs = Inputs {
            gaze: subscribe(&mut node, &t.gaze)?,
            depth: subscribe(&mut node, &t.depth)?,
            camera_info: subscribe(&mut node, &t.camera_info)?,
            head_pose: subscribe(&mut node, &t.head_pose)?,
            detections: subscribe(&mut node, &t.detections)?,
            glove_state: subscribe(&mut node, &t.glove_state)?,
            arm_state: subscribe(&mut node, &t.arm_state)?,
            reset: subscribe(&mut node, &t.reset)?,
            pause: subscribe(&mut node, &t.pause)?,
            reload: subscribe(&mut node, &t.reload)?,
            emergency_stop: subscribe(&mut node, &t.emergency_stop)?,
        };
        let outputs = Outputs {
            gaze_point: advertise(&mut node, &t.gaze_point)?,
            observation: advertise(&mut node, &t.observation)?,
            intent: advertise(&mut node, &t.intent)?,
            state: advertise(&mut node, &t.state)?,
            events: advertise(&mut node, &t.events)?,
            markers: advertise(&mut node, &t.markers)?,
            tf: advertise(&mut node, &t.tf)?,
            glove_command: advertise(&mut node, &t.glove_command)?,
            arm_command: advertise(&mut node, &t.arm_command)?,
        };
        let poll = Poll::new().map_err(|e| NodeError::Dds(format!("poll: {e}")))?;
        let registry = poll.registry();
        let register = |source: &mut dyn ros2_client::dds::rustdds::mio1::event::Source| {
            registry
                .register(source, WAKE, Interest::READABLE)
                .map_err(|e| NodeError::Dds(format!("poll: {e}")))
        };
        register(&mut inputs.gaze)?;
        register(&mut inputs.depth)?;
        register(&mut inputs.camera_info)?;
        register(&mut inputs.head_pose)?;
        register(&mut inputs.detections)?;
        register(&mut inputs.glove_state)?;
        register(&mut inputs.arm_state)?;
        register(&mut inputs.reset)?;
        register(&mut inputs.pause)?;
        register(&mut inputs.reload)?;
        register(&mut inputs.emergency_stop)?;
        Ok(RosNode {
            bridge,
            inputs,
            outputs,
            poll,
            events: Events::with_capacity(64),
            counts: Counts::default(),
            node,
        })
    }

    /// The node's fully qualified name.
    pub fn name(&self) -> String {
        self.node.fully_qualified_name()
    }

    /// The bridge (the session, the machine).
    pub fn bridge(&self) -> &Bridge<R> {
        &self.bridge
    }

    /// What the node has done so far.
    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// Waits up to `timeout` for messages, hands over everything that arrived and publishes
    /// the results; returns how many messages were taken.
    pub fn spin_once(&mut self, timeout: Duration) -> Result<u64, NodeError> {
        self.poll
            .poll(&mut self.events, Some(timeout))
            .map_err(|e| NodeError::Dds(format!("poll: {e}")))?;
        let before = self.counts.received;
        let mut out = Vec::new();
        self.controls(&mut out);
        let mut batch = Vec::new();
        // Gaze first, then the rest: whatever was sent before a gaze sample is taken too.
        take_all(
            &self.inputs.gaze,
            &mut self.counts,
            &mut batch,
            Incoming::Gaze,
        );
        take_all(
            &self.inputs.camera_info,
            &mut self.counts,
            &mut batch,
            |m| Incoming::CameraInfo(Box::new(m)),
        );
        take_all(
            &self.inputs.depth,
            &mut self.counts,
            &mut batch,
            Incoming::Depth,
        );
        take_all(
            &self.inputs.head_pose,
            &mut self.counts,
            &mut batch,
            Incoming::HeadPose,
        );
        take_all(
            &self.inputs.detections,
            &mut self.counts,
            &mut batch,
            Incoming::Detections,
        );
        take_all(
            &self.inputs.glove_state,
            &mut self.counts,
            &mut batch,
            Incoming::GloveState,
        );
        take_all(
            &self.inputs.arm_state,
            &mut self.counts,
            &mut batch,
            Incoming::ArmState,
        );
        batch.sort_by(|a, b| {
            let (ta, pa) = a.key();
            let (tb, pb) = b.key();
            ta.total_cmp(&tb).then(pa.cmp(&pb))
        });
        for incoming in batch {
            match incoming {
                Incoming::CameraInfo(m) => self.bridge.on_camera_info(*m, &mut out),
                Incoming::Depth(m) => self.bridge.on_depth(m, &mut out),
                Incoming::HeadPose(m) => self.bridge.on_head_pose(&m, &mut out),
                Incoming::Detections(m) => self.bridge.on_detections(&m, &mut out),
                Incoming::GloveState(m) => self.bridge.on_glove_state(&m, &mut out),
                Incoming::ArmState(m) => self.bridge.on_arm_state(&m, &mut out),
                Incoming::Gaze(m) => self.bridge.on_gaze(&m, &mut out),
            }
            self.publish(&mut out);
        }
        self.publish(&mut out);
        Ok(self.counts.received - before)
    }

    fn controls(&mut self, out: &mut Vec<Output>) {
        let counts = &mut self.counts;
        let mut reset = Vec::new();
        take_all(&self.inputs.reset, counts, &mut reset, |_| ());
        let mut stop = Vec::new();
        take_all(&self.inputs.emergency_stop, counts, &mut stop, |_| ());
        let mut pause = Vec::new();
        take_all(&self.inputs.pause, counts, &mut pause, |m| m.data);
        let mut reload = Vec::new();
        take_all(&self.inputs.reload, counts, &mut reload, |m| m.data);
        for () in stop {
            self.bridge.on_emergency_stop(out);
        }
        for () in reset {
            self.bridge.on_reset(out);
        }
        for paused in pause {
            self.bridge.on_pause(paused, out);
        }
        for path in reload {
            self.bridge.on_reload(&path, out);
        }
    }

    fn publish(&mut self, out: &mut Vec<Output>) {
        for output in out.drain(..) {
            let o = &self.outputs;
            let sent = match output {
                Output::GazePoint(m) => o.gaze_point.publish(m).is_ok(),
                Output::Observation(m) => o.observation.publish(m).is_ok(),
                Output::Intent(m) => o.intent.publish(m).is_ok(),
                Output::State(m) => o.state.publish(m).is_ok(),
                Output::Event(m) => o.events.publish(m).is_ok(),
                Output::Markers(m) => o.markers.publish(m).is_ok(),
                Output::Tf(m) => o.tf.publish(m).is_ok(),
                Output::GloveCommand(m) => o.glove_command.publish(m).is_ok(),
                Output::ArmCommand(m) => o.arm_command.publish(m).is_ok(),
            };
            if sent {
                self.counts.published += 1;
            } else {
                self.counts.unsent += 1;
            }
        }
    }
}

fn take_all<M: DeserializeOwned + 'static, T>(
    subscription: &Subscription<M>,
    counts: &mut Counts,
    into: &mut Vec<T>,
    wrap: impl Fn(M) -> T,
) {
    loop {
        match subscription.take() {
            Ok(Some((message, _))) => {
                counts.received += 1;
                into.push(wrap(message));
            }
            Ok(None) => return,
            Err(_) => {
                counts.unreadable += 1;
                return;
            }
        }
    }
}
