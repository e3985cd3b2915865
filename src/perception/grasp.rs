//! What the glove's sensors say, and the grasp state a classifier reads from them.

/// One sample of the glove's sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GloveReading {
    /// Sample time, seconds on the session clock.
    pub time_s: f64,
    /// Tendon tension, newtons.
    pub tendon_tension: f64,
    /// Motor voltage, volts.
    pub motor_voltage: f64,
    /// Fingertip forces, newtons: thumb, middle, ring.
    pub fingertip_force: [f64; 3],
}

/// The hand's grasp as read from the glove.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GraspState {
    /// The glove is open.
    Open,
    /// Closed on an object.
    ClosedHolding,
    /// Closed on nothing (a grasp failure or a lost object).
    ClosedEmpty,
}

impl std::fmt::Display for GraspState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            GraspState::Open => "open",
            GraspState::ClosedHolding => "closed, holding",
            GraspState::ClosedEmpty => "closed, empty",
        })
    }
}
