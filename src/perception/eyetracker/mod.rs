//! Eye-tracker input: a neutral gaze sample, the source trait, and the sources we speak —
//! recorded traces (CSV / JSON lines) and the Pupil Labs Core network API.

pub mod pupil_datum;
#[cfg(feature = "pupil")]
pub mod pupil_source;
pub mod sample;
pub mod trace;
pub mod zmtp;
#[cfg(feature = "pupil")]
pub mod zmtp_socket;

pub use sample::{GazeSample, GazeSource, SourceError};
