//! Layer 2: the catalogue — `objects.yaml` (affordance bits, object classes) and
//! `actions/*.yaml` (parameters, primitive steps, requires/changes on the user state).

pub mod model;

pub use model::*;
