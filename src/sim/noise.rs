//! The simulator's noise levels, each from a published figure or the paper, and one switch
//! to turn them all off (the pipeline itself must then add no error).

use rand::RngExt;
use rand_pcg::Pcg64;

/// Every noise source of the simulated devices and user.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Eye tracker: SD of each subject's constant angular bias per axis, radians (SMI ETG
    /// 2W: about 0.5° typical accuracy, i.e. a mean error of 0.5° over both axes).
    pub gaze_bias_rad: f64,
    /// Eye tracker: SD of the sample-to-sample angular noise per axis, radians.
    pub gaze_jitter_rad: f64,
    /// Eye tracker: extra vertical error per radian of upward gaze (eyelids cover the pupil).
    pub gaze_upward_gain: f64,
    /// Eye tracker: mean time between blinks, seconds (0 = no blinks).
    pub blink_interval_s: f64,
    /// Eye tracker: fraction of samples with low confidence.
    pub low_confidence_rate: f64,
    /// Depth camera: RMS depth error per squared metre of depth (D435: about 2% at 2 m).
    pub depth_rms_per_m2: f64,
    /// Depth camera: chance that a pixel on a depth edge has no data.
    pub depth_edge_hole_rate: f64,
    /// Detector: SD of each box edge, pixels.
    pub box_jitter_px: f64,
    /// Detector: chance an object is missed in a frame.
    pub miss_rate: f64,
    /// Detector: chance an object gets another class's label in a frame.
    pub label_error_rate: f64,
    /// Motion capture: SD of the position, metres (OptiTrack: sub-millimetre).
    pub mocap_position_m: f64,
    /// Motion capture: SD of the orientation, radians.
    pub mocap_rotation_rad: f64,
    /// User: amplitude of the natural head sway, metres.
    pub head_sway_m: f64,
    /// Hand: chance a grasp fails even with the hand in place.
    pub grasp_failure_rate: f64,
    /// Hand: chance the vessel slips out during a pour.
    pub pour_slip_rate: f64,
    /// Hand: chance the vessel turns in the grasp during a pour (put down not upright).
    pub pour_turn_rate: f64,
    /// User: SD of the extra time before each act, seconds.
    pub timing_sd_s: f64,
}

impl Default for Noise {
    /// The default levels.
    fn default() -> Self {
        Noise {
            gaze_bias_rad: 0.4_f64.to_radians(),
            gaze_jitter_rad: 0.3_f64.to_radians(),
            gaze_upward_gain: 0.05,
            blink_interval_s: 4.0,
            low_confidence_rate: 0.03,
            depth_rms_per_m2: 0.01,
            depth_edge_hole_rate: 0.5,
            box_jitter_px: 2.0,
            miss_rate: 0.03,
            label_error_rate: 0.005,
            mocap_position_m: 0.0003,
            mocap_rotation_rad: 0.05_f64.to_radians(),
            head_sway_m: 0.005,
            grasp_failure_rate: 0.02,
            pour_slip_rate: 0.05,
            pour_turn_rate: 0.07,
            timing_sd_s: 0.2,
        }
    }
}

impl Noise {
    /// No noise at all: ideal devices, a steady head, a perfect hand.
    pub fn off() -> Self {
        Noise {
            gaze_bias_rad: 0.0,
            gaze_jitter_rad: 0.0,
            gaze_upward_gain: 0.0,
            blink_interval_s: 0.0,
            low_confidence_rate: 0.0,
            depth_rms_per_m2: 0.0,
            depth_edge_hole_rate: 0.0,
            box_jitter_px: 0.0,
            miss_rate: 0.0,
            label_error_rate: 0.0,
            mocap_position_m: 0.0,
            mocap_rotation_rad: 0.0,
            head_sway_m: 0.0,
            grasp_failure_rate: 0.0,
            pour_slip_rate: 0.0,
            pour_turn_rate: 0.0,
            timing_sd_s: 0.0,
        }
    }
}

/// A normal variate with mean 0 and standard deviation `sd` (Box-Muller); exactly 0 for
/// `sd == 0` without drawing, so turning a source off does not shift the others' streams.
pub fn gaussian(rng: &mut Pcg64, sd: f64) -> f64 {
    if sd == 0.0 {
        return 0.0;
    }
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    sd * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// True with probability `p` (never draws for `p == 0`).
pub fn chance(rng: &mut Pcg64, p: f64) -> bool {
    p > 0.0 && rng.random_range(0.0..1.0) < p
}
