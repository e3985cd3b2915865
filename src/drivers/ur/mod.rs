//! The UR10 driver: RTDE (port 30004), URScript on the secondary port (30002), robot-state
//! packages on the script ports, and the dashboard server (29999).
//!
//! Sans-IO: the codecs (`rtde_*`, `robot_state`, `urscript`, `dashboard`) and the motion
//! monitor are pure functions and small state machines; the `*_client` files and the arm
//! driver put them on sockets with timeouts and reconnects.

pub mod arm;
pub mod backoff;
pub mod dashboard;
pub mod dashboard_client;
pub mod line_reader;
pub mod modes;
pub mod motion_monitor;
pub mod robot_state;
pub mod rtde_client;
pub mod rtde_package;
pub mod rtde_recipe;
pub mod rtde_value;
pub mod rtde_variables;
pub mod script_client;
pub mod urscript;
