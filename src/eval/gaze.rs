//! The 3D gaze accuracy experiment (paper, "Evaluation of the 3D gaze calculation method"):
//! per subject, 10 targets drawn uniformly from x [0.25, 0.80], y [0.15, 0.75],
//! z [0.35, 0.75] m and held by the robot; 50 gaze points per target at 10 Hz, the first
//! 10 dropped and 40 averaged; Euclidean and per-axis error with their statistics, for the
//! pinhole method and the paper's field-of-view method side by side.
//!
//! The paper's axes are the user's depth (x), horizontal (y) and height (z); here a target at
//! paper coordinates (x, y, z) is at depth x in front of the user's eyes, y to the side
//! (0.45 m = straight ahead) and z above the table. Errors are reported in those axes.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use serde::Serialize;

use crate::machine::Verified;
use crate::perception::accuracy::{Protocol, Trial, accuracy_report, trial_errors};
use crate::perception::camera::Method;
use crate::perception::frames::{Base, Point3};
use crate::sim::rig::EYE_M;
use crate::sim::scene::{Solid, Thing};
use crate::sim::world::STEP_S;
use crate::sim::{Noise, SimConfig, World, WorldError};

/// The experiment's size and seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GazeExperiment {
    /// Subjects (the paper: 8).
    pub subjects: usize,
    /// Targets per subject (the paper: 10).
    pub targets: usize,
    /// Samples per target and how many lead-in ones to drop (the paper: 50, 10).
    pub protocol: Protocol,
    /// Seed.
    pub seed: u64,
    /// Noise levels.
    pub noise: Noise,
    /// The share of the way from the resting aim to a target that the head turns; the eyes
    /// turn the rest.
    pub head_share: f64,
}

impl Default for GazeExperiment {
    /// The paper's protocol with the default noise, seed 1.
    fn default() -> Self {
        GazeExperiment {
            subjects: 8,
            targets: 10,
            protocol: Protocol::default(),
            seed: 1,
            noise: Noise::default(),
            head_share: HEAD_SHARE,
        }
    }
}

/// The target volume in paper coordinates, metres.
pub const TARGET_RANGE_M: [[f64; 2]; 3] = [[0.25, 0.80], [0.15, 0.75], [0.35, 0.75]];
/// Published gaze points per second.
const PUBLISH_HZ: f64 = 10.0;
/// The longest a target may take to give its samples, simulated seconds.
const TARGET_LIMIT_S: f64 = 30.0;

/// Why the experiment stopped.
#[derive(Debug, thiserror::Error)]
pub enum GazeRunError {
    /// A subject's world failed.
    #[error(transparent)]
    World(#[from] WorldError),
    /// A target gave too few 3D gaze points (the gaze missed it, or its depth was lost).
    #[error("subject {subject}, target {target}: only {got} 3D gaze points in {TARGET_LIMIT_S} s")]
    NoSamples {
        /// Subject, from 1.
        subject: usize,
        /// Target, from 1.
        target: usize,
        /// Gaze points it gave.
        got: usize,
    },
}
/// Side of the square target on the tool, metres.
const TARGET_SIDE_M: f64 = 0.08;
/// The head turns this share of the way to a target, the eyes the rest (fitted with the
/// budget, `eval::fit`: people turn the head for most of a large gaze shift).
pub const HEAD_SHARE: f64 = 0.9;

/// A paper-frame point (depth, side, height) in the base frame.
fn paper_to_base(p: [f64; 3]) -> Point3<Base> {
    Point3::new(EYE_M[0] + (p[1] - 0.45), EYE_M[1] - p[0], p[2])
}

/// A base-frame vector in the paper's axes (depth, side, height).
fn base_to_paper(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-v.y, v.x, v.z)
}

/// Mean and SD.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
}

/// The statistics of one method.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodReport {
    /// `pinhole` or `paper-fov`.
    pub method: String,
    /// Euclidean error, metres.
    pub euclidean_m: MeanSd,
    /// Signed error per paper axis (depth x, side y, height z), metres.
    pub axis_m: [MeanSd; 3],
    /// Euclidean error per subject, metres.
    pub per_subject_m: Vec<MeanSd>,
    /// D'Agostino–Pearson normality of the Euclidean error: K², p.
    pub normality: Option<[f64; 2]>,
    /// One-way ANOVA across subjects: F, p, df between, df within.
    pub anova: Option<(f64, f64, usize, usize)>,
    /// Spearman's ρ and p between each axis's coordinate and its error.
    pub spearman: Option<[[f64; 2]; 3]>,
    /// Why a statistic is missing, if one is.
    pub statistics_error: Option<String>,
    /// Every trial, in the paper's axes.
    pub trials: Vec<TrialResult>,
}

/// One target's result, in the paper's axes (depth, side, height), metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrialResult {
    /// Subject, from 0.
    pub subject: usize,
    /// Where the target was.
    pub truth_m: [f64; 3],
    /// The averaged gaze point minus the truth.
    pub error_m: [f64; 3],
    /// The Euclidean error.
    pub euclidean_m: f64,
}

/// The experiment's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GazeReport {
    /// Subjects.
    pub subjects: usize,
    /// Targets per subject.
    pub targets: usize,
    /// Samples per target, dropped samples.
    pub protocol: [usize; 2],
    /// Both methods.
    pub methods: Vec<MethodReport>,
    /// Simulated seconds.
    pub simulated_s: f64,
}

fn mean_sd(values: &[f64]) -> MeanSd {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n.max(1.0);
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    MeanSd {
        mean,
        sd: var.sqrt(),
    }
}

/// Runs the experiment in a world running `verified` (the grammar is not exercised: the user
/// only looks at the targets); `progress` is called after each target with (done, total).
pub fn run(
    experiment: &GazeExperiment,
    verified: &Verified,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GazeReport, GazeRunError> {
    let total = experiment.subjects * experiment.targets;
    let methods = [Method::Pinhole, Method::PaperFov];
    let mut trials: [Vec<Trial>; 2] = [Vec::new(), Vec::new()];
    let mut simulated_s = 0.0;
    for subject in 0..experiment.subjects {
        let config = SimConfig::new(experiment.seed, subject as u64 + 1, experiment.noise);
        let mut world = World::new(verified.clone(), &[], &config)?;
        let mut targets = Pcg64::seed_from_u64(experiment.seed.wrapping_add(1000 + subject as u64));
        let label = world.scene.table.label.clone();
        let neutral = paper_to_base([0.5, 0.45, 0.55]).coords;
        let mut previous = neutral;
        for target in 0..experiment.targets {
            let p: [f64; 3] = std::array::from_fn(|i| {
                targets.random_range(TARGET_RANGE_M[i][0]..TARGET_RANGE_M[i][1])
            });
            let truth = paper_to_base(p);
            let c = truth.coords;
            let h = TARGET_SIDE_M / 2.0;
            // A thin square facing the user; the truth is the centre of its face.
            world.scene.things = vec![Thing {
                class: world.scene.table.class,
                label: label.clone(),
                solid: Solid::Cuboid {
                    min: Vector3::new(c.x - h, c.y - 0.005, c.z - h),
                    max: Vector3::new(c.x + h, c.y, c.z + h),
                },
                held: false,
                upright: true,
            }];
            let head_aim =
                Point3::<Base>::from_vector(neutral + (c - neutral) * experiment.head_share);
            world.aim_head(&head_aim, crate::sim::rig::camera().intrinsics().ppx);
            let mut samples: [Vec<Point3<Base>>; 2] = [Vec::new(), Vec::new()];
            let start = world.now_s();
            let saccade_s = world.reaction_s().min(0.6);
            let mut next_publish = start;
            let last = Point3::from_vector(previous);
            while samples[0].len() < experiment.protocol.samples_per_target {
                if world.now_s() - start > TARGET_LIMIT_S {
                    return Err(GazeRunError::NoSamples {
                        subject: subject + 1,
                        target: target + 1,
                        got: samples[0].len(),
                    });
                }
                let gaze = if world.now_s() - start < saccade_s {
                    last
                } else {
                    truth
                };
                let publish = world.now_s() + STEP_S + 1e-9 >= next_publish;
                let Some((sample, roi)) = world.look_step(&gaze, publish)? else {
                    continue;
                };
                let points: Vec<_> = methods
                    .iter()
                    .map(|m| world.session.gaze_point_with(*m, &sample, &roi))
                    .collect();
                if let [Ok(a), Ok(b)] = points[..] {
                    samples[0].push(a);
                    samples[1].push(b);
                    next_publish = world.now_s() + 1.0 / PUBLISH_HZ;
                }
            }
            for (k, s) in samples.into_iter().enumerate() {
                trials[k].push(Trial {
                    subject,
                    truth,
                    samples: s,
                });
            }
            previous = c;
            progress(trials[0].len(), total);
        }
        simulated_s += world.now_s();
    }
    let methods = methods
        .iter()
        .zip(&trials)
        .map(|(m, t)| method_report(*m, t, experiment))
        .collect::<Vec<_>>();
    Ok(GazeReport {
        subjects: experiment.subjects,
        targets: experiment.targets,
        protocol: [
            experiment.protocol.samples_per_target,
            experiment.protocol.drop_first,
        ],
        methods,
        simulated_s,
    })
}

fn method_report(method: Method, trials: &[Trial], experiment: &GazeExperiment) -> MethodReport {
    let name = match method {
        Method::Pinhole => "pinhole",
        Method::PaperFov => "paper-fov",
    };
    let errors = trial_errors(trials, &experiment.protocol).unwrap_or_default();
    let euclid: Vec<f64> = errors.iter().map(|e| e.euclidean_m).collect();
    let axes: Vec<Vector3<f64>> = errors.iter().map(|e| base_to_paper(&e.error_m)).collect();
    let axis_m = std::array::from_fn(|i| mean_sd(&axes.iter().map(|a| a[i]).collect::<Vec<_>>()));
    let per_subject_m = (0..experiment.subjects)
        .map(|s| {
            mean_sd(
                &errors
                    .iter()
                    .filter(|e| e.subject == s)
                    .map(|e| e.euclidean_m)
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    // The statistics in the paper's axes: the report of the shared code on points turned
    // into (depth, side, height) coordinates.
    let turned: Vec<Trial> = trials
        .iter()
        .map(|t| Trial {
            subject: t.subject,
            truth: Point3::from_vector(base_to_paper(&t.truth.coords)),
            samples: t
                .samples
                .iter()
                .map(|p| Point3::from_vector(base_to_paper(&p.coords)))
                .collect(),
        })
        .collect();
    let (normality, anova, spearman, statistics_error) =
        match accuracy_report(&turned, &experiment.protocol) {
            Ok(r) => (
                Some([r.normality.k2, r.normality.p]),
                r.anova.map(|a| (a.f, a.p, a.df_between, a.df_within)),
                Some(r.correlation.map(|c| [c.rho, c.p])),
                None,
            ),
            Err(e) => (None, None, None, Some(e.to_string())),
        };
    MethodReport {
        method: name.to_string(),
        euclidean_m: mean_sd(&euclid),
        axis_m,
        per_subject_m,
        normality,
        anova,
        spearman,
        statistics_error,
        trials: errors
            .iter()
            .map(|e| TrialResult {
                subject: e.subject,
                truth_m: base_to_paper(&e.truth.coords).into(),
                error_m: base_to_paper(&e.error_m).into(),
                euclidean_m: e.euclidean_m,
            })
            .collect(),
    }
}

/// The report as a table for people.
pub fn table(report: &GazeReport) -> String {
    let mm = |v: f64| v * 1000.0;
    let mut out = format!(
        "3D gaze accuracy: {} subjects x {} targets, {} samples per target ({} dropped), errors in mm\n\
         axes: x = depth from the user, y = horizontal, z = height\n\n",
        report.subjects, report.targets, report.protocol[0], report.protocol[1]
    );
    out += &format!("{:<22}", "");
    for m in &report.methods {
        out += &format!("{:>24}", m.method);
    }
    out.push('\n');
    let row = |out: &mut String, name: &str, f: &dyn Fn(&MethodReport) -> String| {
        *out += &format!("{name:<22}");
        for m in &report.methods {
            *out += &format!("{:>24}", f(m));
        }
        out.push('\n');
    };
    row(&mut out, "Euclidean mean ± SD", &|m| {
        format!(
            "{:.1} ± {:.1}",
            mm(m.euclidean_m.mean),
            mm(m.euclidean_m.sd)
        )
    });
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        row(&mut out, &format!("{axis} error mean ± SD"), &|m| {
            format!("{:.1} ± {:.1}", mm(m.axis_m[i].mean), mm(m.axis_m[i].sd))
        });
    }
    row(&mut out, "normality K², p", &|m| {
        m.normality
            .map_or("-".into(), |[k, p]| format!("{k:.2}, p={p:.3}"))
    });
    row(&mut out, "ANOVA F(df), p", &|m| {
        m.anova.map_or("-".into(), |(f, p, a, b)| {
            format!("F({a},{b})={f:.2}, p={p:.3}")
        })
    });
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        row(&mut out, &format!("Spearman {axis} ρ, p"), &|m| {
            m.spearman
                .map_or("-".into(), |s| format!("{:.3}, p={:.3}", s[i][0], s[i][1]))
        });
    }
    for s in 0..report.subjects {
        row(&mut out, &format!("subject {}", s + 1), &|m| {
            let v = m.per_subject_m[s];
            format!("{:.1} ± {:.1}", mm(v.mean), mm(v.sd))
        });
    }
    out
}

/// The report as CSV: one row per method and subject, then the overall rows.
pub fn csv(report: &GazeReport) -> String {
    let rows = report.methods.iter().flat_map(|m| {
        let subjects = m.per_subject_m.iter().enumerate().map(|(s, v)| {
            vec![
                m.method.clone(),
                (s + 1).to_string(),
                v.mean.to_string(),
                v.sd.to_string(),
            ]
        });
        let all = vec![
            m.method.clone(),
            "all".to_string(),
            m.euclidean_m.mean.to_string(),
            m.euclidean_m.sd.to_string(),
        ];
        subjects.chain(std::iter::once(all))
    });
    super::csv_table(&["method", "subject", "mean_m", "sd_m"], rows)
}

/// Euclidean error per subject, both methods, in millimetres, like the paper's figure.
pub fn chart(report: &GazeReport) -> super::svg::Chart {
    let groups = (0..report.subjects)
        .map(|s| {
            let bars = report
                .methods
                .iter()
                .map(|m| {
                    Some(super::svg::Bar {
                        value: m.per_subject_m[s].mean * 1000.0,
                        error: m.per_subject_m[s].sd * 1000.0,
                    })
                })
                .collect();
            (format!("S{}", s + 1), bars)
        })
        .collect();
    super::svg::Chart {
        title: "3D gaze error per subject (mean ± SD)".to_string(),
        y_label: "Euclidean error, mm".to_string(),
        series: report.methods.iter().map(|m| m.method.clone()).collect(),
        groups,
    }
}
