//! The DDS participant and ROS 2 node, restricted to the configured networks (loopback by
//! default): discovery, multicast and advertised locators use only those interfaces, and
//! same-host peers are found by unicast SPDP to 127.0.0.1.

use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::{Context, Node, NodeName, NodeOptions};

use super::config::NodeConfig;
use super::error::NodeError;

/// A ROS 2 node on a participant that uses only `config.dds.networks`.
pub fn pinned_node(config: &NodeConfig) -> Result<Node, NodeError> {
    let participant = DomainParticipantBuilder::new(config.dds.domain_id)
        .with_only_networks(config.dds.networks.iter().copied())
        .same_host_loopback(true)
        .build()
        .map_err(|e| NodeError::Dds(format!("participant: {e:?}")))?;
    let context = Context::from_domain_participant(participant)
        .map_err(|e| NodeError::Dds(format!("context: {e:?}")))?;
    let name = NodeName::new(&config.node.namespace, &config.node.name)
        .map_err(|e| NodeError::Dds(format!("node name: {e:?}")))?;
    context
        .new_node(
            name,
            NodeOptions::new()
                .enable_rosout(false)
                .start_parameter_services(false),
        )
        .map_err(|e| NodeError::Dds(format!("node: {e:?}")))
}
