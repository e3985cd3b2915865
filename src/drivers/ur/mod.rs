//! The UR10 driver: RTDE (port 30004), URScript on the secondary port (30002), robot-state
//! packages on the script ports, and the dashboard server (29999).
//!
//! Sans-IO: the codecs (`rtde_*`, `robot_state`, `urscript`, `dashboard`) and the motion
//! monitor are pure functions and small state machines; the `*_client` files and the arm
//! driver put them on sockets with timeouts and reconnects.

pub mod dashboard;
pub mod modes;
pub mod robot_state;
pub mod rtde_package;
pub mod rtde_recipe;
pub mod rtde_value;
pub mod rtde_variables;
pub mod urscript;
