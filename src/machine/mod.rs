//! Layer 3: compile a syntax tree and the catalogue into an immutable [`Machine`], verify it
//! into a [`Verified`] machine (the only kind that runs), export it (DOT, Mermaid, Promela).
//! [`load()`] does it all from the files.

pub mod codes;
pub mod compile;
pub mod export;
#[cfg(feature = "testing")]
pub mod generate;
pub mod load;
pub mod model;
mod semantics;
pub mod verify;

pub use compile::compile;
pub use load::{GrammarFiles, LoadError, load};
pub use model::*;
pub use verify::{
    Acceptance, Explored, PropertyVerdict, Verification, Verified, VerifyOptions, certify, verify,
};
