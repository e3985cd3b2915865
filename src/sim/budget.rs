//! The 3D gaze error budget of the paper's set-up: every source of error between where the
//! user looks and the 3D gaze point the system computes, each its own term with the figure
//! it comes from. Published figures are used as published; the set-up's unknowns (how far
//! the lab's calibrations are off) were fitted so that the simulated accuracy experiment
//! reproduces the paper's (`gazegrammar eval fit`, `eval::fit`; the values below are its
//! result). [`GazeBudget::only`] and [`GazeBudget::without`] give the budget with one
//! source alone or removed (`gazegrammar eval gaze --budget`).

use nalgebra::{UnitQuaternion, Vector3};
use rand_pcg::Pcg64;
use serde::Serialize;

use super::noise::gaussian;
use crate::perception::calibration::fit_rigid;
use crate::perception::camera::{CameraModel, Pixel};
use crate::perception::frames::{Base, Camera, Isometry, Point3, World};
use crate::perception::mapping::ImageMap;

/// Distance of the paper's 9-point calibration board from the user, metres (paper: 80 cm).
pub const BOARD_DISTANCE_M: f64 = 0.8;
/// Half the spacing of the board's outer points from its centre (horizontal, vertical),
/// metres. The paper does not give the board's size; an A2-sized board is assumed.
pub const BOARD_HALF_SIZE_M: [f64; 2] = [0.25, 0.18];
/// Robot positions of the world-to-robot calibration (the paper does not say; as many as
/// targets in its accuracy experiment).
pub const KABSCH_POINTS: usize = 10;

/// One source of 3D gaze error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Source {
    /// The eye tracker's accuracy: each subject's constant angular error.
    EyeAccuracy,
    /// The eye tracker's precision: sample-to-sample noise and low-confidence outliers.
    EyePrecision,
    /// The eye tracker's vertical degradation: the gaze reads low when the eyes look up.
    EyeVertical,
    /// The three-point calibration on the depth image: where the operator clicked.
    ThreePoint,
    /// The scene-camera-to-depth-camera mapping: parallax away from the board's distance.
    SceneToDepth,
    /// The glasses' rigid body in the motion capture: its pivot and axes vs the lens.
    RigidBody,
    /// The motion capture's own noise on the head pose.
    Mocap,
    /// The world-to-robot calibration (Kabsch fit from noisy point pairs).
    WorldToRobot,
    /// The depth camera's noise (D435 RMS, growing with the square of the distance).
    Depth,
    /// Time misalignment between the gaze, depth and head-pose streams.
    Timing,
    /// The user's head sway.
    HeadSway,
    /// The paper's field-of-view method's own error (depth as range, nominal field of view);
    /// a source of `paper-fov` only, not a noise term.
    PaperFov,
}

impl Source {
    /// Every source, in table order.
    pub const ALL: [Source; 12] = [
        Source::EyeAccuracy,
        Source::EyePrecision,
        Source::EyeVertical,
        Source::ThreePoint,
        Source::SceneToDepth,
        Source::RigidBody,
        Source::Mocap,
        Source::WorldToRobot,
        Source::Depth,
        Source::Timing,
        Source::HeadSway,
        Source::PaperFov,
    ];

    /// A short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Source::EyeAccuracy => "eye accuracy",
            Source::EyePrecision => "eye precision",
            Source::EyeVertical => "eye vertical",
            Source::ThreePoint => "3-point calibration",
            Source::SceneToDepth => "scene-to-depth",
            Source::RigidBody => "rigid body",
            Source::Mocap => "mocap noise",
            Source::WorldToRobot => "world-to-robot",
            Source::Depth => "depth noise",
            Source::Timing => "timing",
            Source::HeadSway => "head sway",
            Source::PaperFov => "paper-fov method",
        }
    }
}

/// Every term of the budget. A term of 0 (or zeros) turns its source off.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GazeBudget {
    /// [`Source::EyeAccuracy`]: SD of each subject's constant angular error per axis,
    /// radians. SMI ETG: 0.5° typical accuracy (the manual, as tabled in PMC7148267,
    /// Table 2; FACTS.md), a mean angular error: for a circular normal error, σ√(π/2) = 0.5°,
    /// so σ = 0.40°.
    pub eye_bias_rad: f64,
    /// [`Source::EyePrecision`]: SD of the sample-to-sample angular noise per axis, radians.
    /// SMI ETG: 0.1° (the manual, PMC7148267 Table 2).
    pub eye_jitter_rad: f64,
    /// [`Source::EyePrecision`]: SD of the extra angular error of a low-confidence sample per
    /// axis, radians (an estimate: a pupil half lost gives an error of degrees).
    pub eye_outlier_rad: f64,
    /// [`Source::EyeVertical`]: the gaze reads this many radians low per radian the eyes look
    /// up (eye in head), and its noise grows by ten times this per radian. Fitted: the paper
    /// found the height error correlated with height (Spearman ρ = −0.46) and blamed the
    /// eyelids covering the pupils when the eyes go up.
    pub eye_upward_gain: f64,
    /// [`Source::ThreePoint`]: SD of where the operator marks each of the three calibration
    /// fixations on the depth image, per axis, pixels. Fitted (the paper: bottom left, top
    /// centre, bottom right of a board at 80 cm, marked by hand).
    pub click_px: f64,
    /// [`Source::SceneToDepth`]: where the eye tracker's gaze origin (its scene camera, to
    /// which it corrects its own parallax) sits in the depth camera's frame (x right, y down,
    /// z forward), metres. The map to the depth image is calibrated on the board, so it is
    /// exact at 80 cm and off by parallax nearer or farther. The D435 sits on top of the
    /// glasses (the paper's figure); the vertical offset is fitted, the depth offset
    /// estimated.
    pub gaze_origin_m: [f64; 3],
    /// [`Source::RigidBody`]: where the rigid body's pivot really is relative to the depth
    /// camera's lens, in the camera's frame, metres: the motion capture reports the pivot's
    /// pose as the camera's (the paper: "the centre of the rigid body (i.e. the camera depth
    /// lens position)"). Motive puts a new rigid body's pivot at its markers' centre, here on
    /// 3D-printed extensions; how far off the lab left it is fitted.
    pub pivot_offset_m: [f64; 3],
    /// [`Source::RigidBody`]: the rotation (scaled axis, camera frame, radians) between the
    /// rigid body's axes and the camera's. Fitted.
    pub pivot_rotation_rad: [f64; 3],
    /// [`Source::Mocap`]: SD of the head position per frame, metres (OptiTrack Flex 13:
    /// sub-millimetre).
    pub mocap_position_m: f64,
    /// [`Source::Mocap`]: SD of the head orientation per frame, radians.
    pub mocap_rotation_rad: f64,
    /// [`Source::WorldToRobot`]: SD of each measured point of the world-to-robot
    /// calibration (a marker on the tool seen by the motion capture at [`KABSCH_POINTS`]
    /// robot positions, fitted with Kabsch), per axis, metres. An estimate: 1 mm.
    pub kabsch_point_m: f64,
    /// [`Source::WorldToRobot`]: where the calibration's marker sat relative to the TCP,
    /// base frame, metres (the tool's orientation held while calibrating). Not subtracted,
    /// it moves the fitted transform by exactly that much, and the fit's residual cannot show
    /// it. Fitted.
    pub kabsch_marker_m: [f64; 3],
    /// [`Source::Depth`]: RMS depth error per squared metre of depth. D435: about 2% at 2 m
    /// (Intel's datasheet; FACTS.md), i.e. 0.01 m⁻¹.
    pub depth_rms_per_m2: f64,
    /// [`Source::Timing`]: how late the head poses are stamped relative to the gaze samples,
    /// seconds (the motion capture's latency and the clocks' offset; NatNet streams a few
    /// milliseconds after exposure). An estimate: 10 ms.
    pub head_pose_lag_s: f64,
    /// [`Source::Timing`]: how old the depth image is when a gaze sample meets it, seconds.
    /// The D435 at 30 fps: half a frame plus processing; an estimate: 33 ms.
    pub depth_age_s: f64,
    /// [`Source::HeadSway`]: amplitude of the seated user's natural head sway, metres (an
    /// estimate: 5 mm, with about 0.3° of rotation).
    pub head_sway_m: f64,
}

impl Default for GazeBudget {
    /// The paper's set-up: published figures and the fitted unknowns.
    fn default() -> Self {
        GazeBudget::paper()
    }
}

impl GazeBudget {
    /// The paper's set-up: published figures and the fitted unknowns (`eval::fit`).
    pub fn paper() -> Self {
        GazeBudget {
            eye_bias_rad: 0.40_f64.to_radians(),
            eye_jitter_rad: 0.1_f64.to_radians(),
            eye_outlier_rad: 2_f64.to_radians(),
            eye_upward_gain: 0.3219,
            click_px: 3.2344,
            gaze_origin_m: [0.0, 0.0303, -0.015],
            pivot_offset_m: [0.0075, 0.0050, 0.0],
            pivot_rotation_rad: [0.0016, 0.0, 0.0],
            mocap_position_m: 0.0003,
            mocap_rotation_rad: 0.05_f64.to_radians(),
            kabsch_point_m: 0.001,
            kabsch_marker_m: [-0.0125, -0.0445, -0.0025],
            depth_rms_per_m2: 0.01,
            head_pose_lag_s: 0.01,
            depth_age_s: 0.033,
            head_sway_m: 0.005,
        }
    }

    /// No error at all.
    pub fn off() -> Self {
        GazeBudget {
            eye_bias_rad: 0.0,
            eye_jitter_rad: 0.0,
            eye_outlier_rad: 0.0,
            eye_upward_gain: 0.0,
            click_px: 0.0,
            gaze_origin_m: [0.0; 3],
            pivot_offset_m: [0.0; 3],
            pivot_rotation_rad: [0.0; 3],
            mocap_position_m: 0.0,
            mocap_rotation_rad: 0.0,
            kabsch_point_m: 0.0,
            kabsch_marker_m: [0.0; 3],
            depth_rms_per_m2: 0.0,
            head_pose_lag_s: 0.0,
            depth_age_s: 0.0,
            head_sway_m: 0.0,
        }
    }

    /// This budget with only `source` left on.
    pub fn only(&self, source: Source) -> Self {
        let mut b = GazeBudget::off();
        b.copy(source, self);
        b
    }

    /// This budget with `source` turned off.
    pub fn without(&self, source: Source) -> Self {
        let mut b = *self;
        b.copy(source, &GazeBudget::off());
        b
    }

    /// Copies the terms of `source` from `from`.
    fn copy(&mut self, source: Source, from: &GazeBudget) {
        match source {
            Source::EyeAccuracy => self.eye_bias_rad = from.eye_bias_rad,
            Source::EyePrecision => {
                self.eye_jitter_rad = from.eye_jitter_rad;
                self.eye_outlier_rad = from.eye_outlier_rad;
            }
            Source::EyeVertical => self.eye_upward_gain = from.eye_upward_gain,
            Source::ThreePoint => self.click_px = from.click_px,
            Source::SceneToDepth => self.gaze_origin_m = from.gaze_origin_m,
            Source::RigidBody => {
                self.pivot_offset_m = from.pivot_offset_m;
                self.pivot_rotation_rad = from.pivot_rotation_rad;
            }
            Source::Mocap => {
                self.mocap_position_m = from.mocap_position_m;
                self.mocap_rotation_rad = from.mocap_rotation_rad;
            }
            Source::WorldToRobot => {
                self.kabsch_point_m = from.kabsch_point_m;
                self.kabsch_marker_m = from.kabsch_marker_m;
            }
            Source::Depth => self.depth_rms_per_m2 = from.depth_rms_per_m2,
            Source::Timing => {
                self.head_pose_lag_s = from.head_pose_lag_s;
                self.depth_age_s = from.depth_age_s;
            }
            Source::HeadSway => self.head_sway_m = from.head_sway_m,
            Source::PaperFov => {}
        }
    }

    /// Where the camera really is relative to where the motion capture's rigid body says it
    /// is: the pose of the true camera in the camera frame the session computes.
    pub fn rigid_body_error(&self) -> Isometry<Camera, Camera> {
        Isometry::from_parts(
            Vector3::from(self.pivot_offset_m),
            UnitQuaternion::from_scaled_axis(Vector3::from(self.pivot_rotation_rad)),
        )
    }
}

/// One participant's own error, the same in all their trials: the tracker's bias for their
/// eyes and the map their three-point calibration left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Participant {
    /// Constant angular error (horizontal, vertical), radians.
    pub bias_rad: [f64; 2],
    /// What the calibration's clicks do to a depth-image pixel (identity without click
    /// error).
    pub calibration: ImageMap,
}

impl Participant {
    /// A participant drawn from `rng` (two bias draws, then six click draws).
    pub fn draw(budget: &GazeBudget, camera: &CameraModel, rng: &mut Pcg64) -> Self {
        let bias_rad = [
            gaussian(rng, budget.eye_bias_rad),
            gaussian(rng, budget.eye_bias_rad),
        ];
        let identity = ImageMap {
            matrix: nalgebra::Matrix3::identity(),
        };
        if budget.click_px == 0.0 {
            return Participant {
                bias_rad,
                calibration: identity,
            };
        }
        let k = camera.intrinsics();
        let [w, h] = BOARD_HALF_SIZE_M.map(|s| s / BOARD_DISTANCE_M);
        // Bottom left, top centre, bottom right (image y grows downwards).
        let board = [(-w, h), (0.0, -h), (w, h)]
            .map(|(x, y)| Pixel::new(k.ppx + k.fx * x, k.ppy + k.fy * y));
        let pairs: Vec<(Pixel, Pixel)> = board
            .iter()
            .map(|p| {
                let clicked = Pixel::new(
                    p.u + gaussian(rng, budget.click_px),
                    p.v + gaussian(rng, budget.click_px),
                );
                (*p, clicked)
            })
            .collect();
        // The three board points are not collinear, so the fit always exists.
        let calibration = ImageMap::calibrate_affine(&pairs).map_or(identity, |c| c.map);
        Participant {
            bias_rad,
            calibration,
        }
    }
}

/// How far the lab's world-to-robot calibration is off: the base frame the session computes
/// in, relative to the true one, from a Kabsch fit of [`KABSCH_POINTS`] point pairs whose
/// motion-capture side is the marker (offset from the TCP) with noise.
pub fn world_to_robot_error(
    budget: &GazeBudget,
    base_to_world: &Isometry<Base, World>,
    rng: &mut Pcg64,
) -> Isometry<Base, Base> {
    let marker = Vector3::from(budget.kabsch_marker_m);
    if budget.kabsch_point_m == 0.0 && marker == Vector3::zeros() {
        return Isometry::identity();
    }
    let s = budget.kabsch_point_m;
    // Robot positions spread over the paper's target volume.
    let pairs: Vec<(Point3<Base>, Point3<World>)> = (0..KABSCH_POINTS)
        .map(|i| {
            let f = |k: usize| ((i * 7 + k * 3) % KABSCH_POINTS) as f64 / KABSCH_POINTS as f64;
            let p = Point3::<Base>::new(0.35 + 0.5 * f(0), -0.3 + 0.6 * f(1), 0.1 + 0.5 * f(2));
            let seen = *base_to_world * Point3::from_vector(p.coords + marker);
            let noise = Vector3::new(gaussian(rng, s), gaussian(rng, s), gaussian(rng, s));
            (p, Point3::from_vector(seen.coords + noise))
        })
        .collect();
    match fit_rigid(&pairs) {
        // The lab believes the fit; the truth is `base_to_world`.
        Ok(fit) => fit.transform.inverse() * *base_to_world,
        Err(_) => Isometry::identity(),
    }
}
