//! Layer 6: implementations of the engine's `Arm` and `Glove` traits.

#[cfg(feature = "ur")]
pub mod ur;
