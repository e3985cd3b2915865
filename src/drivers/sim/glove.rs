//! The simulated glove: fingers that take time to close and open, and sensors that tell
//! closing on an object (fingers stop early, tension and fingertip forces rise) from closing
//! on nothing (fingers close fully, no fingertip force) and from slipping (the object leaves,
//! the fingers close further, the forces fall). The sensors are sampled on the glove's own
//! clock at [`SAMPLE_RATE_HZ`]: a poll delivers the latest sample (reading and motion status),
//! so a reading changes only when a new one arrives. Deterministic: its sensor noise is seeded.

use std::cell::Cell;
use std::rc::Rc;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use super::fault::FaultLine;
use crate::engine::{Glove, GloveCommand, GloveError, GloveFault, GloveStatus};
use crate::perception::grasp::{GloveReading, GraspState};

/// The rate of the glove's sensor samples, Hz: samples are taken at `k / SAMPLE_RATE_HZ` s.
pub const SAMPLE_RATE_HZ: f64 = 50.0;

/// The glove's physical constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimGloveConfig {
    /// Time to close fully from open (and to open fully), seconds.
    pub full_stroke_s: f64,
    /// Tendon tension at full force on an object, newtons.
    pub max_tension_n: f64,
    /// Tendon tension when closed fully on nothing (the hand's own stiffness), newtons per
    /// unit force level.
    pub empty_tension_n: f64,
    /// Fingertip forces at full force on an object, newtons (thumb, middle, ring).
    pub max_fingertip_force_n: [f64; 3],
    /// Motor voltage while the fingers move, volts.
    pub moving_voltage_v: f64,
    /// Motor voltage per newton of tendon tension while holding, volts.
    pub holding_volts_per_n: f64,
    /// Amplitude of the uniform sensor noise (newtons, volts).
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for SimGloveConfig {
    fn default() -> Self {
        SimGloveConfig {
            full_stroke_s: 0.8,
            max_tension_n: 40.0,
            empty_tension_n: 6.0,
            max_fingertip_force_n: [8.0, 6.0, 5.0],
            moving_voltage_v: 6.0,
            holding_volts_per_n: 0.12,
            noise: 0.05,
            seed: 1,
        }
    }
}

/// A handle on what is between the simulated glove's fingers, for the simulated world: the
/// closure (0..1, smaller for bigger objects) at which the fingers meet an object, or `None`.
/// Taking the object away from a closed hand is a slip.
#[derive(Clone, Debug, Default)]
pub struct HandContents(Rc<Cell<Option<f64>>>);

impl HandContents {
    /// Puts an object that the fingers meet at `contact_closure` between them, or takes it
    /// away (`None`).
    pub fn set(&self, contact_closure: Option<f64>) {
        self.0.set(contact_closure.map(|c| c.clamp(0.05, 0.95)));
    }

    /// The contact closure of the object between the fingers, if any.
    pub fn get(&self) -> Option<f64> {
        self.0.get()
    }
}

/// The simulated glove.
#[derive(Clone, Debug)]
pub struct SimGlove {
    config: SimGloveConfig,
    rng: Pcg64,
    /// Finger closure, 0 open .. 1 fully closed.
    closure: f64,
    /// Where the fingers are going, and with which force level (0 when opening).
    target: f64,
    force: f64,
    /// Told to hold: the fingers stay where they are until the next close or open.
    held: bool,
    /// What is between the fingers.
    contents: HandContents,
    fault_line: FaultLine<GloveFault>,
    /// The contents as of the last poll.
    object: Option<f64>,
    time_s: f64,
    /// The index of the last sensor sample (0: the reading at rest at time 0).
    sample: u64,
    fault: Option<GloveFault>,
    status: GloveStatus,
    reading: GloveReading,
    commands: Vec<GloveCommand>,
}

impl SimGlove {
    /// An open glove with nothing in the hand.
    pub fn new(config: SimGloveConfig) -> Self {
        SimGlove {
            rng: Pcg64::seed_from_u64(config.seed),
            config,
            closure: 0.0,
            target: 0.0,
            force: 0.0,
            held: false,
            contents: HandContents::default(),
            fault_line: FaultLine::default(),
            object: None,
            time_s: 0.0,
            sample: 0,
            fault: None,
            status: GloveStatus::Still,
            reading: GloveReading {
                time_s: 0.0,
                tendon_tension: 0.0,
                motor_voltage: 0.0,
                fingertip_force: [0.0; 3],
            },
            commands: Vec::new(),
        }
    }

    /// The handle on what is between the fingers.
    pub fn contents(&self) -> HandContents {
        self.contents.clone()
    }

    /// What the hand really does (the simulator's ground truth, for tests).
    pub fn truth(&self) -> GraspState {
        if self.target == 0.0 && self.closure < 1e-9 {
            GraspState::Open
        } else if self.holding() {
            GraspState::ClosedHolding
        } else if self.target > 0.0 {
            GraspState::ClosedEmpty
        } else {
            GraspState::Open
        }
    }

    /// Held by a stop with the fingers partway closed on nothing: neither open nor closed,
    /// so [`SimGlove::truth`] (which goes by the last command) is no ground truth then.
    pub fn stopped_partway(&self) -> bool {
        self.held && !self.holding() && self.closure > 1e-9 && self.closure < 1.0 - 1e-9
    }

    /// A handle to trip faults (an actuator failure, a lost connection) from outside.
    pub fn fault_line(&self) -> FaultLine<GloveFault> {
        self.fault_line.clone()
    }

    /// Every command accepted so far, in order.
    pub fn commands(&self) -> &[GloveCommand] {
        &self.commands
    }

    /// The fingers rest on the object.
    fn holding(&self) -> bool {
        self.object
            .is_some_and(|c| self.target > 0.0 && (self.closure - c).abs() < 1e-9)
    }

    /// Where the fingers stop: where they are when held; when closing, the object, or fully
    /// closed.
    fn stop_closure(&self) -> f64 {
        if self.held {
            self.closure
        } else if self.target > 0.0 {
            match self.object {
                Some(c) if self.closure <= c + 1e-9 => c,
                _ => 1.0,
            }
        } else {
            0.0
        }
    }

    /// Moves the fingers on to `time_s`; true when they were moving.
    fn advance(&mut self, time_s: f64) -> bool {
        let dt = (time_s - self.time_s).max(0.0);
        self.time_s = self.time_s.max(time_s);
        let goal = self.stop_closure();
        let step = dt / self.config.full_stroke_s;
        let moving = (goal - self.closure).abs() > 1e-9;
        self.closure = if goal > self.closure {
            (self.closure + step).min(goal)
        } else {
            (self.closure - step).max(goal)
        };
        moving
    }

    /// One sensor sample at `time_s`: the reading and the motion status.
    fn sense(&mut self, time_s: f64, moving: bool) {
        let still = (self.stop_closure() - self.closure).abs() <= 1e-9;
        self.status = if still {
            GloveStatus::Still
        } else {
            GloveStatus::Moving
        };
        let (tension, forces) = if self.holding() {
            let f = self.config.max_fingertip_force_n;
            (
                self.config.max_tension_n * self.force,
                [f[0] * self.force, f[1] * self.force, f[2] * self.force],
            )
        } else if self.target > 0.0 {
            // Closing on nothing: the hand's stiffness loads the tendon as it closes.
            (
                self.config.empty_tension_n * self.closure * self.force.max(0.2),
                [0.0; 3],
            )
        } else {
            (0.0, [0.0; 3])
        };
        let voltage = if moving {
            self.config.moving_voltage_v
        } else {
            tension * self.config.holding_volts_per_n
        };
        let noise = [
            self.noise(),
            self.noise(),
            self.noise(),
            self.noise(),
            self.noise(),
        ];
        self.reading = GloveReading {
            time_s,
            tendon_tension: (tension + noise[0]).max(0.0),
            motor_voltage: (voltage + noise[1]).max(0.0),
            fingertip_force: [
                (forces[0] + noise[2]).max(0.0),
                (forces[1] + noise[3]).max(0.0),
                (forces[2] + noise[4]).max(0.0),
            ],
        };
    }

    fn noise(&mut self) -> f64 {
        let a = self.config.noise;
        if a > 0.0 {
            self.rng.random_range(-a..a)
        } else {
            0.0
        }
    }
}

impl Glove for SimGlove {
    fn close(&mut self, now_s: f64, force: f64) -> Result<(), GloveError> {
        if let Some(f) = self.fault {
            return Err(GloveError::Faulted(f));
        }
        if !(0.0..=1.0).contains(&force) {
            return Err(GloveError::InvalidForce(force));
        }
        self.poll(now_s)?;
        self.target = 1.0;
        self.force = force;
        self.held = false;
        self.status = GloveStatus::Moving;
        self.commands.push(GloveCommand::Close {
            time_s: now_s,
            force,
        });
        Ok(())
    }

    fn open(&mut self, now_s: f64) -> Result<(), GloveError> {
        if let Some(f) = self.fault {
            return Err(GloveError::Faulted(f));
        }
        self.poll(now_s)?;
        self.target = 0.0;
        self.force = 0.0;
        self.held = false;
        self.status = GloveStatus::Moving;
        self.commands.push(GloveCommand::Open { time_s: now_s });
        Ok(())
    }

    /// Stops the fingers where they are; a faulted glove cannot be told (it is refused).
    fn hold(&mut self, now_s: f64) -> Result<(), GloveError> {
        if let Some(f) = self.fault {
            return Err(GloveError::Faulted(f));
        }
        self.poll(now_s)?;
        self.held = true;
        self.commands.push(GloveCommand::Hold { time_s: now_s });
        Ok(())
    }

    /// Advances the fingers to `now_s`; the status is the sensors' at the latest sample.
    fn poll(&mut self, now_s: f64) -> Result<GloveStatus, GloveError> {
        if let Some(f) = self.fault_line.take() {
            self.fault = Some(f);
            self.status = GloveStatus::Fault(f);
        }
        if let Some(f) = self.fault {
            return Ok(GloveStatus::Fault(f));
        }
        self.object = self.contents.get();
        let now_s = self.time_s.max(now_s);
        // The last sample instant not after now (the epsilon absorbs rounding of `now_s`).
        let latest = (now_s * SAMPLE_RATE_HZ + 1e-6).floor();
        if latest > self.sample as f64 {
            self.sample = latest as u64;
            let sample_s = latest / SAMPLE_RATE_HZ;
            let moving = self.advance(sample_s);
            self.sense(sample_s, moving);
        }
        self.advance(now_s);
        Ok(self.status)
    }

    fn reading(&self) -> GloveReading {
        self.reading
    }

    fn status(&self) -> GloveStatus {
        self.status
    }
}
