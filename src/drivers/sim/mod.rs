//! In-process simulated twins: a kinematic UR10 and a glove whose sensors respond to what the
//! hand closes on. Deterministic; driven by `poll(now)`.

pub mod kinematics;
