//! The accuracy statistics against `scipy.stats` (normaltest, f_oneway, spearmanr) and numpy
//! (mean, std with ddof = 1) on hundreds of seeded random data sets: 1e-9 relative.

mod common;

use gazegrammar::perception::accuracy::{Protocol, Trial, accuracy_report};
use gazegrammar::perception::frames::{Base, Point3};
use gazegrammar::perception::stats::{StatsError, normal_test, one_way_anova, spearman, summary};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use serde_json::{Value, json};

const RELATIVE: f64 = 1e-9;

/// Normal, uniform, exponential and heavy-tailed draws, so that p spans 0..1.
fn draw(rng: &mut Pcg64, kind: usize) -> f64 {
    let u: f64 = rng.random_range(1e-12..1.0);
    let w: f64 = rng.random_range(0.0..1.0);
    match kind % 4 {
        0 => (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * w).cos(),
        1 => w,
        2 => -u.ln(),
        _ => (std::f64::consts::PI * (w - 0.5)).tan().clamp(-50.0, 50.0),
    }
}

fn pair(v: &Value) -> (f64, f64) {
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

fn assert_close(what: &str, i: usize, ours: f64, theirs: f64) {
    assert!(
        (ours - theirs).abs() <= RELATIVE * theirs.abs(),
        "{what} case {i}: ours {ours:e}, scipy {theirs:e} (relative {:e})",
        ((ours - theirs) / theirs).abs()
    );
}

#[test]
fn statistics_agree_with_scipy() {
    let mut rng = Pcg64::seed_from_u64(42);
    let samples: Vec<Vec<f64>> = (0..300)
        .map(|i| {
            let n = rng.random_range(8..200);
            let (offset, scale) = (rng.random_range(-1.0..1.0), rng.random_range(0.01..10.0));
            (0..n).map(|_| offset + scale * draw(&mut rng, i)).collect()
        })
        .collect();
    let anova: Vec<Vec<Vec<f64>>> = (0..300)
        .map(|i| {
            let k = rng.random_range(2..10);
            (0..k)
                .map(|g| {
                    let n = rng.random_range(2..20);
                    let shift = if i % 3 == 0 { g as f64 * 0.3 } else { 0.0 };
                    (0..n).map(|_| shift + draw(&mut rng, i)).collect()
                })
                .collect()
        })
        .collect();
    let pairs: Vec<(Vec<f64>, Vec<f64>)> = (0..300)
        .map(|i| {
            let n = rng.random_range(5..120);
            let slope = rng.random_range(-1.0..1.0);
            let x: Vec<f64> = (0..n).map(|_| draw(&mut rng, i)).collect();
            let mut y: Vec<f64> = x
                .iter()
                .map(|x| slope * x + draw(&mut rng, i + 1))
                .collect();
            if i % 4 == 0 {
                // Ties: ranks must be averaged.
                y.iter_mut().for_each(|v| *v = (*v * 2.0).round());
            }
            (x, y)
        })
        .collect();
    let answer =
        common::peers::scipy_stats(&json!({"samples": samples, "anova": anova, "pairs": pairs}));
    for (i, values) in samples.iter().enumerate() {
        let s = summary(values).unwrap();
        let (mean, sd) = pair(&answer["summary"][i]);
        assert_close("mean", i, s.mean, mean);
        assert_close("sd", i, s.sd, sd);
        let t = normal_test(values).unwrap();
        let (k2, p) = pair(&answer["normal"][i]);
        assert_close("K²", i, t.k2, k2);
        assert_close("normaltest p", i, t.p, p);
    }
    for (i, groups) in anova.iter().enumerate() {
        let a = one_way_anova(groups).unwrap();
        let (f, p) = pair(&answer["anova"][i]);
        assert_close("F", i, a.f, f);
        assert_close("ANOVA p", i, a.p, p);
    }
    for (i, (x, y)) in pairs.iter().enumerate() {
        let s = spearman(x, y).unwrap();
        let (rho, p) = pair(&answer["spearman"][i]);
        assert_close("rho", i, s.rho, rho);
        assert_close("Spearman p", i, s.p, p);
    }
}

/// The paper's experiment, simulated: 8 subjects, 10 targets each in the paper's range, 50
/// gaze samples per target with a transient, a per-subject bias and a height-dependent z
/// error; the report against scipy on numpy's own reduction of the raw samples.
#[test]
fn the_papers_protocol_agrees_with_scipy() {
    let mut rng = Pcg64::seed_from_u64(7);
    let mut trials = Vec::new();
    for subject in 0..8 {
        let bias = [rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02)];
        for _ in 0..10 {
            let truth = Point3::<Base>::new(
                rng.random_range(0.25..0.80),
                rng.random_range(0.15..0.75),
                rng.random_range(0.35..0.75),
            );
            let samples = (0..50)
                .map(|k| {
                    let transient = if k < 10 { 0.1 } else { 0.0 };
                    Point3::new(
                        truth.x() + bias[0] + transient + 0.01 * draw(&mut rng, 0),
                        truth.y() + bias[1] + 0.01 * draw(&mut rng, 0),
                        truth.z() - 0.05 * (truth.z() - 0.35) + 0.01 * draw(&mut rng, 0),
                    )
                })
                .collect();
            trials.push(Trial {
                subject,
                truth,
                samples,
            });
        }
    }
    let request = json!({"samples": [], "anova": [], "pairs": [], "trials": trials.iter().map(|t| json!({
        "subject": t.subject,
        "truth": [t.truth.x(), t.truth.y(), t.truth.z()],
        "samples": t.samples.iter().map(|p| [p.x(), p.y(), p.z()]).collect::<Vec<_>>(),
    })).collect::<Vec<_>>()});
    let answer = &common::peers::scipy_stats(&request)["protocol"];
    let report = accuracy_report(&trials, &Protocol::default()).unwrap();
    for (i, e) in report.trials.iter().enumerate() {
        assert_close(
            "euclidean",
            i,
            e.euclidean_m,
            answer["euclid"][i].as_f64().unwrap(),
        );
    }
    let (mean, sd) = pair(&answer["summary"]);
    assert_close("mean", 0, report.euclidean.mean, mean);
    assert_close("sd", 0, report.euclidean.sd, sd);
    for axis in 0..3 {
        let (mean, sd) = pair(&answer["axis"][axis]);
        assert_close("axis mean", axis, report.per_axis[axis].mean, mean);
        assert_close("axis sd", axis, report.per_axis[axis].sd, sd);
        let (rho, p) = pair(&answer["spearman"][axis]);
        assert_close("rho", axis, report.correlation[axis].rho, rho);
        assert_close("Spearman p", axis, report.correlation[axis].p, p);
    }
    let (k2, p) = pair(&answer["normal"]);
    assert_close("K²", 0, report.normality.k2, k2);
    assert_close("normaltest p", 0, report.normality.p, p);
    let anova = report.anova.unwrap();
    assert_eq!((anova.df_between, anova.df_within), (7, 72));
    let (f, p) = pair(&answer["anova"]);
    assert_close("F", 0, anova.f, f);
    assert_close("ANOVA p", 0, anova.p, p);
    // The height-dependent z error shows as a strong negative correlation, as in the paper.
    assert!(report.correlation[2].rho < -0.5 && report.correlation[2].p < 0.01);
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(matches!(
        normal_test(&[1.0; 7]),
        Err(StatsError::TooFew { needed: 8, .. })
    ));
    assert!(matches!(
        normal_test(&[2.0; 9]),
        Err(StatsError::Undefined { .. })
    ));
    assert!(matches!(
        summary(&[1.0, f64::NAN]),
        Err(StatsError::NotFinite { index: 1, .. })
    ));
    assert!(matches!(
        one_way_anova(&[vec![1.0, 2.0]]),
        Err(StatsError::TooFew { .. })
    ));
    assert!(matches!(
        one_way_anova(&[vec![1.0], vec![]]),
        Err(StatsError::TooFew { .. })
    ));
    assert!(matches!(
        one_way_anova(&[vec![1.0, 1.0], vec![2.0, 2.0]]),
        Err(StatsError::Undefined { .. })
    ));
    assert!(matches!(
        spearman(&[1.0, 2.0, 3.0], &[1.0, 2.0]),
        Err(StatsError::LengthMismatch { .. })
    ));
    assert!(matches!(
        spearman(&[1.0, 2.0, 3.0], &[5.0; 3]),
        Err(StatsError::Undefined { .. })
    ));
    let short = Trial {
        subject: 0,
        truth: Point3::origin(),
        samples: vec![Point3::origin(); 49],
    };
    assert_eq!(
        accuracy_report(&[short], &Protocol::default())
            .unwrap_err()
            .to_string(),
        "trial 0 has 49 samples; the protocol needs 50 per target"
    );
}
