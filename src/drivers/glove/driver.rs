//! The glove as a [`Glove`]: commands as lines, samples read on every poll. A bad line is
//! counted and dropped (it never becomes a reading); a lost transport is a fault.

use crate::engine::{Glove, GloveError, GloveFault, GloveStatus};
use crate::perception::grasp::GloveReading;

use super::transport::GloveTransport;
use super::wire::{GloveCommand, GloveLine};

/// A glove driver over any transport.
#[derive(Debug)]
pub struct GloveDriver<T: GloveTransport> {
    transport: T,
    reading: GloveReading,
    status: GloveStatus,
    bad_lines: u64,
}

impl<T: GloveTransport> GloveDriver<T> {
    /// A driver on a connected transport.
    pub fn new(transport: T) -> Self {
        GloveDriver {
            transport,
            reading: GloveReading {
                time_s: 0.0,
                tendon_tension: 0.0,
                motor_voltage: 0.0,
                fingertip_force: [0.0; 3],
            },
            status: GloveStatus::Still,
            bad_lines: 0,
        }
    }

    /// Lines refused so far.
    pub fn bad_lines(&self) -> u64 {
        self.bad_lines
    }

    fn command(&mut self, command: GloveCommand) -> Result<(), GloveError> {
        if let GloveStatus::Fault(f) = self.status {
            return Err(GloveError::Faulted(f));
        }
        self.transport.send_line(&command.line()).map_err(|e| {
            self.status = GloveStatus::Fault(GloveFault::ConnectionLost);
            GloveError::Connection(e.to_string())
        })?;
        self.status = GloveStatus::Moving;
        Ok(())
    }
}

impl<T: GloveTransport> Glove for GloveDriver<T> {
    fn close(&mut self, _now_s: f64, force: f64) -> Result<(), GloveError> {
        if !(0.0..=1.0).contains(&force) {
            return Err(GloveError::InvalidForce(force));
        }
        self.command(GloveCommand::Close(force))
    }

    fn open(&mut self, _now_s: f64) -> Result<(), GloveError> {
        self.command(GloveCommand::Open)
    }

    fn poll(&mut self, now_s: f64) -> Result<GloveStatus, GloveError> {
        if let GloveStatus::Fault(_) = self.status {
            return Ok(self.status);
        }
        let lines = match self.transport.read_lines() {
            Ok(lines) => lines,
            Err(e) => {
                self.status = GloveStatus::Fault(GloveFault::ConnectionLost);
                return Err(GloveError::Connection(e.to_string()));
            }
        };
        for line in lines {
            match GloveLine::parse(&line) {
                Ok(GloveLine::Sample(s)) => {
                    self.reading = GloveReading {
                        time_s: now_s,
                        tendon_tension: s.tension_n,
                        motor_voltage: s.voltage_v,
                        fingertip_force: s.forces_n,
                    };
                    self.status = if s.moving {
                        GloveStatus::Moving
                    } else {
                        GloveStatus::Still
                    };
                }
                Ok(GloveLine::Ack(_)) => {}
                Ok(GloveLine::Fault(_)) => self.status = GloveStatus::Fault(GloveFault::Actuator),
                Err(_) => self.bad_lines += 1,
            }
        }
        Ok(self.status)
    }

    fn reading(&self) -> GloveReading {
        self.reading
    }

    fn status(&self) -> GloveStatus {
        self.status
    }
}
