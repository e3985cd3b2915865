//! Layer 2: the catalogue — `objects.yaml` (affordance bits, object classes) and
//! `actions/*.yaml` (parameters, primitive steps, requires/changes on the user state) and the
//! optional `places.yaml` beside `objects.yaml` (named targets).
//!
//! [`Catalog::load`] reads and checks both; every mistake is a [`crate::grammar::Diagnostic`]
//! with a code from [`codes`] and a span into the YAML file.

mod actions;
pub mod codes;
mod effects;
mod load;
mod locate;
pub mod model;
mod names;
mod objects;
mod places;
mod raw;
mod report;
mod steps;
mod yaml;

pub use actions::UNITS;
pub use load::PLACES_FILE;
pub use model::*;
pub use places::GAZE;
