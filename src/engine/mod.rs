//! Layer 5: run a [`Verified`](crate::machine::Verified) machine on observations, execute the
//! chosen plans through the [`Arm`] and [`Glove`] traits, and keep every arm command inside
//! the safety layer. Time is always passed in; nothing here reads a clock.
//!
//! ```
//! use std::path::Path;
//! use gazegrammar::drivers::sim::{SimArm, SimGlove};
//! use gazegrammar::engine::{Aabb, Engine, EngineConfig, EventKind, Input, Margins, SafetyLimits};
//! use gazegrammar::machine::verify::rotation::RotationLimits;
//! use gazegrammar::machine::{Acceptance, GrammarFiles, load};
//! use gazegrammar::perception::frames::Point3;
//! use gazegrammar::perception::{GazedObject, Observation, Region};
//!
//! let root = Path::new(env!("CARGO_MANIFEST_DIR"));
//! let files = GrammarFiles {
//!     grammar: root.join("grammars/assist.grammar"),
//!     objects: root.join("objects.yaml"),
//!     actions: root.join("actions"),
//! };
//! let verified = load(&files, &Acceptance::default()).unwrap();
//! let catalog = verified.catalog();
//! let config = EngineConfig {
//!     safety: SafetyLimits {
//!         workspace: Aabb::new(Point3::new(0.2, -0.6, 0.05), Point3::new(1.0, 0.6, 0.8)),
//!         keep_outs: vec![],
//!         planes: vec![],
//!         max_speed_m_s: 0.5,
//!         max_acceleration_m_s2: 2.0,
//!         max_angular_speed_rad_s: 1.5,
//!         max_angular_acceleration_rad_s2: 4.0,
//!         margins: Margins::DEFAULT,
//!         rotation: RotationLimits::DEFAULT,
//!         holding: None, // the tool's orientation at start
//!         body: None,    // no person attached in this example
//!     },
//!     grasp_offset_m: nalgebra::Vector3::new(0.0, 0.0, -0.12),
//!     linear_acceleration_m_s2: 1.0,
//!     angular_acceleration_rad_s2: 2.0,
//!     step_timeout_margin_s: 2.0,
//!     position_tolerance_m: 1e-3,
//!     angle_tolerance_rad: 1e-3,
//!     glove_on_stop: Default::default(),
//! };
//! let cup = catalog.objects.class_by_name("cup").unwrap();
//! let affordances = catalog.objects.class(cup).unwrap().affordances;
//! let (arm, glove) = (SimArm::new(Default::default()), SimGlove::new(Default::default()));
//! let mut engine = Engine::new(verified, config, arm, glove).unwrap();
//! let mut events = Vec::new();
//! let gazed = GazedObject {
//!     track_id: 1,
//!     class: cup,
//!     affordances,
//!     region: Region::Right,
//!     target: Some(Point3::new(0.7, 0.2, 0.05)),
//! };
//! let intent = Observation { time_s: 0.0, gazed: Some(gazed), intent: true, dwell: 1.0 };
//! engine.handle(&Input::Observation(intent), &mut events).unwrap();
//! assert!(events.iter().any(|e| matches!(e.kind, EventKind::TransitionChosen { .. })));
//! for i in 1..=100 {
//!     engine.handle(&Input::Tick { time_s: i as f64 * 0.01 }, &mut events).unwrap();
//! }
//! assert!(engine.is_busy()); // still reaching for the cup
//! ```

pub mod arm;
pub mod body;
pub mod capsule;
pub mod config;
pub mod event;
pub mod event_text;
pub mod executor;
pub mod face_pace;
pub mod glove;
pub mod input;
pub mod kinematics;
pub mod links;
pub mod motion;
pub mod plan;
pub mod pose;
pub mod runner;
pub mod safety;
pub mod step;
pub mod twin;
pub mod violation;
pub mod zone;

pub use arm::{
    AngularLimits, Arm, ArmError, ArmFault, ArmStatus, LinearLimits, ToolRotation, Unreachable,
};
pub use body::{BodyModel, FaceZone, HeadPose, HeadShape, UserArm};
pub use config::{ConfigError, EngineConfig};
pub use event::{DeviceFault, Event, EventKind, FaultReason, IgnoreReason, StopCause};
pub use executor::{Executor, ExecutorConfig, Progress, StepFailure};
pub use glove::{Glove, GloveCommand, GloveError, GloveFault, GloveStatus, GloveStop};
pub use input::{Input, InputError};
pub use motion::Motion;
pub use plan::{Plan, PlanError, PlanStep, Primitive};
pub use pose::Pose;
pub use runner::{Engine, EngineError};
pub use safety::{
    ArmState, KeepOut, Margins, Pace, PlaneRestricts, SafeArm, SafetyLimits, SafetyPlane,
    SafetyViolation,
};
pub use twin::ArmModel;
pub use zone::Aabb;
