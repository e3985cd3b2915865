//! Calibrations: the motion-capture world to the robot base (point pairs, Kabsch), and the
//! per-user offset between the gaze point on the palm and the robot's TCP, kept in a
//! per-user profile file.

mod profile;
mod tcp_offset;
mod world_base;

pub use profile::{ProfileError, UserProfile};
pub use tcp_offset::{TcpOffset, TcpOffsetError, calibrate_tcp_offset};
pub use world_base::{RigidFit, RigidFitError, fit_rigid};
