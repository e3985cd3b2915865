//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod assist;
pub mod doc;
pub mod faults;
pub mod fuzz;
pub mod hostile;
pub mod peers;
pub mod recording;
pub mod refusal;
pub mod spin;
pub mod tokens;
