//! The gaze error budget (`sim::budget`, `eval::budget`, `eval::fit`): with the default
//! (fitted) budget the accuracy experiment gives the paper's mean error for seeds 1–5 and its
//! statistics' verdicts (checked against scipy); without any source the pinhole error is below
//! a millimetre; the sources alone add up in quadrature to the total.

mod common;

use std::path::Path;

use gazegrammar::eval::budget;
use gazegrammar::eval::fit::paper;
use gazegrammar::eval::gaze::{self, GazeExperiment, MethodReport};
use gazegrammar::sim::Noise;
use gazegrammar::sim::budget::{GazeBudget, Source};
use gazegrammar::sim::setup::load_assist;
use serde_json::{Value, json};

fn assist() -> gazegrammar::machine::Verified {
    load_assist(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn method<'a>(report: &'a gaze::GazeReport, name: &str) -> &'a MethodReport {
    report.methods.iter().find(|m| m.method == name).unwrap()
}

#[test]
fn the_fitted_budget_gives_the_papers_mean_for_seeds_1_to_5() {
    let verified = assist();
    let mut readme = String::from(
        "| seed | 1 | 2 | 3 | 4 | 5 |\n|---|---:|---:|---:|---:|---:|\n| mean Euclidean error, paper-fov, mm |",
    );
    for seed in 1..=5 {
        let experiment = GazeExperiment {
            seed,
            ..Default::default()
        };
        let report = gaze::run(&experiment, &verified, &mut |_, _| {}).unwrap();
        let mean = method(&report, "paper-fov").euclidean_m.mean;
        assert!(
            (mean / paper::MEAN_M - 1.0).abs() < 0.10,
            "seed {seed}: {:.1} mm, the paper 46.8 mm\n{}",
            mean * 1000.0,
            gaze::table(&report)
        );
        readme += &format!(" {:.1} |", mean * 1000.0);
    }
    common::doc::assert_table("README.md", "seeds", &(readme + "\n"));
}

#[test]
fn without_any_source_the_pinhole_error_is_below_a_millimetre() {
    let verified = assist();
    let experiment = GazeExperiment {
        noise: Noise {
            gaze: GazeBudget::off(),
            ..Noise::default()
        },
        ..Default::default()
    };
    let report = gaze::run(&experiment, &verified, &mut |_, _| {}).unwrap();
    for t in &method(&report, "pinhole").trials {
        assert!(t.euclidean_m < 0.001, "{t:?}");
    }
}

#[test]
fn the_sources_alone_add_up_in_quadrature_to_the_total() {
    let verified = assist();
    let report = budget::run(&GazeExperiment::default(), &verified, 2).unwrap();
    let table = budget::table(&report);
    let quadrature = report.quadrature_m();
    for ((method, quadrature), total) in budget::METHODS.iter().zip(quadrature).zip(report.total_m)
    {
        let total = total.unwrap();
        assert!(
            (quadrature / total - 1.0).abs() < 0.15,
            "{method}: in quadrature {:.1} mm, total {:.1} mm\n{table}",
            quadrature * 1000.0,
            total * 1000.0
        );
    }
    // Every source off: under a millimetre for the pinhole model; the paper's method keeps
    // its own error, which is its row.
    assert!(report.none_m[0].unwrap() < 0.001, "{table}");
    let fov = report
        .rows
        .iter()
        .find(|r| r.source == Source::PaperFov)
        .unwrap();
    assert_eq!(fov.alone_m, [None, report.none_m[1]]);
    assert_eq!(fov.removed_m, [None, report.total_m[0]]);
    assert_eq!(report.rows.len(), Source::ALL.len());
    common::doc::assert_table("README.md", "budget", &budget_table(&report));
}

/// The budget as the README shows it, in millimetres.
fn budget_table(report: &budget::BudgetReport) -> String {
    let mm = |e: Option<f64>| e.map_or("–".to_string(), |v| format!("{:.1}", v * 1000.0));
    let mut out = String::from(
        "| source | alone, pinhole | alone, paper-fov | removed, pinhole | removed, paper-fov |\n|---|---:|---:|---:|---:|\n",
    );
    for r in &report.rows {
        out += &format!(
            "| {} | {} | {} | {} | {} |\n",
            r.source.name(),
            mm(r.alone_m[0]),
            mm(r.alone_m[1]),
            mm(r.removed_m[0]),
            mm(r.removed_m[1])
        );
    }
    let q = report.quadrature_m();
    for (name, e) in [
        ("every source", report.total_m),
        ("no source", report.none_m),
        ("the sources alone, in quadrature", [Some(q[0]), Some(q[1])]),
    ] {
        out += &format!("| {name} | {} | {} | | |\n", mm(e[0]), mm(e[1]));
    }
    out
}

/// The statistics of the default run, in scipy's hands: the same numbers, and the paper's
/// verdicts (normal and no subject effect at 0.001; height correlated at 0.01, depth and
/// horizontal not at 0.05).
#[test]
fn the_fitted_statistics_agree_with_scipy_and_have_the_papers_verdicts() {
    let verified = assist();
    let report = gaze::run(&GazeExperiment::default(), &verified, &mut |_, _| {}).unwrap();
    let fov = method(&report, "paper-fov");
    let euclid: Vec<f64> = fov.trials.iter().map(|t| t.euclidean_m).collect();
    let groups: Vec<Vec<f64>> = (0..report.subjects)
        .map(|s| {
            fov.trials
                .iter()
                .filter(|t| t.subject == s)
                .map(|t| t.euclidean_m)
                .collect()
        })
        .collect();
    let pairs: Vec<(Vec<f64>, Vec<f64>)> = (0..3)
        .map(|axis| {
            (
                fov.trials.iter().map(|t| t.truth_m[axis]).collect(),
                fov.trials.iter().map(|t| t.error_m[axis]).collect(),
            )
        })
        .collect();
    let answer = common::peers::scipy_stats(
        &json!({"samples": [euclid], "anova": [groups], "pairs": pairs}),
    );
    let close = |what: &str, ours: f64, theirs: &Value| {
        let theirs = theirs.as_f64().unwrap();
        assert!(
            (ours - theirs).abs() <= 1e-9 * theirs.abs(),
            "{what}: ours {ours:e}, scipy {theirs:e}"
        );
    };
    let [k2, p_normal] = fov.normality.unwrap();
    close("K²", k2, &answer["normal"][0][0]);
    close("normaltest p", p_normal, &answer["normal"][0][1]);
    let (f, p_anova, df_between, df_within) = fov.anova.unwrap();
    assert_eq!((df_between, df_within), (7, 72));
    close("F", f, &answer["anova"][0][0]);
    close("ANOVA p", p_anova, &answer["anova"][0][1]);
    let spearman = fov.spearman.unwrap();
    for (axis, [rho, p]) in spearman.iter().enumerate() {
        close("rho", *rho, &answer["spearman"][axis][0]);
        close("Spearman p", *p, &answer["spearman"][axis][1]);
    }
    let table = gaze::table(&report);
    assert!(p_normal > paper::LEVEL, "normality rejected\n{table}");
    assert!(p_anova > paper::LEVEL, "subjects differ\n{table}");
    assert!(
        spearman[2][0] < 0.0 && spearman[2][1] < 0.01,
        "height not correlated\n{table}"
    );
    for axis in [0, 1] {
        assert!(spearman[axis][1] >= 0.05, "axis {axis} correlated\n{table}");
    }
    common::doc::assert_table("README.md", "gaze", &gaze_table(&report));
}

/// The paper's figures next to ours (seed 1), as the README shows them.
fn gaze_table(report: &gaze::GazeReport) -> String {
    let p = |p: f64| {
        if p < 0.001 {
            "p < 0.001".to_string()
        } else {
            format!("p = {p:.3}")
        }
    };
    let ours: Vec<[String; 6]> = ["paper-fov", "pinhole"]
        .iter()
        .map(|name| {
            let m = method(report, name);
            let (f, pa, a, b) = m.anova.unwrap();
            let s = m.spearman.unwrap();
            let axis = |i: usize| format!("ρ = {:.3}, {}", s[i][0], p(s[i][1])).replace('-', "−");
            [
                format!(
                    "{:.1} ± {:.1} mm",
                    m.euclidean_m.mean * 1000.0,
                    m.euclidean_m.sd * 1000.0
                ),
                p(m.normality.unwrap()[1]),
                format!("F({a},{b}) = {f:.2}, {}", p(pa)),
                axis(0),
                axis(1),
                axis(2),
            ]
        })
        .collect();
    let rows = [
        ("Euclidean error, mean ± SD", "46.8 ± 1.4 mm"),
        ("normality (D'Agostino–Pearson)", "p = 0.029"),
        ("subjects (one-way ANOVA)", "F(7,72) = 2.345, p = 0.032"),
        ("depth error vs depth (Spearman)", "p = 0.085"),
        ("horizontal error vs horizontal", "p = 0.715"),
        ("height error vs height", "ρ = −0.460, p ≪ 0.01"),
    ];
    let mut out =
        String::from("| | the paper | ours, paper-fov | ours, pinhole |\n|---|---|---|---|\n");
    for (i, (name, paper)) in rows.iter().enumerate() {
        out += &format!("| {name} | {paper} | {} | {} |\n", ours[0][i], ours[1][i]);
    }
    out
}
