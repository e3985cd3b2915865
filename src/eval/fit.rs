//! Fitting the gaze budget's unknowns to the paper's accuracy experiment: a seeded search
//! over the terms no publication gives (how far the lab's calibrations were off, how the
//! tracker degrades looking up, how far the head turns), the published terms held fixed.
//!
//! **The objective** (smaller is better), over the experiment at the paper's size for each
//! of [`FitConfig::seeds`], on the `paper-fov` method (the paper's), averaged over the
//! seeds; each term is a squared, scaled miss of one published figure:
//!
//! - the mean Euclidean error, 46.8 mm: `(ln(mean / 46.8 mm) / 0.05)²`;
//! - its SD, 1.4 mm (the abstract's ±0.14 cm; the text prints ±0.014 cm, less than the
//!   error of a single target could be): `(ln(sd / 1.4 mm) / 0.5)²`;
//! - the ANOVA across subjects, F(7,72) = 2.345: `(ln(F / 2.345) / 0.5)²`, and 4 more if
//!   the verdict differs (the paper: not significant at 0.001, so p > 0.001);
//! - normality, D'Agostino–Pearson p = 0.029: `(log10(p / 0.029) / 1)²` for p below 0.029,
//!   and 4 more if it is rejected at the paper's 0.001;
//! - the height axis, Spearman ρ = −0.46 with p ≪ 0.01: `((ρ + 0.46) / 0.1)²`, and 4 more
//!   if p ≥ 0.01;
//! - the depth and horizontal axes, not correlated (p = 0.085, 0.715): `(ρ / 0.2)²` each,
//!   and 4 more each if p < 0.05;
//!
//! and, once per candidate, a prior that calibration errors are no larger than the figures
//! need: `(|pivot offset| / 0.1 m)² + (|marker offset| / 0.1 m)² + (|pivot rotation| /
//! 0.05 rad)²` (without it, two large offsets that cancel fit as well as one).
//!
//! **The search**: [`start`], and [`FitConfig::samples`] − 1 points drawn uniformly in the
//! unknowns' box from [`FitConfig::seed`]; from the best, a Hooke–Jeeves pattern search
//! (each unknown one step up or down where that improves, then onwards in the direction
//! that worked; the steps halved when nothing improves) until [`FitConfig::evaluations`] are
//! spent or the steps are below 1/512 of the ranges.
//! `gazegrammar eval fit` runs it with the defaults; its output, rounded as printed, is
//! `GazeBudget::paper()` and [`gaze::HEAD_SHARE`].

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use serde::Serialize;

use super::gaze::{self, GazeExperiment, GazeRunError, MethodReport};
use crate::machine::Verified;
use crate::sim::budget::GazeBudget;

/// The paper's figures the objective aims at.
pub mod paper {
    /// Mean Euclidean error, metres.
    pub const MEAN_M: f64 = 0.0468;
    /// Its SD, metres (the abstract).
    pub const SD_M: f64 = 0.0014;
    /// One-way ANOVA across the 8 subjects: F(7,72).
    pub const ANOVA_F: f64 = 2.345;
    /// Its p.
    pub const ANOVA_P: f64 = 0.032;
    /// D'Agostino–Pearson p of the Euclidean error.
    pub const NORMALITY_P: f64 = 0.029;
    /// Spearman ρ of the height error with height.
    pub const HEIGHT_RHO: f64 = -0.46;
    /// Spearman p of the depth and horizontal axes.
    pub const AXIS_P: [f64; 2] = [0.085, 0.715];
    /// The level of the paper's verdicts on normality and the ANOVA.
    pub const LEVEL: f64 = 0.001;
}

/// The objective of a seed whose gaze missed a target too often to measure it.
const MISSED: f64 = 1000.0;

/// One unknown: its name, its range, and where it goes.
#[derive(Clone, Copy, Debug)]
pub struct Unknown {
    /// The name (the budget's field, with the component).
    pub name: &'static str,
    /// Lowest value searched.
    pub min: f64,
    /// Highest value searched.
    pub max: f64,
    get: fn(&Candidate) -> f64,
    set: fn(&mut Candidate, f64),
}

/// What the search varies: the budget and the head's share of a gaze shift.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// The budget.
    pub budget: GazeBudget,
    /// [`GazeExperiment::head_share`].
    pub head_share: f64,
}

/// An [`Unknown`] named `name`, searched over `range`, at `field` of the [`Candidate`].
macro_rules! unknown {
    ($name:literal, $min:literal..$max:literal, $($field:tt)+) => {
        Unknown {
            name: $name,
            min: $min,
            max: $max,
            get: |c| c.$($field)+,
            set: |c, v| c.$($field)+ = v,
        }
    };
}

/// The unknowns, with the ranges a lab could plausibly have left them in.
pub const UNKNOWNS: [Unknown; 11] = [
    unknown!("pivot_offset_m.x", -0.08..0.08, budget.pivot_offset_m[0]),
    unknown!("pivot_offset_m.y", -0.08..0.08, budget.pivot_offset_m[1]),
    unknown!("pivot_offset_m.z", -0.08..0.08, budget.pivot_offset_m[2]),
    unknown!(
        "pivot_rotation_rad.x",
        -0.05..0.05,
        budget.pivot_rotation_rad[0]
    ),
    unknown!("kabsch_marker_m.x", -0.08..0.08, budget.kabsch_marker_m[0]),
    unknown!("kabsch_marker_m.y", -0.08..0.08, budget.kabsch_marker_m[1]),
    unknown!("kabsch_marker_m.z", -0.08..0.08, budget.kabsch_marker_m[2]),
    unknown!("eye_upward_gain", 0.0..0.6, budget.eye_upward_gain),
    unknown!("click_px", 0.0..15.0, budget.click_px),
    unknown!("gaze_origin_m.y", 0.0..0.05, budget.gaze_origin_m[1]),
    unknown!("head_share", 0.5..1.0, head_share),
];

/// Where the search starts: the published terms, and a first guess at the unknowns from the
/// paper's own figures. An SD of 1.4 mm on a mean of 46.8 mm says that one constant error
/// makes nearly all of it, and that it lies along the line of sight (errors across it, such
/// as the tracker's, change the distance only in second order); depth and horizontal errors
/// uncorrelated with their axes say it is constant in the robot's frame, not the head's
/// (which would turn with the head). So: the world-to-robot calibration off by the paper's
/// mean towards the user, the head turning most of the way to each target (else the
/// paper's method adds an error that grows with the eyes' angle), the tracker's vertical
/// gain as before, a few pixels of click error, a small parallax.
pub fn start() -> Candidate {
    let mut budget = GazeBudget::paper();
    budget.pivot_offset_m = [0.0; 3];
    budget.pivot_rotation_rad = [0.0; 3];
    budget.kabsch_marker_m = [0.0, -0.047, 0.0];
    budget.eye_upward_gain = 0.05;
    budget.click_px = 3.0;
    budget.gaze_origin_m[1] = 0.01;
    Candidate {
        budget,
        head_share: 0.9,
    }
}

/// The search's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct FitConfig {
    /// The experiment's seeds the objective averages over.
    pub seeds: Vec<u64>,
    /// The search's own seed.
    pub seed: u64,
    /// Random points before the pattern search.
    pub samples: usize,
    /// Evaluations in all.
    pub evaluations: usize,
    /// Threads the seeds' runs share.
    pub threads: usize,
}

impl Default for FitConfig {
    /// Seeds 1–5, search seed 1, 16 random points, 600 evaluations.
    fn default() -> Self {
        FitConfig {
            seeds: (1..=5).collect(),
            seed: 1,
            samples: 16,
            evaluations: 600,
            threads: 1,
        }
    }
}

/// The objective's terms for one candidate, averaged over the seeds.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize)]
pub struct Score {
    /// The sum of the terms.
    pub total: f64,
    /// Mean Euclidean error, metres (averaged over the seeds).
    pub mean_m: f64,
    /// Its SD, metres.
    pub sd_m: f64,
    /// ANOVA F.
    pub anova_f: f64,
    /// ANOVA p.
    pub anova_p: f64,
    /// Normality p.
    pub normality_p: f64,
    /// Spearman ρ and p per axis (depth, horizontal, height).
    pub spearman: [[f64; 2]; 3],
    /// Seeds whose verdicts (normality, ANOVA, the three axes) all match the paper's.
    pub verdicts_match: usize,
}

/// The objective of one seed's `paper-fov` report, and whether its verdicts match.
pub fn objective(m: &MethodReport) -> (f64, bool) {
    let sq = |x: f64| x * x;
    let mut total = sq((m.euclidean_m.mean / paper::MEAN_M).ln() / 0.05)
        + sq((m.euclidean_m.sd.max(1e-6) / paper::SD_M).ln() / 0.5);
    let mut matches = true;
    let mut verdict = |ok: bool, total: &mut f64| {
        if !ok {
            *total += 4.0;
            matches = false;
        }
    };
    match m.anova {
        Some((f, p, _, _)) => {
            total += sq((f.max(1e-6) / paper::ANOVA_F).ln() / 0.5);
            verdict(p > paper::LEVEL, &mut total);
        }
        None => verdict(false, &mut total),
    }
    match m.normality {
        Some([_, p]) => {
            total += sq((p.max(1e-300) / paper::NORMALITY_P).log10().min(0.0));
            verdict(p > paper::LEVEL, &mut total);
        }
        None => verdict(false, &mut total),
    }
    match m.spearman {
        Some([x, y, z]) => {
            total += sq((z[0] - paper::HEIGHT_RHO) / 0.1) + sq(x[0] / 0.2) + sq(y[0] / 0.2);
            verdict(z[1] < 0.01, &mut total);
            verdict(x[1] >= 0.05, &mut total);
            verdict(y[1] >= 0.05, &mut total);
        }
        None => verdict(false, &mut total),
    }
    (total, matches)
}

/// The prior on the calibration errors (see the module's documentation).
pub fn prior(b: &GazeBudget) -> f64 {
    let norm = |v: [f64; 3]| nalgebra::Vector3::from(v).norm();
    (norm(b.pivot_offset_m) / 0.1).powi(2)
        + (norm(b.kabsch_marker_m) / 0.1).powi(2)
        + (norm(b.pivot_rotation_rad) / 0.05).powi(2)
}

/// The candidate's score: the experiment on each seed, its `paper-fov` report scored, and
/// the prior.
pub fn score(
    candidate: &Candidate,
    base: &GazeExperiment,
    config: &FitConfig,
    verified: &Verified,
) -> Result<Score, GazeRunError> {
    let reports = super::budget::parallel(&config.seeds, config.threads, |seed| {
        let mut e = *base;
        e.seed = *seed;
        e.noise.gaze = candidate.budget;
        e.head_share = candidate.head_share;
        match gaze::run(&e, verified, &mut |_, _| {}) {
            Ok(r) => Ok(r.methods.into_iter().find(|m| m.method == "paper-fov")),
            // The gaze misses the targets: as far from the paper as a run can be.
            Err(GazeRunError::NoSamples { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    })?;
    let n = reports.len().max(1) as f64;
    let mut s = Score {
        total: prior(&candidate.budget),
        ..Score::default()
    };
    for m in &reports {
        let Some(m) = m else {
            s.total += MISSED / n;
            continue;
        };
        let (total, matches) = objective(m);
        s.total += total / n;
        s.mean_m += m.euclidean_m.mean / n;
        s.sd_m += m.euclidean_m.sd / n;
        if let Some((f, p, _, _)) = m.anova {
            s.anova_f += f / n;
            s.anova_p += p / n;
        }
        if let Some([_, p]) = m.normality {
            s.normality_p += p / n;
        }
        if let Some(sp) = m.spearman {
            for (acc, axis) in s.spearman.iter_mut().zip(sp) {
                acc[0] += axis[0] / n;
                acc[1] += axis[1] / n;
            }
        }
        s.verdicts_match += usize::from(matches);
    }
    Ok(s)
}

/// The search's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fit {
    /// The best candidate found.
    pub best: Candidate,
    /// Its unknowns, in [`UNKNOWNS`] order.
    pub values: Vec<f64>,
    /// Its score.
    pub score: Score,
    /// Evaluations made.
    pub evaluations: usize,
}

/// Searches the unknowns from `start` (usually [`start()`]; its other terms are kept);
/// `progress` is called after each evaluation with (evaluations so far, best score).
pub fn search(
    start: &Candidate,
    base: &GazeExperiment,
    config: &FitConfig,
    verified: &Verified,
    progress: &mut dyn FnMut(usize, &Score),
) -> Result<Fit, GazeRunError> {
    let place = |values: &[f64]| {
        let mut c = *start;
        for (u, v) in UNKNOWNS.iter().zip(values) {
            (u.set)(&mut c, v.clamp(u.min, u.max));
        }
        c
    };
    let mut search = Search {
        evaluate: |values: &[f64]| score(&place(values), base, config, verified),
        spent: 0,
        limit: config.evaluations.max(1),
        best: None,
        progress,
    };
    // The start first: the search can only improve on it.
    let mut here: Vec<f64> = UNKNOWNS.iter().map(|u| (u.get)(start)).collect();
    let mut here_score = search.at(&here)?.unwrap_or_default();
    let mut rng = Pcg64::seed_from_u64(config.seed);
    for _ in 1..config.samples {
        let values: Vec<f64> = UNKNOWNS
            .iter()
            .map(|u| rng.random_range(u.min..=u.max))
            .collect();
        match search.at(&values)? {
            Some(s) if s.total < here_score.total => (here, here_score) = (values, s),
            Some(_) => {}
            None => break,
        }
    }
    // Hooke and Jeeves: explore each unknown by a step; after a success, move on in the
    // same direction; when nothing improves, halve the steps.
    let mut step: Vec<f64> = UNKNOWNS.iter().map(|u| (u.max - u.min) / 8.0).collect();
    while !search.spent_all() {
        let (found, found_score) = search.explore(&here, here_score, &step)?;
        if found_score.total < here_score.total {
            let (mut from, mut to, mut to_score) = (here, found, found_score);
            loop {
                let ahead: Vec<f64> = to.iter().zip(&from).map(|(t, f)| 2.0 * t - f).collect();
                let Some(ahead_score) = search.at(&ahead)? else {
                    break;
                };
                let (next, next_score) = search.explore(&ahead, ahead_score, &step)?;
                from = to.clone();
                if next_score.total < to_score.total {
                    (to, to_score) = (next, next_score);
                } else {
                    break;
                }
            }
            (here, here_score) = (to, to_score);
        } else {
            step.iter_mut().for_each(|s| *s /= 2.0);
            if step
                .iter()
                .zip(&UNKNOWNS)
                .all(|(s, u)| *s < (u.max - u.min) / 512.0)
            {
                break;
            }
        }
    }
    let (values, score) = search.best.unwrap_or((here, here_score));
    Ok(Fit {
        best: place(&values),
        values,
        score,
        evaluations: search.spent,
    })
}

/// The search's evaluations, counted against the limit, and the best point seen.
struct Search<'p, F> {
    evaluate: F,
    spent: usize,
    limit: usize,
    best: Option<(Vec<f64>, Score)>,
    progress: &'p mut dyn FnMut(usize, &Score),
}

impl<F: Fn(&[f64]) -> Result<Score, GazeRunError>> Search<'_, F> {
    fn spent_all(&self) -> bool {
        self.spent >= self.limit
    }

    /// The score at `values` (clamped to the box), or `None` once the evaluations are spent.
    fn at(&mut self, values: &[f64]) -> Result<Option<Score>, GazeRunError> {
        if self.spent_all() {
            return Ok(None);
        }
        let values: Vec<f64> = UNKNOWNS
            .iter()
            .zip(values)
            .map(|(u, v)| v.clamp(u.min, u.max))
            .collect();
        let s = (self.evaluate)(&values)?;
        self.spent += 1;
        if self.best.as_ref().is_none_or(|(_, b)| s.total < b.total) {
            self.best = Some((values, s));
        }
        if let Some((_, b)) = &self.best {
            (self.progress)(self.spent, b);
        }
        Ok(Some(s))
    }

    /// Each unknown in turn one step up, else one step down, kept where it improves.
    fn explore(
        &mut self,
        from: &[f64],
        from_score: Score,
        step: &[f64],
    ) -> Result<(Vec<f64>, Score), GazeRunError> {
        let (mut here, mut here_score) = (from.to_vec(), from_score);
        for (i, u) in UNKNOWNS.iter().enumerate() {
            for sign in [1.0, -1.0] {
                let mut values = here.clone();
                values[i] = (values[i] + sign * step[i]).clamp(u.min, u.max);
                if values[i] == here[i] {
                    continue;
                }
                let Some(s) = self.at(&values)? else {
                    return Ok((here, here_score));
                };
                if s.total < here_score.total {
                    (here, here_score) = (values, s);
                    break;
                }
            }
        }
        Ok((here, here_score))
    }
}

/// The result for people: each unknown's value and the figures next to the paper's.
pub fn table(fit: &Fit) -> String {
    let s = &fit.score;
    let mut out = format!(
        "fitted in {} evaluations; objective {:.3} (averaged over the seeds), verdicts match on {} seeds\n\n",
        fit.evaluations, s.total, s.verdicts_match
    );
    for (u, v) in UNKNOWNS.iter().zip(&fit.values) {
        out += &format!("  {:<24}{v:>10.4}   [{}, {}]\n", u.name, u.min, u.max);
    }
    out += &format!(
        "\n{:<28}{:>12}{:>12}\n",
        "paper-fov, mean of seeds", "ours", "paper"
    );
    let rows = [
        (
            "Euclidean mean, mm",
            s.mean_m * 1000.0,
            paper::MEAN_M * 1000.0,
        ),
        ("Euclidean SD, mm", s.sd_m * 1000.0, paper::SD_M * 1000.0),
        ("ANOVA F(7,72)", s.anova_f, paper::ANOVA_F),
        ("ANOVA p", s.anova_p, paper::ANOVA_P),
        ("normality p", s.normality_p, paper::NORMALITY_P),
        ("Spearman depth p", s.spearman[0][1], paper::AXIS_P[0]),
        ("Spearman horizontal p", s.spearman[1][1], paper::AXIS_P[1]),
        ("Spearman height rho", s.spearman[2][0], paper::HEIGHT_RHO),
    ];
    for (name, ours, theirs) in rows {
        out += &format!("{name:<28}{ours:>12.3}{theirs:>12.3}\n");
    }
    out
}
