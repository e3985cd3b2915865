//! Move completion, progress, faults and the stream watchdog, from RTDE samples. Pure: the
//! driver feeds samples with the time it received them, and asks the watchdog with the time
//! of each poll.
//!
//! A move is done when all three agree: the program wrote its move id to the agreed output
//! register, `runtime_state` is back to stopped, and the TCP is steady at the target. A
//! program that writes minus its id was stopped by its own heartbeat watchdog.

use crate::engine::{ArmFault, Pose};

use super::modes::{RuntimeState, SafetyMode};

/// Thresholds of the monitor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// TCP position error accepted at the target, metres.
    pub position_m: f64,
    /// TCP orientation error accepted at the target, radians.
    pub angle_rad: f64,
    /// Linear TCP speed below which the arm is steady, m/s.
    pub steady_m_s: f64,
    /// Angular TCP speed below which the arm is steady, rad/s.
    pub steady_rad_s: f64,
    /// How long a sent program may take to show up as running, seconds.
    pub start_timeout_s: f64,
    /// Longest RTDE silence tolerated during a motion, seconds.
    pub silence_s: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            position_m: 0.001,
            angle_rad: 0.005,
            steady_m_s: 0.002,
            steady_rad_s: 0.01,
            start_timeout_s: 1.0,
            silence_s: 0.1,
        }
    }
}

/// What one RTDE data package says about the arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmSample {
    /// When the driver received it, seconds on the caller's clock.
    pub received_s: f64,
    /// The driver's TCP in the base frame.
    pub tcp: Pose,
    /// Linear TCP speed, m/s.
    pub speed_m_s: f64,
    /// Angular TCP speed, rad/s.
    pub speed_rad_s: f64,
    /// `runtime_state`.
    pub runtime: Option<RuntimeState>,
    /// `safety_mode`.
    pub safety: Option<SafetyMode>,
    /// The agreed output integer register.
    pub register: i32,
}

/// What the monitor concludes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MoveEvent {
    /// No move is active and nothing is wrong.
    Idle,
    /// The move runs; fraction of the distance covered (0..1).
    Moving(f64),
    /// The move (or a requested stop) has ended with the arm steady.
    Done,
    /// The arm stopped on a fault.
    Fault(ArmFault),
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Active {
    id: i32,
    start: Pose,
    target: Pose,
    sent_s: f64,
    seen_running: bool,
    stopping: bool,
}

/// Follows one move at a time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionMonitor {
    tolerances: Tolerances,
    active: Option<Active>,
    last_sample_s: Option<f64>,
}

/// The fault a safety mode means, if any.
pub fn safety_fault(mode: SafetyMode) -> Option<ArmFault> {
    match mode {
        SafetyMode::Normal | SafetyMode::Reduced => None,
        SafetyMode::ProtectiveStop | SafetyMode::SafeguardStop => Some(ArmFault::ProtectiveStop),
        SafetyMode::SystemEmergencyStop | SafetyMode::RobotEmergencyStop => {
            Some(ArmFault::EmergencyStop)
        }
        SafetyMode::Recovery | SafetyMode::Violation | SafetyMode::Fault => {
            Some(ArmFault::Controller)
        }
    }
}

impl MotionMonitor {
    /// A monitor with these thresholds.
    pub fn new(tolerances: Tolerances) -> Self {
        MotionMonitor {
            tolerances,
            active: None,
            last_sample_s: None,
        }
    }

    /// The thresholds.
    pub fn tolerances(&self) -> &Tolerances {
        &self.tolerances
    }

    /// True while a move (or a stop) is followed.
    pub fn is_active(&self) -> bool {
        self.active.is_some()
    }

    /// Follows move `id`, sent at `now_s`, from `start` to `target`.
    pub fn start(&mut self, id: i32, start: Pose, target: Pose, now_s: f64) {
        self.active = Some(Active {
            id,
            start,
            target,
            sent_s: now_s,
            seen_running: false,
            stopping: false,
        });
    }

    /// A stop was sent: the move now ends wherever the arm comes to rest.
    pub fn stopping(&mut self) {
        if let Some(a) = &mut self.active {
            a.stopping = true;
        }
    }

    /// Forgets the active move.
    pub fn clear(&mut self) {
        self.active = None;
    }

    /// Reads one sample.
    pub fn observe(&mut self, s: &ArmSample) -> MoveEvent {
        self.last_sample_s = Some(s.received_s);
        if let Some(fault) = s.safety.and_then(safety_fault) {
            self.active = None;
            return MoveEvent::Fault(fault);
        }
        let Some(a) = &mut self.active else {
            return MoveEvent::Idle;
        };
        let t = &self.tolerances;
        let steady = s.speed_m_s < t.steady_m_s && s.speed_rad_s < t.steady_rad_s;
        let stopped = s.runtime == Some(RuntimeState::Stopped);
        a.seen_running |= s.runtime == Some(RuntimeState::Playing) || s.register == a.id;
        if s.register == a.id.saturating_neg() && steady {
            self.active = None;
            return MoveEvent::Fault(ArmFault::Watchdog);
        }
        if a.stopping && stopped && steady {
            self.active = None;
            return MoveEvent::Done;
        }
        if a.seen_running && stopped && steady && !a.stopping {
            let at_target =
                s.tcp.distance(&a.target) < t.position_m && s.tcp.angle_to(&a.target) < t.angle_rad;
            let finished = s.register == a.id && at_target;
            self.active = None;
            return if finished {
                MoveEvent::Done
            } else {
                // The program ended without finishing the move (aborted, stopped, refused).
                MoveEvent::Fault(ArmFault::Controller)
            };
        }
        if !a.seen_running && s.received_s - a.sent_s > t.start_timeout_s {
            self.active = None;
            return MoveEvent::Fault(ArmFault::Controller);
        }
        let total = a.start.distance(&a.target) + a.start.angle_to(&a.target);
        let left = s.tcp.distance(&a.target) + s.tcp.angle_to(&a.target);
        let fraction = if total > 1e-9 {
            (1.0 - left / total).clamp(0.0, 1.0)
        } else {
            1.0
        };
        MoveEvent::Moving(fraction)
    }

    /// The watchdog: a fault when a move is active and no sample came for longer than the
    /// silence limit before `now_s`.
    pub fn watchdog(&self, now_s: f64) -> Option<ArmFault> {
        let a = self.active.as_ref()?;
        let last = self.last_sample_s.unwrap_or(a.sent_s).max(a.sent_s);
        (now_s - last > self.tolerances.silence_s).then_some(ArmFault::ConnectionLost)
    }
}
