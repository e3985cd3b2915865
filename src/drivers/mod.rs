//! Layer 6: implementations of the engine's [`Arm`](crate::engine::Arm) and
//! [`Glove`](crate::engine::Glove) traits: the in-process simulated twins, and the devices.

#[cfg(feature = "glove")]
pub mod glove;
pub mod sim;
#[cfg(feature = "ur")]
pub mod ur;
