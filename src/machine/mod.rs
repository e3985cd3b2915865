//! Layer 3: compile a syntax tree and the catalogue into an immutable [`Machine`], verify it,
//! export it (DOT, Mermaid, Promela).

pub mod generate;
pub mod model;

pub use model::*;
