//! The frame names of our messages and of the TF tree (`world` → `base` → `tool`,
//! `world` → `head` → `scene_camera`; the depth image is aligned to the scene camera).

/// The motion-capture world.
pub const WORLD: &str = "world";
/// The robot base.
pub const BASE: &str = "base";
/// The tool centre point.
pub const TOOL: &str = "tool";
/// The head's rigid body.
pub const HEAD: &str = "head";
/// The scene camera's optical frame (the depth image is aligned to it).
pub const SCENE_CAMERA: &str = "scene_camera";
