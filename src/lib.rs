//! gazegrammar: a controller for a gaze-driven assistive robot.
//!
//! A person looks at objects; the perception layer turns eye-tracker samples, depth and head
//! pose into 3D gaze points and intents; a verified action grammar decides what an intent
//! means in the current user state; the engine executes the chosen plan through the safety
//! layer on an arm and a glove. See `ARCHITECTURE.md` for the code map and its invariants.
//!
//! Layers, each using only the ones above it:
//! 1. [`grammar`] — text to syntax tree, diagnostics with spans, formatter.
//! 2. [`catalog`] — `objects.yaml` and `actions/*.yaml`.
//! 3. [`machine`] — compile, verify and export a grammar as an immutable [`machine::Machine`].
//! 4. [`perception`] — camera models, 3D gaze, frames, context, intent.
//! 5. [`engine`] — run a machine on observations; executors; the safety layer.
//! 6. [`drivers`] — arm and glove implementations.

/// The `nalgebra` this crate's public types use (points, vectors, quaternions, isometries),
/// so an embedder need not pin the same version.
pub use nalgebra;

pub mod catalog;
pub mod drivers;
pub mod engine;
#[cfg(feature = "sim")]
pub mod eval;
pub mod grammar;
pub mod machine;
pub mod perception;
#[cfg(feature = "mcap")]
pub mod record;
#[cfg(feature = "ros2")]
pub mod ros2;
#[cfg(feature = "ros2msg")]
pub mod ros2msg;
pub mod session;
#[cfg(feature = "sim")]
pub mod sim;
#[cfg(feature = "ur")]
pub mod ursim;
