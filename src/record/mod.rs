//! Sessions recorded to MCAP (profile `ros2`, `ros2msg` schemas, CDR payloads, chunked and
//! zstd-compressed) and replayed from them. The [`McapRecorder`] is the session's
//! [`Recorder`](crate::session::Recorder); [`RecordingReader`] streams a file's records with
//! memory bounded by one chunk; [`replay`] feeds a recording's inputs through a new session
//! and compares its decisions; [`info`] summarises a file.

pub mod devices;
pub mod info;
pub mod reader;
pub mod replay;
pub mod scene;
pub mod topics;
pub mod writer;

pub use reader::{Item, ReadError, RecordingReader};
pub use writer::{McapRecorder, Provenance, RecordError};

/// The library string of our files (fixed, so that one session gives the same bytes).
pub const LIBRARY: &str = concat!("gazegrammar ", env!("CARGO_PKG_VERSION"));

/// Attachment name prefixes: the grammar, `objects.yaml`, the actions and the places that made
/// the file.
pub mod attachment {
    /// `grammar/<path>`.
    pub const GRAMMAR: &str = "grammar/";
    /// `objects/<path>`.
    pub const OBJECTS: &str = "objects/";
    /// `actions/<path>`.
    pub const ACTIONS: &str = "actions/";
    /// `places/<path>`: the `places.yaml` beside `objects.yaml`, when there is one.
    pub const PLACES: &str = "places/";
    /// The session's set-up ([`Setup`](crate::session::Setup) as YAML).
    pub const SETUP: &str = "setup.yaml";
    /// The name of the metadata record with the session's configuration.
    pub const SESSION_METADATA: &str = "session";
}
