//! A rigid transform between two frames from corresponding points (Kabsch; Umeyama's method
//! without scale), with nalgebra's SVD, and its RMS residual. Used for motion-capture world
//! -> robot base from the robot's TCP positions seen by both systems.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3 as NVector3};
use thiserror::Error;

use crate::perception::frames::{Frame, Isometry, Point3};

/// The smallest accepted ratio of the second to the largest spread of the points: below it,
/// they are (nearly) collinear and a rotation about their line is not determined.
const COLLINEAR_RATIO: f64 = 1e-6;

/// A bound on SVD and eigen-decomposition iterations.
const MAX_ITERATIONS: usize = 1000;

/// Why a rigid fit cannot be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RigidFitError {
    /// Fewer than three point pairs.
    #[error("a rigid fit needs at least 3 point pairs, got {got}: record more robot positions")]
    TooFewPairs {
        /// Pairs given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("point pair {index} has a non-finite coordinate")]
    NotFinite {
        /// Index of the pair.
        index: usize,
    },
    /// The coordinates are too large to compute with (not metres?).
    #[error("the calibration coordinates are too large to fit: are they in metres?")]
    Overflow,
    /// The points lie on a line (or coincide).
    #[error(
        "the calibration points are collinear or coincide (spread ratio {ratio:e}): move the robot to positions that span a plane or a volume"
    )]
    Degenerate {
        /// Second over largest singular value of the centred points.
        ratio: f64,
    },
}

/// A fitted transform and how well it fits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidFit<From: Frame, To: Frame> {
    /// The transform from `From` to `To`.
    pub transform: Isometry<From, To>,
    /// RMS distance between transformed `From` points and their `To` partners, metres.
    pub rms_residual_m: f64,
}

/// The rigid transform that best maps each `pairs[i].0` onto `pairs[i].1` (least squares).
pub fn fit_rigid<From: Frame, To: Frame>(
    pairs: &[(Point3<From>, Point3<To>)],
) -> Result<RigidFit<From, To>, RigidFitError> {
    if pairs.len() < 3 {
        return Err(RigidFitError::TooFewPairs { got: pairs.len() });
    }
    if let Some(index) = pairs
        .iter()
        .position(|(a, b)| !(a.is_finite() && b.is_finite()))
    {
        return Err(RigidFitError::NotFinite { index });
    }
    let n = pairs.len() as f64;
    let ca = pairs.iter().map(|p| p.0.coords).sum::<NVector3<f64>>() / n;
    let cb = pairs.iter().map(|p| p.1.coords).sum::<NVector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    let mut spread = Matrix3::zeros();
    for (a, b) in pairs {
        let (da, db) = (a.coords - ca, b.coords - cb);
        h += da * db.transpose();
        spread += da * da.transpose();
    }
    if !(h.iter().chain(spread.iter()).all(|c| c.is_finite())) {
        return Err(RigidFitError::Overflow);
    }
    let sv = spread
        .try_symmetric_eigen(f64::EPSILON, MAX_ITERATIONS)
        .ok_or(RigidFitError::Overflow)?
        .eigenvalues;
    let mut s: Vec<f64> = sv.iter().map(|e| e.max(0.0).sqrt()).collect();
    s.sort_by(|x, y| y.total_cmp(x));
    let ratio = if s[0] > 0.0 { s[1] / s[0] } else { 0.0 };
    if ratio.is_nan() || ratio < COLLINEAR_RATIO {
        return Err(RigidFitError::Degenerate { ratio });
    }
    let svd = h
        .try_svd(true, true, f64::EPSILON, MAX_ITERATIONS)
        .ok_or(RigidFitError::Overflow)?;
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err(RigidFitError::Degenerate { ratio });
    };
    let v = v_t.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let r = v * Matrix3::from_diagonal(&NVector3::new(1.0, 1.0, d)) * u.transpose();
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let translation = cb - rotation * ca;
    let transform = Isometry::from_parts(translation, rotation);
    let sum: f64 = pairs
        .iter()
        .map(|(a, b)| (transform * *a).distance(b).powi(2))
        .sum();
    Ok(RigidFit {
        transform,
        rms_residual_m: (sum / n).sqrt(),
    })
}
