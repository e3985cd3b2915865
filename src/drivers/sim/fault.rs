//! A fault input shared between a simulated device and the simulated world.

use std::cell::Cell;
use std::rc::Rc;

/// A handle on a simulated device's fault input, like the wire of a protective stop: whoever
/// holds a clone can trip a fault that the device applies at its next poll.
#[derive(Clone, Debug)]
pub struct FaultLine<F: Copy>(Rc<Cell<Option<F>>>);

impl<F: Copy> Default for FaultLine<F> {
    fn default() -> Self {
        FaultLine(Rc::new(Cell::new(None)))
    }
}

impl<F: Copy> FaultLine<F> {
    /// Trips `fault`: the device applies it at its next poll.
    pub fn trip(&self, fault: F) {
        self.0.set(Some(fault));
    }

    /// Takes the tripped fault, if any (the device's side).
    pub fn take(&self) -> Option<F> {
        self.0.take()
    }
}
