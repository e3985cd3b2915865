//! `ursim`: a simulated UR10 controller that speaks the robot's own protocols on loopback —
//! RTDE (30004), the script ports (30001–30003) and the dashboard (29999) — and runs the
//! URScript programs our driver sends — threads, loops, registers, motions — on the kinematic
//! UR10 twin, with modes, protective stop and injectable faults.
//!
//! `controller` is the whole behaviour without sockets (time passed in); the sessions turn
//! protocol packages into controller calls; `server` puts them on sockets.

pub mod controller;
pub mod motion;
pub mod outputs;
pub mod pose;
pub mod rtde_session;
pub mod script;
pub mod server;

pub use server::{Fault, Ursim, UrsimAddrs, UrsimConfig, bind_warning};
