//! Why the safety layer refused a command: its own module, below both the `Arm` trait (whose
//! `ArmError::Refused` carries it) and the safety layer (which finds it), so neither depends on
//! the other's module.

use thiserror::Error;

/// Why the safety layer refused a command.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SafetyViolation {
    /// A pose, axis, angle or limit is NaN or infinite.
    #[error("a pose or limit is not finite")]
    NotFinite,
    /// The safety limits themselves are invalid (a box with min > max, a limit <= 0).
    #[error("the safety limits are invalid: {0}")]
    InvalidLimits(&'static str),
    /// A point of the motion lies outside the workspace box.
    #[error("({x:.3}, {y:.3}, {z:.3}) m is outside the workspace")]
    OutsideWorkspace {
        /// Base-frame x, metres.
        x: f64,
        /// Base-frame y, metres.
        y: f64,
        /// Base-frame z, metres.
        z: f64,
    },
    /// The tool point enters a keep-out zone.
    #[error("the motion enters the keep-out zone `{0}`")]
    InKeepOut(String),
    /// A link of the arm comes nearer a keep-out or the user's body than the margin.
    #[error("the {link} would come within {margin_m:.3} m of {hazard}")]
    TooClose {
        /// The link.
        link: &'static str,
        /// What it comes near (a keep-out's name, `the user's head`, ...).
        hazard: String,
        /// The clearance required, metres.
        margin_m: f64,
    },
    /// The tool or the elbow crosses a safety plane.
    #[error("the {link} would cross the safety plane `{plane}`")]
    BeyondPlane {
        /// The link.
        link: &'static str,
        /// The plane.
        plane: String,
    },
    /// No head pose yet: the user's head cannot be protected, so nothing moves.
    #[error("no head pose: the arm does not move until the head is tracked")]
    NoHeadPose,
    /// The newest head pose is too old.
    #[error("the head pose is {age_s:.3} s old (more than {max_age_s:.3} s): the arm waits")]
    HeadPoseStale {
        /// Its age, seconds.
        age_s: f64,
        /// The limit, seconds.
        max_age_s: f64,
    },
    /// The strapped arm would be stretched or bent beyond its elbow's range.
    #[error(
        "the user's wrist would be {distance_m:.3} m from the shoulder (the elbow allows \
         {min_m:.3}..{max_m:.3} m)"
    )]
    UserElbow {
        /// Shoulder to wrist, metres.
        distance_m: f64,
        /// The least the elbow allows.
        min_m: f64,
        /// The most the elbow (and the trunk's lean) allows.
        max_m: f64,
    },
    /// The forearm would be turned beyond its range.
    #[error(
        "the user's forearm would turn {rotation_rad:.2} rad (its range is {min_rad:.2}..{max_rad:.2} rad)"
    )]
    ForearmRotation {
        /// The rotation from the holding orientation, radians.
        rotation_rad: f64,
        /// The range's start.
        min_rad: f64,
        /// The range's end.
        max_rad: f64,
    },
    /// The tool would tilt beyond the tool orientation limit.
    #[error(
        "the tool would tilt {tilt_rad:.2} rad from the holding orientation (limit {limit_rad:.2} rad)"
    )]
    ToolTilt {
        /// The tilt, radians.
        tilt_rad: f64,
        /// The limit.
        limit_rad: f64,
    },
    /// The wrist would wind beyond the total rotation limit.
    #[error("the wrist would turn {total_rad:.2} rad in total (limit {limit_rad:.2} rad)")]
    WristRotation {
        /// The total rotation, radians.
        total_rad: f64,
        /// The limit.
        limit_rad: f64,
    },
    /// A point of the tool would move faster than the linear limit while it turns.
    #[error(
        "a point of the tool would move at {speed_m_s:.3} m/s while it turns (limit {limit_m_s:.3} m/s)"
    )]
    ToolPointSpeed {
        /// The speed, m/s.
        speed_m_s: f64,
        /// The limit.
        limit_m_s: f64,
    },
    /// A part of the arm would move faster than the face zone allows near the face.
    #[error("the {link} would move at {speed_m_s:.3} m/s near the face (limit {limit_m_s:.3} m/s)")]
    FaceZoneSpeed {
        /// The link.
        link: &'static str,
        /// The speed, m/s.
        speed_m_s: f64,
        /// The limit (the zone's less the speed margin).
        limit_m_s: f64,
    },
    /// A commanded speed or acceleration is not positive.
    #[error("commanded {0} is not positive")]
    NotPositive(&'static str),
    /// A commanded speed or acceleration is above the limit.
    #[error("commanded {quantity} {requested} exceeds the limit {limit}")]
    AboveLimit {
        /// Which quantity (with its unit).
        quantity: &'static str,
        /// What was asked.
        requested: f64,
        /// The limit.
        limit: f64,
    },
}
