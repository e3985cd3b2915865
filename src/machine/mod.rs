//! Layer 3: compile a syntax tree and the catalogue into an immutable [`Machine`], verify it,
//! export it (DOT, Mermaid, Promela).

pub mod codes;
pub mod compile;
pub mod export;
pub mod generate;
pub mod model;
mod semantics;
pub mod verify;

pub use compile::compile;
pub use model::*;
pub use verify::{Explored, PropertyVerdict, Verification, VerifyOptions, verify};
