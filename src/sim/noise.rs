//! The simulator's noise: the 3D gaze error budget ([`GazeBudget`]), the other device
//! imperfections, the user's timing, and the hand's failure model ([`HandFailures`]); one
//! switch turns them all off (the pipeline itself must then add no error).

use rand::RngExt;
use rand_pcg::Pcg64;
use serde::Serialize;

pub use super::budget::GazeBudget;

/// Every noise source of the simulated devices, user and hand.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Noise {
    /// Every source of 3D gaze error.
    pub gaze: GazeBudget,
    /// The hand's failures that the simulation does not produce itself.
    pub hand: HandFailures,
    /// Eye tracker: mean time between blinks, seconds (0 = no blinks).
    pub blink_interval_s: f64,
    /// Eye tracker: fraction of samples with low confidence (their angular error is the
    /// budget's `eye_outlier_rad`).
    pub low_confidence_rate: f64,
    /// Depth camera: chance that a pixel on a depth edge has no data.
    pub depth_edge_hole_rate: f64,
    /// Detector: SD of each box edge, pixels.
    pub box_jitter_px: f64,
    /// Detector: chance an object is missed in a frame.
    pub miss_rate: f64,
    /// Detector: chance an object gets another class's label in a frame.
    pub label_error_rate: f64,
    /// User: SD of the extra time before each act, seconds.
    pub timing_sd_s: f64,
}

/// The hand's failure model: what goes wrong with the hand and the wrist attachment that the
/// simulation has no physics for, at the rates of the paper's own failure counts (its
/// Table III and the text below it: 5 participants × 5 repeats of PP and of PPP). These
/// rates are put in, not reproduced; `eval tasks` reports the failures they cause apart
/// from the ones the simulation produces on its own.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HandFailures {
    /// A grasp fails with the hand in place: 2 missed grasps in 50 (PP 1 of 25, PPP 1 of 25).
    pub grasp_miss_rate: f64,
    /// The cup slips out during the pour: 2 of the 24 pours ("pouring orientation change
    /// led to dropping the cup"; Pour 91.7%).
    pub pour_slip_rate: f64,
    /// The cup turns in the grasp during the pour and is put down not upright: 3 of the 22
    /// final drops of PPP.
    pub pour_turn_rate: f64,
}

impl HandFailures {
    /// The rates of the paper's failure counts.
    pub fn paper() -> Self {
        HandFailures {
            grasp_miss_rate: 2.0 / 50.0,
            pour_slip_rate: 2.0 / 24.0,
            pour_turn_rate: 3.0 / 22.0,
        }
    }

    /// A hand that never fails on its own.
    pub fn off() -> Self {
        HandFailures {
            grasp_miss_rate: 0.0,
            pour_slip_rate: 0.0,
            pour_turn_rate: 0.0,
        }
    }
}

impl Default for Noise {
    /// The default levels: the fitted gaze budget, the paper's hand failures.
    fn default() -> Self {
        Noise {
            gaze: GazeBudget::paper(),
            hand: HandFailures::paper(),
            blink_interval_s: 4.0,
            low_confidence_rate: 0.03,
            depth_edge_hole_rate: 0.5,
            box_jitter_px: 2.0,
            miss_rate: 0.03,
            label_error_rate: 0.005,
            timing_sd_s: 0.2,
        }
    }
}

impl Noise {
    /// No noise at all: ideal devices, a steady head, a perfect hand.
    pub fn off() -> Self {
        Noise {
            gaze: GazeBudget::off(),
            hand: HandFailures::off(),
            blink_interval_s: 0.0,
            low_confidence_rate: 0.0,
            depth_edge_hole_rate: 0.0,
            box_jitter_px: 0.0,
            miss_rate: 0.0,
            label_error_rate: 0.0,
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
