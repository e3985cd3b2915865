//! The glove driven through ROS topics: commands go out as `gazegrammar_msgs/ActionCommand`,
//! the glove node's `gazegrammar_msgs/GloveState` comes back. Poll-driven like every
//! [`Glove`]: a poll at `t` takes the newest state stamped at or before `t`, and after a
//! command the glove counts as moving until a state stamped after the command arrives (the
//! glove node has seen it). The node and the engine share it through [`TopicGloveHandle`].

use std::cell::RefCell;
use std::rc::Rc;

use crate::engine::{Glove, GloveCommand, GloveError, GloveFault, GloveStatus};
use crate::perception::grasp::GloveReading;
use crate::ros2msg::gazegrammar_msgs::{self as gg, GloveState};
use crate::ros2msg::std_msgs::Header;

/// A glove command as the ROS message the glove node receives.
pub fn message(command: &GloveCommand, frame: &str) -> gg::ActionCommand {
    let (time_s, primitive, force) = match *command {
        GloveCommand::Close { time_s, force } => {
            (time_s, gg::ActionCommand::PRIMITIVE_GLOVE_CLOSE, force)
        }
        GloveCommand::Open { time_s } => (time_s, gg::ActionCommand::PRIMITIVE_GLOVE_OPEN, 0.0),
        GloveCommand::Hold { time_s } => (time_s, gg::ActionCommand::PRIMITIVE_GLOVE_HOLD, 0.0),
    };
    gg::ActionCommand {
        header: Header::at(time_s, frame),
        action: "glove".to_string(),
        primitive,
        force,
        ..Default::default()
    }
}

/// A glove state as the engine sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Received {
    time_s: f64,
    status: GloveStatus,
    reading: GloveReading,
}

#[derive(Debug, Default)]
struct Shared {
    received: Vec<Received>,
    polled: Option<Received>,
    commanded_s: Option<f64>,
    outbox: Vec<GloveCommand>,
}

/// The node's side of a [`TopicGlove`]: feed it states, take its commands.
#[derive(Clone, Debug, Default)]
pub struct TopicGloveHandle(Rc<RefCell<Shared>>);

/// A glove state that cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BadGloveState {
    /// A status the message type does not define.
    #[error("glove state: status {0} is not defined")]
    Status(u8),
    /// The reading's time is not finite.
    #[error("glove state: time {0} is not finite")]
    Time(f64),
}

/// How many received states are kept for polls that have not caught up.
const KEEP: usize = 64;

impl TopicGloveHandle {
    /// A glove state from the glove node.
    pub fn receive(&self, state: &GloveState) -> Result<f64, BadGloveState> {
        let status = match state.status {
            GloveState::STILL => GloveStatus::Still,
            GloveState::MOVING => GloveStatus::Moving,
            GloveState::FAULT_ACTUATOR => GloveStatus::Fault(GloveFault::Actuator),
            GloveState::FAULT_CONNECTION_LOST => GloveStatus::Fault(GloveFault::ConnectionLost),
            other => return Err(BadGloveState::Status(other)),
        };
        // The reading's session-clock seconds: exact where the stamp is rounded to whole
        // nanoseconds.
        let reading = GloveReading::from(&state.reading);
        let time_s = reading.time_s;
        if !time_s.is_finite() {
            return Err(BadGloveState::Time(time_s));
        }
        let mut shared = self.0.borrow_mut();
        shared.received.push(Received {
            time_s,
            status,
            reading,
        });
        shared
            .received
            .sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let excess = shared.received.len().saturating_sub(KEEP);
        shared.received.drain(..excess);
        Ok(time_s)
    }

    /// The commands issued since the last call.
    pub fn take_commands(&self) -> Vec<GloveCommand> {
        std::mem::take(&mut self.0.borrow_mut().outbox)
    }
}

/// The glove behind ROS topics.
#[derive(Debug)]
pub struct TopicGlove {
    shared: TopicGloveHandle,
}

impl TopicGlove {
    /// A glove and the handle the node keeps.
    pub fn new() -> (Self, TopicGloveHandle) {
        let handle = TopicGloveHandle::default();
        (
            TopicGlove {
                shared: handle.clone(),
            },
            handle,
        )
    }

    fn command(&mut self, command: GloveCommand, now_s: f64) -> Result<(), GloveError> {
        if let GloveStatus::Fault(f) = self.status() {
            return Err(GloveError::Faulted(f));
        }
        let mut shared = self.shared.0.borrow_mut();
        shared.commanded_s = Some(now_s);
        shared.outbox.push(command);
        Ok(())
    }
}

impl Glove for TopicGlove {
    fn close(&mut self, now_s: f64, force: f64) -> Result<(), GloveError> {
        if !(0.0..=1.0).contains(&force) {
            return Err(GloveError::InvalidForce(force));
        }
        self.command(
            GloveCommand::Close {
                time_s: now_s,
                force,
            },
            now_s,
        )
    }

    fn open(&mut self, now_s: f64) -> Result<(), GloveError> {
        self.command(GloveCommand::Open { time_s: now_s }, now_s)
    }

    /// Sent even to a faulted glove node: it may still hear it.
    fn hold(&mut self, now_s: f64) -> Result<(), GloveError> {
        let mut shared = self.shared.0.borrow_mut();
        shared.commanded_s = Some(now_s);
        shared.outbox.push(GloveCommand::Hold { time_s: now_s });
        Ok(())
    }

    fn poll(&mut self, now_s: f64) -> Result<GloveStatus, GloveError> {
        let mut shared = self.shared.0.borrow_mut();
        let newest = shared
            .received
            .iter()
            .rev()
            .find(|r| r.time_s <= now_s)
            .copied();
        if newest.is_some() {
            shared.polled = newest;
        }
        drop(shared);
        Ok(self.status())
    }

    fn reading(&self) -> GloveReading {
        self.shared.0.borrow().polled.map_or(
            GloveReading {
                time_s: 0.0,
                tendon_tension: 0.0,
                motor_voltage: 0.0,
                fingertip_force: [0.0; 3],
            },
            |r| r.reading,
        )
    }

    fn status(&self) -> GloveStatus {
        let shared = self.shared.0.borrow();
        match (shared.polled, shared.commanded_s) {
            (Some(r), _) if matches!(r.status, GloveStatus::Fault(_)) => r.status,
            (Some(r), Some(c)) if r.time_s > c => r.status,
            (Some(_), Some(_)) => GloveStatus::Moving,
            (Some(r), None) => r.status,
            (None, _) => GloveStatus::Fault(GloveFault::ConnectionLost),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(time_s: f64, status: u8, tension: f64) -> GloveState {
        GloveState {
            header: Header::at(time_s, "tool"),
            status,
            reading: gg::GloveReading {
                header: Header::at(time_s, "tool"),
                time_s,
                tendon_tension_n: tension,
                ..Default::default()
            },
        }
    }

    #[test]
    fn polls_take_the_newest_state_not_after_the_poll() {
        let (mut glove, handle) = TopicGlove::new();
        assert_eq!(
            glove.status(),
            GloveStatus::Fault(GloveFault::ConnectionLost)
        );
        handle.receive(&state(1.0, GloveState::STILL, 1.0)).unwrap();
        handle.receive(&state(2.0, GloveState::STILL, 2.0)).unwrap();
        assert_eq!(glove.poll(1.5), Ok(GloveStatus::Still));
        assert_eq!(glove.reading().tendon_tension, 1.0);
        glove.poll(2.0).unwrap();
        assert_eq!(glove.reading().tendon_tension, 2.0);
    }

    #[test]
    fn a_command_is_moving_until_the_glove_node_answers_after_it() {
        let (mut glove, handle) = TopicGlove::new();
        handle.receive(&state(1.0, GloveState::STILL, 0.0)).unwrap();
        glove.poll(1.0).unwrap();
        glove.close(1.0, 0.5).unwrap();
        assert_eq!(
            handle.take_commands(),
            vec![GloveCommand::Close {
                time_s: 1.0,
                force: 0.5
            }]
        );
        assert_eq!(glove.poll(1.0), Ok(GloveStatus::Moving));
        handle.receive(&state(1.1, GloveState::STILL, 3.0)).unwrap();
        assert_eq!(glove.poll(1.1), Ok(GloveStatus::Still));
        assert!(glove.close(1.2, 1.5).is_err());
    }

    #[test]
    fn undefined_status_and_faults() {
        let (mut glove, handle) = TopicGlove::new();
        assert_eq!(
            handle.receive(&state(1.0, 9, 0.0)),
            Err(BadGloveState::Status(9))
        );
        handle
            .receive(&state(1.0, GloveState::FAULT_ACTUATOR, 0.0))
            .unwrap();
        assert_eq!(
            glove.poll(1.0),
            Ok(GloveStatus::Fault(GloveFault::Actuator))
        );
        assert_eq!(
            glove.open(1.0),
            Err(GloveError::Faulted(GloveFault::Actuator))
        );
    }
}
