//! The glove as a [`Glove`]: commands as lines, samples read on every poll. A bad line is
//! counted and dropped (it never becomes a reading); a lost transport is a fault. Both sides
//! watch each other: the driver sends a line (a command or `ALIVE`) at every poll at least
//! every [`GloveDriverConfig::keep_alive_s`], so the glove stops on its own when the host
//! falls silent; and no valid sample for [`GloveDriverConfig::silence_s`] (a dead link, or
//! only garbage) faults the driver, which then tells the glove to hold.

use crate::engine::{Glove, GloveError, GloveFault, GloveStatus};
use crate::perception::grasp::GloveReading;

use super::transport::GloveTransport;
use super::wire::{GloveCommand, GloveLine};

/// The driver's timing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GloveDriverConfig {
    /// A poll sends `ALIVE` when nothing was sent for this long, seconds (well under the
    /// glove's own `HOST_SILENCE_MS`).
    pub keep_alive_s: f64,
    /// No valid sample for this long is a lost link, seconds (the glove sends 50 a second).
    pub silence_s: f64,
}

impl Default for GloveDriverConfig {
    fn default() -> Self {
        GloveDriverConfig {
            keep_alive_s: 0.02,
            silence_s: 0.1,
        }
    }
}

/// A glove driver over any transport.
#[derive(Debug)]
pub struct GloveDriver<T: GloveTransport> {
    transport: T,
    config: GloveDriverConfig,
    reading: GloveReading,
    status: GloveStatus,
    bad_lines: u64,
    /// When the last valid sample arrived (or the first poll, before any), seconds.
    heard_s: Option<f64>,
    sent_s: Option<f64>,
}

impl<T: GloveTransport> GloveDriver<T> {
    /// A driver on a connected transport, with the default timing.
    pub fn new(transport: T) -> Self {
        GloveDriver::with_config(transport, GloveDriverConfig::default())
    }

    /// A driver on a connected transport.
    pub fn with_config(transport: T, config: GloveDriverConfig) -> Self {
        GloveDriver {
            transport,
            config,
            reading: GloveReading {
                time_s: 0.0,
                tendon_tension: 0.0,
                motor_voltage: 0.0,
                fingertip_force: [0.0; 3],
            },
            status: GloveStatus::Still,
            bad_lines: 0,
            heard_s: None,
            sent_s: None,
        }
    }

    /// Lines refused so far.
    pub fn bad_lines(&self) -> u64 {
        self.bad_lines
    }

    fn send(&mut self, now_s: f64, command: GloveCommand) -> Result<(), GloveError> {
        self.transport.send_line(&command.line()).map_err(|e| {
            self.status = GloveStatus::Fault(GloveFault::ConnectionLost);
            GloveError::Connection(e.to_string())
        })?;
        self.sent_s = Some(now_s);
        Ok(())
    }

    fn command(&mut self, now_s: f64, command: GloveCommand) -> Result<(), GloveError> {
        if let GloveStatus::Fault(f) = self.status {
            return Err(GloveError::Faulted(f));
        }
        self.send(now_s, command)?;
        self.status = GloveStatus::Moving;
        Ok(())
    }

    /// Latches a lost link and tells the glove to hold, as far as it can still hear.
    fn lose(&mut self, now_s: f64) {
        self.status = GloveStatus::Fault(GloveFault::ConnectionLost);
        let _ = self.send(now_s, GloveCommand::Hold);
    }
}

impl<T: GloveTransport> Glove for GloveDriver<T> {
    fn close(&mut self, now_s: f64, force: f64) -> Result<(), GloveError> {
        if !(0.0..=1.0).contains(&force) {
            return Err(GloveError::InvalidForce(force));
        }
        self.command(now_s, GloveCommand::Close(force))
    }

    fn open(&mut self, now_s: f64) -> Result<(), GloveError> {
        self.command(now_s, GloveCommand::Open)
    }

    fn hold(&mut self, now_s: f64) -> Result<(), GloveError> {
        self.send(now_s, GloveCommand::Hold)
    }

    fn poll(&mut self, now_s: f64) -> Result<GloveStatus, GloveError> {
        if let GloveStatus::Fault(_) = self.status {
            return Ok(self.status);
        }
        let heard_s = *self.heard_s.get_or_insert(now_s);
        if self
            .sent_s
            .is_none_or(|s| now_s - s >= self.config.keep_alive_s)
        {
            self.send(now_s, GloveCommand::Alive)?;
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
                    self.heard_s = Some(now_s);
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
                // The glove stopped because it did not hear us: the link failed.
                Ok(GloveLine::Watchdog) => self.lose(now_s),
                Err(_) => self.bad_lines += 1,
            }
            if let GloveStatus::Fault(_) = self.status {
                return Ok(self.status);
            }
        }
        if self.heard_s.unwrap_or(heard_s) + self.config.silence_s < now_s {
            self.lose(now_s);
            return Err(GloveError::Connection(format!(
                "no valid sample from the glove for more than {} s",
                self.config.silence_s
            )));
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
