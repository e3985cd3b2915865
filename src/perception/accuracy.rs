//! The paper's accuracy protocol: per target, drop the first samples (the gaze's transient;
//! the paper: 10 of 50), average the rest (40), and compare with the ground truth (the
//! robot's position): Euclidean and per-axis error, then the statistics over all targets.

use nalgebra::Vector3 as NVector3;
use thiserror::Error;

use super::frames::{Base, Point3};
use super::stats::{
    Anova, NormalTest, Spearman, StatsError, Summary, normal_test, one_way_anova, spearman, summary,
};

/// How many samples a target has and how many lead-in samples to drop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Protocol {
    /// Samples recorded per target (the paper: 50).
    pub samples_per_target: usize,
    /// Leading samples dropped (the paper: 10).
    pub drop_first: usize,
}

impl Default for Protocol {
    /// The paper's: 50 samples, the first 10 dropped.
    fn default() -> Self {
        Protocol {
            samples_per_target: 50,
            drop_first: 10,
        }
    }
}

/// One target fixated by one subject.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// Which subject (groups for the ANOVA).
    pub subject: usize,
    /// Where the target really was.
    pub truth: Point3<Base>,
    /// The 3D gaze points recorded, in order.
    pub samples: Vec<Point3<Base>>,
}

/// One trial's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialError {
    /// Which subject.
    pub subject: usize,
    /// The ground truth.
    pub truth: Point3<Base>,
    /// The average of the kept samples.
    pub estimate: Point3<Base>,
    /// estimate − truth per axis, metres.
    pub error_m: NVector3<f64>,
    /// |estimate − truth|, metres.
    pub euclidean_m: f64,
}

/// The statistics over all trials.
#[derive(Clone, Debug, PartialEq)]
pub struct AccuracyReport {
    /// Per-trial results.
    pub trials: Vec<TrialError>,
    /// Euclidean error: mean and SD, metres.
    pub euclidean: Summary,
    /// Signed error per axis (x, y, z): mean and SD, metres.
    pub per_axis: [Summary; 3],
    /// Normality of the Euclidean error.
    pub normality: NormalTest,
    /// Does the subject affect the Euclidean error? (None with a single subject.)
    pub anova: Option<Anova>,
    /// Per axis: Spearman's ρ between the target's coordinate and the signed error on that
    /// axis (the paper found the z error correlated with height).
    pub correlation: [Spearman; 3],
}

/// Why the protocol cannot be applied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AccuracyError {
    /// The protocol keeps no samples.
    #[error("the protocol drops {drop_first} of {samples_per_target} samples and keeps none")]
    EmptyProtocol {
        /// Samples per target.
        samples_per_target: usize,
        /// Samples dropped.
        drop_first: usize,
    },
    /// A trial has the wrong number of samples.
    #[error("trial {index} has {got} samples; the protocol needs {needed} per target")]
    WrongSampleCount {
        /// Index of the trial.
        index: usize,
        /// Samples it has.
        got: usize,
        /// Samples needed.
        needed: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("trial {index} has a non-finite coordinate")]
    NotFinite {
        /// Index of the trial.
        index: usize,
    },
    /// A statistic failed.
    #[error(transparent)]
    Stats(#[from] StatsError),
}

/// Applies the protocol to each trial.
pub fn trial_errors(
    trials: &[Trial],
    protocol: &Protocol,
) -> Result<Vec<TrialError>, AccuracyError> {
    let Protocol {
        samples_per_target,
        drop_first,
    } = *protocol;
    if drop_first >= samples_per_target {
        return Err(AccuracyError::EmptyProtocol {
            samples_per_target,
            drop_first,
        });
    }
    trials
        .iter()
        .enumerate()
        .map(|(index, trial)| {
            if trial.samples.len() != samples_per_target {
                return Err(AccuracyError::WrongSampleCount {
                    index,
                    got: trial.samples.len(),
                    needed: samples_per_target,
                });
            }
            if !trial.truth.is_finite() || !trial.samples.iter().all(Point3::is_finite) {
                return Err(AccuracyError::NotFinite { index });
            }
            let kept = &trial.samples[drop_first..];
            let mean = kept.iter().map(|p| p.coords).sum::<NVector3<f64>>() / kept.len() as f64;
            let estimate = Point3::from_vector(mean);
            let error_m = mean - trial.truth.coords;
            Ok(TrialError {
                subject: trial.subject,
                truth: trial.truth,
                estimate,
                error_m,
                euclidean_m: error_m.norm(),
            })
        })
        .collect()
}

/// The protocol and all statistics (at least 8 trials for the normality test).
pub fn accuracy_report(
    trials: &[Trial],
    protocol: &Protocol,
) -> Result<AccuracyReport, AccuracyError> {
    let errors = trial_errors(trials, protocol)?;
    let euclid: Vec<f64> = errors.iter().map(|e| e.euclidean_m).collect();
    let axis = |i: usize| -> Vec<f64> { errors.iter().map(|e| e.error_m[i]).collect() };
    let truth = |i: usize| -> Vec<f64> { errors.iter().map(|e| e.truth.coords[i]).collect() };
    let mut subjects: Vec<usize> = errors.iter().map(|e| e.subject).collect();
    subjects.sort_unstable();
    subjects.dedup();
    let anova = if subjects.len() > 1 {
        let groups: Vec<Vec<f64>> = subjects
            .iter()
            .map(|&s| {
                errors
                    .iter()
                    .filter(|e| e.subject == s)
                    .map(|e| e.euclidean_m)
                    .collect()
            })
            .collect();
        Some(one_way_anova(&groups)?)
    } else {
        None
    };
    Ok(AccuracyReport {
        euclidean: summary(&euclid)?,
        per_axis: [summary(&axis(0))?, summary(&axis(1))?, summary(&axis(2))?],
        normality: normal_test(&euclid)?,
        anova,
        correlation: [
            spearman(&truth(0), &axis(0))?,
            spearman(&truth(1), &axis(1))?,
            spearman(&truth(2), &axis(2))?,
        ],
        trials: errors,
    })
}
